"""The robot's actor, measured step by step: the correlation of the noise Eq. 5 uses with phi_G
inside and outside the green reward circle, and where the actor's w_G changes (inside the circle
or outside), for the robot preset (low-pass noise), with white noise, and with Eq. 5's epsilon from
the unfiltered draw (robot_eq5_draw). The graph's roles are
stepped in this process (dual_learner.roles), so these are the runs of the graph and engine."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner import config  # noqa: E402
from dual_learner.io import atomic_json  # noqa: E402
from dual_learner.roles import S_N, ActorCritic, IcoLearner, Mixer, make_sim  # noqa: E402


def measure(cfg, trials):
    sim, ico, ac, mx = make_sim(cfg), IcoLearner(cfg), ActorCritic(cfg), Mixer(cfg)
    reward_d = cfg["robot_world"]["reward_d"]
    rows = []          # (n, phi_G, inside green)
    dw = {"inside": 0.0, "outside": 0.0}
    w_trials = []
    prev_w = ac.w.copy()
    inside_prev = False
    while sim.learning < trials and not sim.done:
        obs = sim.observation()
        o_i, o_r = ico.on_observation(obs), ac.on_observation(obs)
        # The update just made learned from the previous step: attribute it to where that step was.
        dw["inside" if inside_prev else "outside"] += ac.w[0] - prev_w[0]
        prev_w = ac.w.copy()
        if obs.last:
            if not obs.check:
                w_trials.append(float(ac.w[0]))
            sim.next_trial()
            inside_prev = False
            continue
        inside_prev = sim.D[0] > reward_d
        if not obs.check:
            rows.append((ac.S[S_N], obs.raw[0], inside_prev))
        sim.step(mx.combine(o_i, o_r, True, True))
    a = np.array(rows)
    out = {}
    for name, sel in (("inside", a[:, 2] == 1.0), ("outside", a[:, 2] == 0.0)):
        n, phi = a[sel, 0], a[sel, 1]
        out[f"corr_noise_phiG_{name}"] = float(np.corrcoef(n, phi)[0, 1]) if sel.sum() > 2 else None
        out[f"steps_{name}"] = int(sel.sum())
    out["dw_G_inside"], out["dw_G_outside"] = dw["inside"], dw["outside"]
    out["w_G_after_trials"] = w_trials
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "..", "config", "robot.yaml"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--out", default="results/robot_mechanism")
    args = ap.parse_args(argv)
    base = config.load(args.config).with_overrides({"robot_sim.check_after": "never"})
    result = {}
    scale = (0.01 / 1.99) ** 0.5  # the filter's output std per unit draw
    for label, ov in (("low-pass noise (preset)", {}), ("white noise", {"actor_critic.noise_filter": 1.0}),
                      ("white noise, the filter's amplitude", {"actor_critic.noise_filter": 1.0,
                                                               "actor_critic.xi": 5.0 * scale}),
                      ("low-pass noise, white noise's amplitude", {"actor_critic.xi": 5.0 / scale}),
                      ("low-pass noise, Eq. 5's epsilon from the draw (robot_eq5_draw)",
                       {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none",
                        "mixer.zeta_alone": False})):
        per_run = [measure(base.with_overrides({**ov, "/**.run": r}), args.trials) for r in range(args.runs)]
        result[label] = per_run
        keys = ("corr_noise_phiG_inside", "corr_noise_phiG_outside", "dw_G_inside", "dw_G_outside")
        mean = {k: float(np.mean([p[k] for p in per_run if p[k] is not None])) for k in keys}
        final = [p["w_G_after_trials"][-1] for p in per_run]
        print(f"{label}: " + ", ".join(f"{k} {v:+.3f}" for k, v in mean.items())
              + f"; w_G after {args.trials} trials: " + ", ".join(f"{w:+.3f}" for w in final), flush=True)
    atomic_json(os.path.join(args.out, "summary.json"), result)


if __name__ == "__main__":
    main()
