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
from dual_learner.engine.sweep import atomic_json, atomic_write_text, run_robot_batch  # noqa: E402
from dual_learner.tasks.cartpole.experiments import LEARNERS  # noqa: E402
from dual_learner.tasks.common import SUCCESS  # noqa: E402
from dual_learner.tasks.robot.experiments import weight_ratio  # noqa: E402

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

# The group's robot controller (docs/OPEN_CHOICES.md), where it can be expressed with this world's
# parameters, one at a time and together.
GROUP = {"robot_sim.reset_d": 0.883, "mixer.zeta_alone": False, "actor_critic.tau": 0.5,
         "actor_critic.td_clip": 1.0, "robot_sim.heading_range_deg": 60.0, "actor_critic.noise_decay": 200.0}
GROUP_VARIANTS = {
    "preset (config/robot.yaml)": {},
    "white exploration noise (noise_filter 1)": {"actor_critic.noise_filter": 1.0},
    "reset radius 0.39 of the reward radius (reset_d 0.883)": {"robot_sim.reset_d": 0.883},
    "a lone learner not halved (zeta_alone false)": {"mixer.zeta_alone": False},
    "gamma 0.98 (tau 0.5), delta clipped to +-1": {"actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0},
    "learning starts in +-60 deg": {"robot_sim.heading_range_deg": 60.0},
    "the group's controller, all of the above but the noise": GROUP,
    "the group's controller and white noise": {**GROUP, "actor_critic.noise_filter": 1.0},
    "white noise and the 0.39 reset radius": {"actor_critic.noise_filter": 1.0, "robot_sim.reset_d": 0.883},
}
# The low-pass filter's two effects apart: its small amplitude and its correlation with phi.
NOISE_SCALE = (0.01 / 1.99) ** 0.5  # the filter's output std per unit draw
NOISE_VARIANTS = {
    "preset (low-pass noise)": {},
    "white noise": {"actor_critic.noise_filter": 1.0},
    "white noise at the filter's amplitude (xi 5 x 0.071)": {"actor_critic.noise_filter": 1.0,
                                                             "actor_critic.xi": 5.0 * NOISE_SCALE},
    "low-pass noise at white noise's amplitude (xi 5 / 0.071)": {"actor_critic.xi": 5.0 / NOISE_SCALE},
}
# Remedies for the orbiting actor: readings of open choices first, then departures from the text.
REMEDY_VARIANTS = {
    "preset (config/robot.yaml)": {},
    "reading: filter constant 0.05 (e <- 0.95 e + 0.05 n)": {"actor_critic.noise_filter": 0.05},
    "reading: filter constant 0.2": {"actor_critic.noise_filter": 0.2},
    "reading: Eq. 5's epsilon from the unit draw (eligibility_noise draw)": {"actor_critic.eligibility_noise": "draw"},
    "reading: delta = 0 at a trial's end (td_terminal none)": {"actor_critic.td_terminal": "none"},
    "reading: reset radius 0.39 of the reward radius and eligibility_noise draw":
        {"robot_sim.reset_d": 0.883, "actor_critic.eligibility_noise": "draw"},
    "reading: eligibility_noise draw and td_terminal none":
        {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none"},
    "departure: exploration capped at 0.5 (exploration_cap 0.1)": {"actor_critic.exploration_cap": 0.1},
    "departure: the group's 3 x 3 critic on [-2, 2] (width 1)":
        {"actor_critic.critic_counts": [3, 3], "actor_critic.critic_centres": [-2.0, 0.0, 2.0, -2.0, 0.0, 2.0],
         "actor_critic.critic_widths": [1.0] * 6},
    "departure: the group's controller (all of GROUP, cap, delta = 0 at the end, 3 x 3 critic)":
        {**GROUP, "actor_critic.exploration_cap": 0.1, "actor_critic.td_terminal": "none",
         "actor_critic.critic_counts": [3, 3], "actor_critic.critic_centres": [-2.0, 0.0, 2.0, -2.0, 0.0, 2.0],
         "actor_critic.critic_widths": [1.0] * 6},
}
# The two readings that help (Eq. 5's epsilon from the draw, delta = 0 at the end), with one more choice each.
DRAW = {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none"}
DRAW_VARIANTS = {
    "draw and delta = 0 at the end": DRAW,
    "... and a lone learner not halved": {**DRAW, "mixer.zeta_alone": False},
    "... and noise_decay 200": {**DRAW, "actor_critic.noise_decay": 200.0},
    "... and the 0.39 reset radius": {**DRAW, "robot_sim.reset_d": 0.883},
    "... and filter constant 0.2": {**DRAW, "actor_critic.noise_filter": 0.2},
    "... and gamma 0.98, delta clipped": {**DRAW, "actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0},
}
SETS = {"open": VARIANTS, "group": GROUP_VARIANTS, "noise": NOISE_VARIANTS, "remedies": REMEDY_VARIANTS,
        "draw": DRAW_VARIANTS}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "..", "config", "robot.yaml"))
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--out", default="results/robot_open_choices")
    ap.add_argument("--set", choices=sorted(SETS), default="open", help="which variants")
    args = ap.parse_args(argv)
    base = config.load(args.config)
    raw = {}
    lines = ["| variant | combined: success, trials | actor-critic | ICO | combined ratio (rho_G + w_G)/(rho_B + w_B) "
             "| combined runs with w_G, w_B > 0 |", "|---|---|---|---|---|---|"]
    t0 = time.monotonic()
    for name, ov in SETS[args.set].items():
        cells, raw[name] = [], {"overrides": ov}
        ratio, signs = "-", "-"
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
                w = r["weights"][ok]
                signs = f"{int(((w[:, 2] > 0) & (w[:, 3] > 0)).sum())} of {int(ok.sum())}"
        lines.append(f"| {name} | {cells[0]} | {cells[1]} | {cells[2]} | {ratio} | {signs} |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + f"\n\n{args.runs} runs per learner and variant, {time.monotonic() - t0:.0f} s.\n"
    os.makedirs(args.out, exist_ok=True)
    atomic_write_text(os.path.join(args.out, "table.md"), text)
    atomic_json(os.path.join(args.out, "summary.json"), raw)
    print(text)


if __name__ == "__main__":
    main()
