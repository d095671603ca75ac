"""The ICO-alone Fig. 6 area under open choices of the cart-pole task (not a test).

One change at a time to the paper preset; each variant is a reduced Fig. 6 sweep of ICO alone.
Writes OUT/ico_open_choices.json and prints a Markdown table."""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner import config  # noqa: E402
from dual_learner.cli import preset_path  # noqa: E402
from dual_learner.engine.sweep import atomic_json  # noqa: E402
from dual_learner.tasks.cartpole.experiments import fig6  # noqa: E402

VARIANTS = [
    ("the preset", {}),
    ("mu = 0.01", {"ico_learner.mu": 0.01}),
    ("mu = 0.5", {"ico_learner.mu": 0.5}),
    ("mu = 1.0", {"ico_learner.mu": 1.0}),
    ("inputs raw (not scaled)", {"ico_learner.inputs": "raw"}),
    ("scaled inputs not clipped", {"cartpole_sim.input_clip": False}),
] + [
    (f"x_dot, theta_dot half ranges {xd} m/s, {thd} rad/s",
     {"cartpole_sim.input_range": [2.4, xd, 0.20943951023931956, thd]})
    for xd, thd in [(1.0, 1.0), (1.5, 1.5), (2.0, 2.0), (2.5, 2.0), (3.5, 1.5), (1.5, 2.0)]
] + [
    ("reflex at 2.2 m, 10 deg", {"cartpole_sim.reflex_x": 2.2, "cartpole_sim.reflex_theta_deg": 10.0}),
    ("no friction", {"cartpole_sim.friction": False}),
    ("initial velocities drawn every trial", {"cartpole_sim.init_noise_per_trial": True}),
    ("initial velocity noise x10", {"cartpole_sim.init_noise_xdot": 0.07, "cartpole_sim.init_noise_thetadot": 0.04}),
    ("at most 100 trials", {"cartpole_sim.max_trials": 100}),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="results/ico_open_choices")
    ap.add_argument("--grid", type=int, nargs=2, default=[13, 25], metavar=("N_THETA", "N_X"))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    base = config.load(preset_path("paper"))
    rows = []
    for label, over in VARIANTS:
        t = time.monotonic()
        s = fig6(base.with_overrides(over), os.path.join(args.out, f"v{len(rows):02d}"), args.grid[0],
                 args.grid[1], args.runs, learners=("ico",))
        a = s["learners"]["ico"]["areas_percent"]
        rows.append({"variant": label, "overrides": over, "areas_percent": a,
                     "mean_trials_to_success": s["learners"]["ico"]["mean_trials_to_success"],
                     "wall_time_s": round(time.monotonic() - t, 1)})
        print(f"| {label} | {a['mean_rate']:.1f} / {a['any_success']:.1f} / {a['majority']:.1f} | "
              f"{rows[-1]['mean_trials_to_success'] or float('nan'):.1f} |", flush=True)
    atomic_json(os.path.join(args.out, "ico_open_choices.json"), {"grid": args.grid, "runs": args.runs,
                                                                   "variants": rows})


if __name__ == "__main__":
    main()
