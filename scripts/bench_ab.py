"""Two checkouts' engines side by side (not a test): the same one-thread sweep run at the same
time in this checkout and in another one, each process pinned to its own core, then with the
cores swapped, for a number of rounds. The machine's speed drifts by tens of percent within
minutes; two processes running at once see the same drift, so their ratio is the stable figure.

    python scripts/bench_ab.py ../other-checkout [--rounds 3] [--learner combined] [--task robot]

The sweep: one learner over the 13 x 25 Fig. 6 grid, one run a point, chunks of 200 runs in
both checkouts (whatever their fig6 uses), whole learning runs, timed twice after a warm-up. Each checkout compiles into its own
numba cache (~/.cache/dual_learner/numba/<hash of its sources>, as the package picks it), the first
round included. --task robot: the robot's learning runs instead (preset robot_eq5_draw, 40 runs of
the learner, as fig14 runs them), in steps/s likewise.
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHUNK = 200  # the same in both checkouts: the comparison is of the kernels


def worker(repo, learner, reps, task="cartpole"):
    """Runs in the checkout `repo` (its package first on the path) and prints each timing's rate."""
    sys.path.insert(0, repo)
    import numpy as np

    from dual_learner import config
    if task == "robot":
        from dual_learner.tasks.robot.batch import run_robot_batch
        from dual_learner.tasks.task import learner_cfg
        cfg = config.load([os.path.join(repo, "config", f) for f in ("robot.yaml", "robot_eq5_draw.yaml")])
        cfg = learner_cfg(cfg, learner)
        run_robot_batch(cfg, np.arange(2), threads=1, progress=False)
        for _ in range(reps):
            t = time.perf_counter()
            r = run_robot_batch(cfg, np.arange(40), threads=1, progress=False)
            print(r["steps"].sum() / (time.perf_counter() - t), flush=True)
        return
    try:
        from dual_learner.tasks.cartpole.batch import run_batch
    except ImportError:  # a checkout from before the engine imported no task
        from dual_learner.engine.sweep import run_batch
    from dual_learner.tasks.cartpole.experiments import grid_axes
    try:
        from dual_learner.tasks.common import learner_cfg
    except ImportError:  # a checkout from before the learner variants moved
        from dual_learner.tasks.cartpole.experiments import learner_cfg
    cfg = learner_cfg(config.load(os.path.join(repo, "config", "paper.yaml")), learner)
    thetas, xs = grid_axes(13, 25)
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    inits = np.column_stack([X.ravel(), T.ravel()])
    run_batch(cfg, inits[:8], np.arange(8), threads=1, chunk=CHUNK, progress=False)
    for _ in range(reps):
        t = time.perf_counter()
        r = run_batch(cfg, inits, np.arange(len(inits)), threads=1, chunk=CHUNK, progress=False)
        print(r["steps"].sum() / (time.perf_counter() - t), flush=True)


def launch(repo, core, learner, reps, task="cartpole"):
    sys.path.insert(0, HERE)
    from dual_learner import numba_cache_dir, source_hash  # an older checkout does not pick its own
    cache = os.path.join(os.path.dirname(numba_cache_dir()), source_hash(os.path.join(repo, "dual_learner")))
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", repo, "--learner", learner, "--reps", str(reps),
           "--task", task]
    if hasattr(os, "sched_setaffinity"):
        cmd = ["taskset", "-c", str(core)] + cmd
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, text=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("other", nargs="?", help="the other checkout (the baseline)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--learner", default="combined", choices=("combined", "actor_critic", "ico"))
    ap.add_argument("--task", default="cartpole", choices=("cartpole", "robot"))
    ap.add_argument("--reps", type=int, default=2, help=argparse.SUPPRESS)
    ap.add_argument("--worker", metavar="REPO", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args.worker, args.learner, args.reps, args.task)
    if not args.other or not os.path.isdir(os.path.join(args.other, "dual_learner")):
        ap.error("give the path of another checkout of dual_learner (the baseline)")
    if (os.cpu_count() or 1) < 2:
        ap.error("needs two cores: the two checkouts run at the same time")
    other = os.path.abspath(args.other)
    rates = {"this": [], "other": []}
    for rnd in range(args.rounds):
        for swap in (0, 1):
            procs = {"this": launch(HERE, swap, args.learner, args.reps, args.task),
                     "other": launch(other, 1 - swap, args.learner, args.reps, args.task)}
            out = {k: [float(v) for v in p.communicate()[0].split()] for k, p in procs.items()}
            if any(p.returncode for p in procs.values()):
                sys.exit("a worker failed")
            for k in rates:
                rates[k] += out[k]
            print(f"round {rnd + 1}, this checkout on core {swap}: this "
                  + " ".join(f"{v / 1e6:.2f}" for v in out["this"]) + " | other "
                  + " ".join(f"{v / 1e6:.2f}" for v in out["other"]) + " M steps/s", flush=True)
    this, base = statistics.mean(rates["this"]), statistics.mean(rates["other"])
    pairs = [a / b for a, b in zip(rates["this"], rates["other"])]
    print(f"{args.task}, {args.learner}, one thread: this {this / 1e6:.2f}, other {base / 1e6:.2f} M steps/s (means of "
          f"{len(pairs)} timings); this / other = {this / base:.3f} (paired ratios {min(pairs):.2f}-{max(pairs):.2f})")


if __name__ == "__main__":
    main()
