"""Kernels compiled ahead of their first use, in a background process beside other work: on a
cold machine `dual-learner paper` compiled one kernel after another, each on one core while the
other waited (minutes in all). Each part is a tiny call of the kernels an experiment uses, with
the same argument types (its preset, one trial), so it leaves in numba's on-disk cache exactly
the entries that the experiment's own process loads later. A part whose kernel has an entry in
the cache already is skipped; a part that fails costs nothing but its time (the experiment then
compiles for itself)."""
import glob
import os
import subprocess
import sys

from .cli import presets_paths


def _one_trial(presets, sim):
    from . import config
    return config.load(presets_paths(presets)).with_overrides({f"{sim}.max_trials": 1})


def _lanes():
    # The paper's preset: the four-lane kernel, as fig6, fig7 and fig8 with it run.
    from .tasks.cartpole.batch import run_batch
    cfg = _one_trial(["paper"], "cartpole_sim").with_overrides({"cartpole_sim.max_trial_steps": 10})
    run_batch(cfg, [(0.0, 0.0)], [0], threads=1, progress=False)


def _cartpole():
    # authors_code's options are outside the four-lane kernel: the scalar kernel, as fig7 and fig8 run it.
    from .tasks.cartpole.batch import run_batch
    cfg = _one_trial(["authors_code"], "cartpole_sim").with_overrides({"cartpole_sim.max_trial_steps": 10})
    run_batch(cfg, [(0.0, 0.0)], [0], threads=1, progress=False)


def _cartpole_rollout():
    from .tasks.cartpole.experiments import FIG9_RHO, FIG9_W, fixed_weight_run
    fixed_weight_run(_one_trial(["paper"], "cartpole_sim"), FIG9_RHO, FIG9_W, steps=10)


def _robot():
    from .tasks.robot.batch import run_robot_batch
    from .tasks.robot.experiments import trajectories
    cfg = _one_trial(["robot_eq5_draw"], "robot_sim")
    run_robot_batch(cfg, [0], threads=1, progress=False)
    trajectories(cfg, (0.0, 0.0), (0.0, 0.0), [0.0])


# part: (the call, the task's cache folder, the kernel whose index says it is cached, experiments)
PARTS = {
    "lanes": (_lanes, "cartpole", "lane_kernel.run_lanes-",
              ("fig6", "fig7", "fig7_paper_range15", "fig8", "fig8_paper_range15")),
    "cartpole": (_cartpole, "cartpole", "kernel.run_many-", ("fig7_authors_code", "fig8_authors_code", "fig12")),
    "cartpole_rollout": (_cartpole_rollout, "cartpole", "kernel.rollout-",
                         ("fig9", "fig9_paper_range15", "fig9_authors_code")),
    "robot": (_robot, "robot", "kernel.rollout_robot-",
              ("fig14", "fig14_robot", "fig14_group_code", "fig15", "fig15_robot")),
}


def cached(part):
    """Whether numba's cache holds an index of the part's kernel (the source version's folder)."""
    _, task, prefix, _ = PARTS[part]
    root = os.environ.get("NUMBA_CACHE_DIR", "")
    return bool(root) and bool(glob.glob(os.path.join(root, f"{task}_*", f"{prefix}*.nbi")))


def needed(names):
    """The parts that the experiments after the first of `names` use, the first does not (it
    compiles its own at once) and the cache does not hold yet, in the order of first use."""
    first = [p for p, (*_, users) in PARTS.items() if names and names[0] in users]
    return [p for p, (*_, users) in PARTS.items()
            if any(n in users for n in names[1:]) and p not in first and not cached(p)]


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
    for p in parts:
        PARTS[p][0]()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
