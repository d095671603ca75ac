"""Kernels compiled ahead of their first use, in a background process beside other work: on a
cold machine `dual-learner paper` compiled one kernel after another, each on one core while the
other waited (minutes in all). Each task's experiments module lists its parts (WARM): a one-trial
call of the kernels with an experiment's argument types, so that it leaves in numba's on-disk
cache exactly the entries that the experiment's own process loads later. A part whose kernel has
an entry in the cache already is skipped; a part that fails costs nothing but its time (the
experiment then compiles for itself)."""
import glob
import os
import subprocess
import sys

from . import tasks

# Which of `paper`'s experiments use which part ("task.part"), in the order of first use.
USERS = {
    "cartpole.lanes": ("fig6", "fig7", "fig7_paper_range15", "fig8", "fig8_paper_range15"),
    "cartpole.scalar": ("fig7_authors_code", "fig8_authors_code", "fig12"),
    "cartpole.rollout": ("fig9", "fig9_paper_range15", "fig9_authors_code"),
    "robot.trials": ("fig14", "fig14_robot", "fig14_group_code", "fig15", "fig15_robot"),
}


def _part(name):
    task, part = name.split(".")
    return task, tasks.get(task).load("experiments").WARM[part]


def cached(name):
    """Whether numba's cache holds an index of the part's kernel (the source version's folder)."""
    task, (_, _, prefix) = _part(name)
    root = os.environ.get("NUMBA_CACHE_DIR", "")
    folder = tasks.MODULES[task].rsplit(".", 1)[-1]  # numba names a file's folder after its package
    return bool(root) and bool(glob.glob(os.path.join(root, f"{folder}_*", f"{prefix}*.nbi")))


def every_part():
    """Every registered task's parts (its experiments module's WARM), in the registry's order."""
    return [f"{t.name}.{p}" for t in tasks.every() for p in getattr(t.load("experiments"), "WARM", {})]


def uncached(parts=None):
    """The parts among `parts` (every task's if None) that the cache does not hold yet, in their order."""
    return [p for p in (every_part() if parts is None else parts) if not cached(p)]


def needed(names):
    """The parts that the experiments after the first of `names` use, the first does not (it
    compiles its own at once) and the cache does not hold yet, in the order of first use."""
    first = [p for p, users in USERS.items() if names and names[0] in users]
    return uncached([p for p, users in USERS.items() if any(n in users for n in names[1:]) and p not in first])


def start(parts):
    """A background process compiling `parts` at a lower priority (the foreground's work first);
    None when there is nothing to compile. Its output is discarded: the experiments say their own."""
    if not parts:
        return None
    return subprocess.Popen([sys.executable, "-m", "dual_learner.warm", *parts], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, preexec_fn=lambda: os.nice(5))


def stop(proc):
    if proc is not None and proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            proc.kill()


def main(parts):
    from . import config
    from .cli import presets_paths
    for name in parts:
        _, (preset, call, _) = _part(name)
        call(config.load(presets_paths([preset])))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
