"""Where a result comes from: every results folder holds params.yaml (the fully resolved
parameters, enough to rerun it) and its summary.json a `provenance` block (the package's version and
commit, the command line, the presets, seeds and combination, the machine, the versions of numba
and numpy, the start and end times)."""
import datetime
import os
import platform
import subprocess
import sys

from . import config as config_mod

PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def presets(cfg):
    """The files a Config was read from, by name (`paper + paper_range15`)."""
    names = [os.path.splitext(os.path.basename(p.strip()))[0] for p in cfg.source.split(" + ")]
    return " + ".join(names)


def git_state(root=PACKAGE_ROOT):
    """(commit, dirty) of the checkout the package runs from, or (None, None) outside one."""
    if not os.path.exists(os.path.join(root, ".git")):
        return None, None
    try:
        commit = subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10).stdout.strip() or None
        dirty = bool(subprocess.run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no"],
                                    capture_output=True, text=True, timeout=10).stdout.strip())
    except (OSError, subprocess.SubprocessError):
        return None, None
    return commit, dirty


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def provenance(cfg, started, argv=None, **extra):
    """The provenance block of a results folder run from Config `cfg`, started at `started`
    (`now()`); extra entries (core seconds, runs) are added as given."""
    from importlib.metadata import PackageNotFoundError, version

    import numba
    import numpy as np
    try:
        pkg = version("dual_learner")
    except PackageNotFoundError:
        pkg = None
    commit, dirty = git_state()
    m = cfg["mixer"]
    out = {
        "package_version": pkg, "git_commit": commit, "git_dirty": dirty,
        "command": " ".join([os.path.basename(sys.argv[0])] + list(sys.argv[1:] if argv is None else argv)),
        "presets": presets(cfg), "config_files": cfg.source, "task": m["task"], "seed": m["seed"],
        "run": m["run"], "combination": m["combination"], "use_ico": m["use_ico"], "use_rl": m["use_rl"],
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(), "platform": platform.platform()},
        "python": platform.python_version(), "numba": numba.__version__, "numpy": np.__version__,
        "started": started, "ended": now(),
    }
    out.update(extra)
    return out


def footer(cfg, what):
    """One line for a figure: what ran (grid, runs), the presets and seed, the package version."""
    commit, dirty = git_state()
    at = f" {commit[:8]}{'+' if dirty else ''}" if commit else ""
    return (f"{what} · preset {presets(cfg)} · seed {cfg['mixer']['seed']} · combination "
            f"{cfg['mixer']['combination']} · dual_learner{at}")


def write_params(cfg, out):
    """params.yaml: every parameter of every node, as `--config` and `--params-file` read it."""
    import yaml

    from .io import atomic_write_text
    atomic_write_text(os.path.join(out, "params.yaml"),
                      "# The fully resolved parameters of this results folder (dual_learner).\n"
                      + yaml.safe_dump(config_mod.to_dict(cfg), sort_keys=False))


def finish(cfg, out, summary, started, **extra):
    """Every results folder: params.yaml and summary.json with its provenance."""
    from .io import atomic_json
    summary["provenance"] = provenance(cfg, started, **extra)
    write_params(cfg, out)
    atomic_json(os.path.join(out, "summary.json"), summary)
    return summary
