"""What the critic's added bases cost (not a test): the `authors_code` actor-critic over the 13 x 25
Fig. 6 grid, one run a point, on one thread, in three forms taken in turns in one process (the
machine's drift is shared):

  lanes      add_bases false, the four-lane kernel (what the preset ran before)
  one run    add_bases false, the one-run kernel (the kernel add_bases must use)
  bases      add_bases true, the one-run kernel (the preset now)

Prints steps/s of each and the ratios to `lanes`; the steps differ between the forms (other runs
learn differently), so the rate per step is the comparison, and the bases' cost per step includes
the larger critic they make.

    python scripts/bench_add_bases.py [--rounds 3] [--learner actor_critic]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--learner", default="actor_critic", choices=("combined", "actor_critic"))
    args = ap.parse_args()
    from dual_learner import config
    from dual_learner.cli import presets_paths
    from dual_learner.tasks.cartpole.batch import run_batch
    from dual_learner.tasks.cartpole.experiments import grid_axes
    from dual_learner.tasks.common import learner_cfg
    base = learner_cfg(config.load(presets_paths(["authors_code"])), args.learner)
    forms = {"lanes": (base.with_overrides({"actor_critic.add_bases": False}), "auto"),
             "one run": (base.with_overrides({"actor_critic.add_bases": False}), "scalar"),
             "bases": (base.with_overrides({"actor_critic.add_bases": True}), "auto")}
    thetas, xs = grid_axes(13, 25)
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    inits = np.column_stack([X.ravel(), T.ravel()])
    runs = np.arange(len(inits))
    for cfg, kernel in forms.values():  # compile and warm up
        run_batch(cfg, inits[:4], runs[:4], threads=1, chunk=4, progress=False, kernel=kernel)
    rates = {k: [] for k in forms}
    for r in range(args.rounds):
        for name, (cfg, kernel) in forms.items():
            t = time.perf_counter()
            res = run_batch(cfg, inits, runs, threads=1, chunk=200, progress=False, kernel=kernel)
            rates[name].append(res["steps"].sum() / (time.perf_counter() - t))
            print(f"round {r + 1}: {name:8s} {rates[name][-1] / 1e6:.2f} M steps/s", flush=True)
    ref = statistics.median(rates["lanes"])
    print(f"\n| form | M steps/s (median of {args.rounds}) | ratio to lanes |\n|---|---|---|")
    for name in forms:
        m = statistics.median(rates[name])
        print(f"| {name} | {m / 1e6:.2f} | {m / ref:.2f} |")


if __name__ == "__main__":
    main()
