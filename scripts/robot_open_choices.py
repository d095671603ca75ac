"""The robot task's open choices, one at a time against the robot preset: Fig. 14's success rates,
trials to success and weight ratio for the three learners (50 runs each by default). Prints a
markdown table; writes it and the raw numbers to --out."""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner import config  # noqa: E402
from dual_learner.engine.kernel import SUCCESS  # noqa: E402
from dual_learner.engine.sweep import atomic_json, atomic_write_text, run_robot_batch  # noqa: E402
from dual_learner.experiments import LEARNERS  # noqa: E402
from dual_learner.robot_experiments import weight_ratio  # noqa: E402

VARIANTS = {
    "preset (config/robot.yaml)": {},
    "success test only after a goal arrival": {"robot_sim.check_after": "goal"},
    "td_terminal: absorbing": {"actor_critic.td_terminal": "absorbing"},
    "td_terminal: bootstrap": {"actor_critic.td_terminal": "bootstrap"},
    "reward_mode: entry": {"robot_sim.reward_mode": "entry"},
    "noise_decay: 200 (the group's code)": {"actor_critic.noise_decay": 200.0},
    "noise_decay: 5": {"actor_critic.noise_decay": 5.0},
    "ICO threshold 0.3 rad": {"ico_learner.threshold": 0.3},
    "wheel_base 0.8 m (half the turn rate)": {"robot_sim.wheel_base": 0.8},
    "actor on phi / pi": {"actor_critic.actor_inputs": "scaled"},
    "arena 8 m": {"robot_sim.arena_size": 8.0},
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "..", "config", "robot.yaml"))
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--out", default="results/robot_open_choices")
    args = ap.parse_args(argv)
    base = config.load(args.config)
    raw = {}
    lines = ["| variant | combined: success, trials | actor-critic | ICO | combined ratio (rho_G + w_G)/(rho_B + w_B) |",
             "|---|---|---|---|---|"]
    t0 = time.monotonic()
    for name, ov in VARIANTS.items():
        cells, raw[name] = [], {"overrides": ov}
        ratio = "-"
        for ln in ("combined", "actor_critic", "ico"):
            cfg = base.with_overrides({**ov, **LEARNERS[ln]})
            r = run_robot_batch(cfg, np.arange(args.runs), progress=False)
            ok = r["status"] == SUCCESS
            mt = float(r["success_trial"][ok].mean()) if ok.any() else None
            raw[name][ln] = {"success_rate": float(ok.mean()), "mean_trials": mt}
            cells.append(f"{100 * ok.mean():.0f} %, {'-' if mt is None else f'{mt:.0f}'}")
            if ln == "combined" and ok.any():
                q = weight_ratio(r["weights"][ok])
                ratio = f"{np.median(q):.2f} (median), {q.mean():.2f} +- {q.std():.2f}"
                raw[name][ln]["ratio_median"] = float(np.median(q))
        lines.append(f"| {name} | {cells[0]} | {cells[1]} | {cells[2]} | {ratio} |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + f"\n\n{args.runs} runs per learner and variant, {time.monotonic() - t0:.0f} s.\n"
    os.makedirs(args.out, exist_ok=True)
    atomic_write_text(os.path.join(args.out, "table.md"), text)
    atomic_json(os.path.join(args.out, "summary.json"), raw)
    print(text)


if __name__ == "__main__":
    main()
