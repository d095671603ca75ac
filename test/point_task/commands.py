"""The point task's subcommand of `dual-learner` (point_runs: a few learning runs on the batch
engine), which the CLI finds through the registry with no line of its own naming it."""
import os

from dual_learner.commands import Command, positive

PRESET = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "point.yaml")


def _options(sp):
    sp.add_argument("--runs", type=positive, default=3)


def _run(cfg, args):
    import json

    import numpy as np

    from .batch import run_point_batch
    res = run_point_batch(cfg, np.arange(args.runs), threads=args.threads or 1)
    summary = {"runs": args.runs, "successes": int((res["status"] == 1).sum()), "trials": res["trials"].tolist()}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f)
    return [("point_runs", summary)]


COMMANDS = [Command("point_runs", "the point mass: a few learning runs", "results/point_runs", _run, _options,
                    preset=PRESET)]


def show(name, summary):
    print(f"== {name}")
    print(f"  {summary['successes']} of {summary['runs']} runs succeeded; trials {summary['trials']}")
