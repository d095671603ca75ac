"""The presets: experiment files by name, from the source tree or the installed share folder, and
the overlays each resolves to, in load order."""
import os
import sys

from .param_spec import ConfigError

PRESETS_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config"))


def preset_path(name):
    """A preset by name from the source tree or the installed share folder, or a path as given."""
    if os.path.exists(name):
        return name
    candidates = [os.path.join(PRESETS_DIR, f"{name}.yaml"),
                  os.path.join(sys.prefix, "share", "dual_learner", "config", f"{name}.yaml")]
    for c in candidates:
        if os.path.exists(c):
            return c
    raise ConfigError(f"{name}: no such file or preset (the presets: {', '.join(preset_names())})")


def preset_names():
    folders = [PRESETS_DIR, os.path.join(sys.prefix, "share", "dual_learner", "config")]
    return sorted({f[:-5] for d in folders if os.path.isdir(d) for f in os.listdir(d) if f.endswith(".yaml")})


# Presets that hold only what they change, and the preset each one overlays.
OVERLAYS = {"paper_range15": "paper", "authors_code": "paper", "robot_eq5_draw": "robot",
            "robot_group_code": "robot", "robot_base": "robot", "double_pole_onset": "double_pole"}


def preset_paths(name):
    """The files of a preset or a path, in load order: an overlay preset (by name, or its file)
    comes after the preset it overlays."""
    path = preset_path(name)
    stem = os.path.splitext(os.path.basename(path))[0]
    if stem in OVERLAYS and os.path.samefile(path, preset_path(stem)):
        return preset_paths(OVERLAYS[stem]) + [path]
    return [path]


def presets_paths(names):
    """The files of several presets in load order, each file once (at its first place): with
    `--config robot_eq5_draw --config robot_base` both overlays lie on one robot.yaml, not the second
    overlay's base over the first overlay."""
    out = []
    for name in names:
        for p in preset_paths(name):
            if not any(os.path.samefile(p, q) for q in out):
                out.append(p)
    return out
