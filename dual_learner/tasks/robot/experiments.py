"""The paper's mobile-robot experiments (Sec. 5.2: Figs. 13-20) on the batch engine; each writes
its data, figures and a machine-readable summary.json into an output folder."""
import math
import os
import time

import numpy as np

from ...engine.jobs import LAST_SWEEP, atomic_json, atomic_save, run_jobs
from ...packing import W_MAX_STEPS, pack, pack_world
from ...provenance import finish, footer, now, provenance, write_params
from ...stats import orderings, quartiles, share
from ..common import LEARNERS, STATUS_NAMES, SUCCESS, SweepSummary, learner_cfg
from .batch import robot_job, run_robot_batch
from .kernel import R_CHECKS, R_END, R_RHO, R_STEPS, R_TOTAL, R_W, T_COLS, rollout_robot
from .world import END_GOAL, END_NAMES

# Fig. 20's learned weights (rho_G, rho_B, w_G, w_B) and the paper's converged ratio.
FIG20_WEIGHTS = (0.245, 0.036, 0.224, 0.117)
PAPER_RATIO = (2.9, 0.6)


def weight_ratio(wts):
    """(rho_G + w_G) / (rho_B + w_B) for rows (rho_G, rho_B, w_G, w_B)."""
    wts = np.asarray(wts, float).reshape(-1, 4)
    den = wts[:, 1] + wts[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den != 0.0, (wts[:, 0] + wts[:, 2]) / np.where(den != 0.0, den, 1.0), np.nan)


def ratio_stats(wts):
    """Fig. 20's ratio over runs: mean, sd, median over the runs where it is defined (rho_B + w_B
    != 0), and the same over the runs with w_G, w_B > 0 (the paper's Fig. 20 signs)."""
    wts = np.asarray(wts, float).reshape(-1, 4)
    q = weight_ratio(wts)
    pos = (wts[:, 2] > 0) & (wts[:, 3] > 0)

    def stats(r):
        r = r[np.isfinite(r)]
        return ({"mean": float(r.mean()), "sd": float(r.std()), "median": float(np.median(r))} if r.size
                else {"mean": None, "sd": None, "median": None}) | {"n": int(r.size), "quartiles": quartiles(r)}
    return stats(q) | {"runs": int(len(wts)), "w_positive": stats(q[pos])}


def geometry(cfg):
    rw = cfg["robot_world"]
    return {"arena_size_m": rw["arena_size"], "start_m": rw["start"], "start_heading_deg": rw["start_heading_deg"],
            "heading_range_deg": rw["heading_range_deg"], "goal_m": rw["goal"], "blue_m": rw["blue"],
            "reward_radius_m": (1 - rw["reward_d"]) * rw["sense_range"],
            "reset_radius_m": (1 - rw["reset_d"]) * rw["sense_range"],
            "goal_bearing_from_start_deg": _bearing_deg(rw["start"], rw["goal"], rw["start_heading_deg"]),
            "blue_bearing_from_start_deg": _bearing_deg(rw["start"], rw["blue"], rw["start_heading_deg"]),
            "objects_apart_m": math.dist(rw["goal"], rw["blue"]),
            "start_to_goal_m": math.dist(rw["start"], rw["goal"])}


def _bearing_deg(p, q, heading_deg):
    """phi of q seen from p at the given heading (positive: to the right)."""
    b = math.degrees(math.atan2(q[1] - p[1], q[0] - p[0]))
    return (heading_deg - b + 180.0) % 360.0 - 180.0


def fig13(cfg, out):
    """The arena, drawn like Fig. 13c, with straight-line paths from the start headings."""
    from .plots import plot_arena
    started = now()
    g = geometry(cfg)
    plot_arena(cfg, os.path.join(out, "fig13_arena.png"), title="Arena (Fig. 13c)", note=footer(cfg, "the arena"))
    return finish(cfg, out, {"geometry": g}, started)


def fig14(cfg, out, runs=50, threads=None, learners=tuple(LEARNERS)):
    """Success rate over `runs` runs of at most max_trials trials, mean trials to success, and the
    weight ratio over the successful combined runs."""
    summary = {"runs": runs, "max_trials": cfg["robot_world"]["max_trials"], "geometry": geometry(cfg),
               "success_test": {"headings_deg": cfg["robot_world"]["check_headings_deg"],
                                "after": cfg["robot_world"]["check_after"]},
               "paper_ratio": PAPER_RATIO, "learners": {}}
    started, t0 = now(), time.monotonic()
    chunk = max(1, runs // (4 * (threads or os.cpu_count() or 1)))
    jobs = [robot_job(learner_cfg(cfg, name), np.arange(runs), record_trials=True, label=f"fig14 {name}",
                      chunk=chunk, chunk_dir=os.path.join(out, "chunks")) for name in learners]
    done = run_jobs(jobs, threads, label="fig14")
    shares, trials = {}, {}
    for name, res, core_s in zip(learners, done, LAST_SWEEP["job_busy_s"]):
        ok = res["status"] == SUCCESS
        st = res["success_trial"]
        ends = res["recs"][:, :, R_END][res["recs"][:, :, R_STEPS] > 0].astype(int)
        sh = share(int(ok.sum()), len(ok))
        s = {"success_rate": float(ok.mean()), "success_rate_se": sh["se"], "success_rate_ci95": sh["ci95"],
             "mean_trials_to_success": float(st[ok].mean()) if ok.any() else None,
             "sd_trials_to_success": float(st[ok].std()) if ok.any() else None,
             "trials_to_success_quartiles": quartiles(st[ok]),
             "trials_to_success": [int(t) if o else None for t, o in zip(st, ok)],
             "diverged_runs": int((res["status"] == 2).sum()),
             "goal_arrivals_mean": float(res["arrivals"].mean()),
             "trial_ends": {END_NAMES[e]: int((ends == e).sum()) for e in range(1, 5)},
             "total_steps": int(res["steps"].sum()),
             "core_s": round(core_s, 1)}  # this learner's kernel seconds, summed over the cores
        if ok.any():
            s["weight_ratio"] = ratio_stats(res["weights"][ok])
            s["mean_weights_at_success"] = dict(zip(("rho_G", "rho_B", "w_G", "w_B"),
                                                    res["weights"][ok].mean(axis=0).tolist()))
        summary["learners"][name] = s
        shares[name], trials[name] = (int(ok.sum()), len(ok)), st[ok].tolist()
        atomic_save(os.path.join(out, f"fig14_{name}.npz"), **{k: v for k, v in res.items()})
    # Which differences between the learners are significant (two-sided, 0.05): success shares by the
    # pooled z test, trials to success by the Mann-Whitney U test.
    summary["orderings"] = orderings(shares, trials, list(learners))
    summary["wall_time_s"] = round(time.monotonic() - t0, 1)
    from .plots import plot_fig14
    plot_fig14(summary, os.path.join(out, "fig14.png"), footer(cfg, f"{runs} runs a learner"))
    return finish(cfg, out, summary, started, core_s=round(sum(LAST_SWEEP["job_busy_s"]), 1))


def record_run(cfg, run=0):
    """One run to max_trials (no stop at success) with the weights after every learning trial."""
    c = cfg.with_overrides({"robot_sim.stop_on_success": False})
    res = run_robot_batch(c, [run], record_trials=True, progress=False)
    n = int(res["trials"][0])
    rec = res["recs"][0, :n]
    return {"status": STATUS_NAMES[int(res["status"][0])], "success_trial": int(res["success_trial"][0]),
            "trials": n, "steps": int(res["steps"][0]), "cum_steps": rec[:, R_TOTAL],
            "rho": rec[:, R_RHO:R_RHO + 2], "w": rec[:, R_W:R_W + 2], "ends": rec[:, R_END],
            "checks": rec[:, R_CHECKS], "final": res["weights"][0]}


def first_successful_run(cfg, candidates=50):
    """The first run index in which the combined learner passes the success test (0 if none)."""
    res = run_robot_batch(learner_cfg(cfg, "combined"), np.arange(candidates), progress=False)
    ok = np.nonzero(res["status"] == SUCCESS)[0]
    return int(ok[0]) if ok.size else 0


def fig15(cfg, out, run=0):
    """Weights against time of one combined run and of each learner alone."""
    started = now()
    runs = {name: record_run(learner_cfg(cfg, name), run) for name in LEARNERS}
    summary = {"run": run, "learners": {}}
    for name, r in runs.items():
        summary["learners"][name] = {
            "status": r["status"], "first_success_trial": r["success_trial"] or None, "trials": r["trials"],
            "steps": r["steps"], "final": dict(zip(("rho_G", "rho_B", "w_G", "w_B"), r["final"].tolist())),
            "final_ratio": float(weight_ratio(r["final"])[0]),
            "goal_trials": int((r["ends"] == END_GOAL).sum())}
    from .plots import plot_robot_weights
    plot_robot_weights(runs, os.path.join(out, "fig15.png"), footer(cfg, f"run {run}"))
    atomic_save(os.path.join(out, "fig15.npz"), **{f"{n}_{k}": np.asarray(v) for n, r in runs.items()
                                                   for k, v in r.items() if isinstance(v, np.ndarray)})
    _merge_summary(cfg, out, "fig15", summary, started)
    return summary, runs


def trajectories(cfg, rho, w, headings_deg, use_ico=True, use_rl=True):
    """Paths from the start at each heading (relative to the mean), exploration and learning off.
    Returns [(end name, trace (steps+1, T_COLS))]."""
    pk = pack(cfg)
    W, _ = pack_world(cfg)
    n = int(W[W_MAX_STEPS]) + 1
    out = []
    for h in headings_deg:
        tr = np.zeros((n, T_COLS))
        end, steps = rollout_robot(pk.P, W, pk.grid, pk.reflexes, np.asarray(rho, float), np.asarray(w, float),
                                   math.radians(cfg["robot_world"]["start_heading_deg"] + h), use_ico, use_rl, tr)
        out.append((END_NAMES[int(end)], tr[:steps + 1]))
    return out


CONTROLLERS = {"all weights": (True, True), "ICO zeroed (actor alone)": (False, True),
               "actor zeroed (ICO alone)": (True, False)}


def fig17_20(cfg, out, run=0, n_headings=11, recorded=None):
    """Trajectories with the weights of one combined run at several times (Figs. 17-19) and at its
    end (Fig. 20), with all weights, the ICO part off and the actor part off."""
    started = now()
    r = recorded or record_run(cfg, run)
    headings = np.linspace(-cfg["robot_world"]["heading_range_deg"], cfg["robot_world"]["heading_range_deg"], n_headings)
    marks = {"fig17_3e4_steps": 3e4, "fig19_state_I_7.5e4_steps": 7.5e4, "fig18_2e5_steps": 2e5}
    picks = {}
    for key, step in marks.items():
        i = int(np.searchsorted(r["cum_steps"], step))
        if i < r["trials"]:
            picks[key] = i
    if r["success_trial"]:
        picks["at_first_success"] = r["success_trial"] - 1
    picks["fig20_final"] = r["trials"] - 1
    summary = {"run": run, "headings_deg": headings.tolist(), "states": {}}
    panels = {}
    for key, i in picks.items():
        wts = np.concatenate([r["rho"][i], r["w"][i]])
        st = {"after_trial": i + 1, "at_step": int(r["cum_steps"][i]),
              "weights": dict(zip(("rho_G", "rho_B", "w_G", "w_B"), wts.tolist())),
              "ratio": float(weight_ratio(wts)[0]), "controllers": {}}
        for cname, (ui, ur) in CONTROLLERS.items():
            paths = trajectories(cfg, wts[:2], wts[2:], headings, ui, ur)
            panels[(key, cname)] = paths
            ends = [e for e, _ in paths]
            st["controllers"][cname] = {"ends": ends, "goal_rate": ends.count("goal") / len(ends),
                                        "mean_path_s_to_goal": _mean_time(paths)}
        summary["states"][key] = st
    # The paper's own Fig. 20 weights in this arena.
    st = {"weights": dict(zip(("rho_G", "rho_B", "w_G", "w_B"), FIG20_WEIGHTS)), "controllers": {}}
    for cname, (ui, ur) in CONTROLLERS.items():
        paths = trajectories(cfg, FIG20_WEIGHTS[:2], FIG20_WEIGHTS[2:], headings, ui, ur)
        panels[("paper_fig20_weights", cname)] = paths
        ends = [e for e, _ in paths]
        st["controllers"][cname] = {"ends": ends, "goal_rate": ends.count("goal") / len(ends),
                                    "mean_path_s_to_goal": _mean_time(paths)}
    summary["states"]["paper_fig20_weights"] = st
    from .plots import plot_trajectories
    plot_trajectories(cfg, panels, summary, os.path.join(out, "fig17_20.png"),
                      footer(cfg, f"run {run}, {n_headings} start headings"))
    _merge_summary(cfg, out, "fig17_20", summary, started)
    return summary


def _merge_summary(cfg, out, key, summary, started):
    """Figs. 15 and 17-20 share one folder and one summary.json, a section each (and one provenance)."""
    import json
    path = os.path.join(out, "summary.json")
    doc = {}
    if os.path.exists(path):
        with open(path) as f:
            doc = json.load(f)
    doc[key] = summary
    doc["provenance"] = provenance(cfg, doc.get("provenance", {}).get("started", started))
    write_params(cfg, out)
    atomic_json(path, doc)


def _mean_time(paths):
    t = [tr[-1, 0] for e, tr in paths if e == "goal"]
    return float(np.mean(t)) if t else None


def _warm_runs(cfg):
    run_robot_batch(cfg.with_overrides({"robot_sim.max_trials": 1}), [0], threads=1, progress=False)
    trajectories(cfg, (0.0, 0.0), (0.0, 0.0), [0.0])


# The kernels `dual-learner paper` may compile ahead (dual_learner/warm.py), as in the cart-pole's.
WARM = {"trials": ("robot_eq5_draw", _warm_runs, "kernel.rollout_robot-")}


class RobotSweep(SweepSummary):
    """The robot's sweeps (as Fig. 14): each (variant, learner)'s success share and mean learning
    trials to the first passed success test, and the combined learner's weight ratio."""
    tail_cols = ("success_trial", "arrivals")
    trials_key = "success_trial"

    def rows(self, sw, res, cols):
        super().rows(sw, res, cols)
        cols["success_trial"] += res["success_trial"].tolist()
        cols["arrivals"] += res["arrivals"].tolist()

    def entry(self, sw, res, entry):
        super().entry(sw, res, entry)
        ok = res["status"] == SUCCESS
        if ok.any():
            entry["weight_ratio"] = ratio_stats(res["weights"][ok])

    def head(self, sw):
        head = super().head(sw)
        if "combined" in sw.learners:
            head += ["combined ratio (ρ_G + w_G)/(ρ_B + w_B)", "combined runs with w_G, w_B > 0"]
        return head

    def cells(self, sw, row):
        cells = super().cells(sw, row)
        if "combined" in sw.learners:
            q = row[sw.learners.index("combined")].get("weight_ratio")
            if q is None or q["n"] == 0:
                cells += ["-", "-"]
            else:
                cells += [f"{q['median']:.2f} (median), {q['mean']:.2f} ± {q['sd']:.2f}",
                          f"{q['w_positive']['n']} of {q['runs']}"]
        return cells


SWEEP = RobotSweep()
