"""Variants of a gym preset's mapping, measured by trial length (not a test): for a plant on which no
learner succeeds (the success share says nothing then), whether learning lengthens the trials at
all, against the same reflex with learning off (mu = 0, the actor-critic off).

    python scripts/gym_variants.py [--config gym_inverted_double_pendulum] [--runs 3]
        [--out docs/results/gym/inverted_double_pendulum/variants.json]

Each variant (overrides of the preset, VARIANTS below) runs the combined learner, ICO alone and the
reflex alone on runs 0..runs-1; the table gives the mean steps of the first and the last 20 trials
and the longest trial, averaged over the runs, and the successful runs."""
import argparse
import itertools
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

LOWER = {"gym_sim.reflex_components": [1], "gym_sim.reflex_threshold": [0.25], "gym_sim.reflex_gain": [1.0]}
VARIANTS = {"the preset": {}}
for scale, rule, reflex in itertools.product([0.3, 0.6, 1.0], ["authors", "onset"], ["both links", "lower link"]):
    name = f"action_scale {scale}, rule {rule}, reflex on the {reflex}"
    VARIANTS[name] = {"gym_sim.action_scale": scale, "ico_learner.rule": rule, **(LOWER if reflex == "lower link" else {})}
LEARNERS = {"combined": {}, "ico": {"/**.use_rl": False},
            "reflex alone": {"/**.use_rl": False, "ico_learner.mu": 0.0}}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="gym_inverted_double_pendulum")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    from dual_learner import config
    from dual_learner.cli import preset_paths
    from dual_learner.roles import run_in_process
    base = config.load(preset_paths(a.config))
    rows = []
    print("| variant | learner | first 20 trials: mean steps | last 20 | longest | successful runs |")
    print("|---|---|---|---|---|---|")
    for name, over in VARIANTS.items():
        for ln, lo in LEARNERS.items():
            stats, ok = [], 0
            for r in range(a.runs):
                log, _w, s = run_in_process(base.with_overrides({"/**.run": r, **over, **lo}))
                st = [t["steps"] for t in log]
                stats.append((np.mean(st[:20]), np.mean(st[-20:]), max(st)))
                ok += s["status"] == "success"
            m = np.mean(stats, axis=0)
            rows.append({"variant": name, "overrides": over, "learner": ln, "first20": m[0], "last20": m[1],
                         "longest": m[2], "successes": ok, "runs": a.runs})
            print(f"| {name} | {ln} | {m[0]:.1f} | {m[1]:.1f} | {m[2]:.1f} | {ok} of {a.runs} |", flush=True)
    if a.out:
        os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
        with open(a.out, "w") as f:
            json.dump({"config": a.config, "runs": a.runs, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
