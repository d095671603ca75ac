"""The paper's cart-pole experiments carried over to the double pole, on the batch engine: a
Fig. 6-like success map over the two poles' initial angles, a Fig. 7-like comparison at two
starts and the weights per trial (Fig. 8-like). Each writes its data, figure and summary.json
(with provenance) into an output folder. Besides the success share (with its binomial error)
each reports the runs' longest trial, which still says how far a learner got where none succeeds."""
import os
import time

import numpy as np

from ...engine.jobs import LAST_SWEEP, atomic_save, run_jobs
from ...provenance import finish, footer, now
from ...stats import share
from ..common import LEARNERS, STATUS_NAMES, SUCCESS, learner_cfg
from .batch import batch_job, run_batch
from .kernel import REC_RHO, REC_STEPS, REC_W

# Fig. 7-like starts (x [m], theta1 [deg], theta2 [deg]): the lower pole tilted, and the two
# poles tilted apart, which excites the plant's fast unstable mode (docs/REPORT.md).
STARTS = {"a_lower_tilted": (0.0, 2.0, 0.0), "b_apart": (0.0, 2.0, -2.0)}


def map_axes(n):
    if n < 1:
        raise ValueError(f"the grid is empty ({n} x {n})")
    return np.linspace(-10.0, 10.0, n)


def _learner_summary(res, dt):
    ok = res["status"] == SUCCESS
    s = share(int(ok.sum()), len(ok))
    return {"success_rate": s["share"], "success_rate_se": s["se"], "success_ci95": s["ci95"],
            "mean_trials_to_success": float(res["trials"][ok].mean()) if ok.any() else None,
            "longest_trial_s": {q: float(np.percentile(res["longest"], p) * dt) for q, p in
                                (("median", 50), ("q25", 25), ("q75", 75), ("max", 100))},
            "diverged_runs": int((res["status"] == 2).sum()), "total_steps": int(res["steps"].sum())}


def superiority(a, b):
    """P(a > b) + P(a = b) / 2 over all pairs: how often one learner's run lasted longer than
    another's (0.5: no difference; 1: every run longer)."""
    a, b = np.asarray(a, float)[:, None], np.asarray(b, float)[None, :]
    return float((a > b).mean() + 0.5 * (a == b).mean())


def versus(learners, res):
    """The combined learner against each lone learner: the difference in success share with its
    binomial standard error (from the learners' summaries), and the probability that its longest
    trial is the longer (from the runs `res`)."""
    c = learners["combined"]
    return {name: {"success_difference": c["success_rate"] - o["success_rate"],
                   "success_difference_se": float(np.hypot(c["success_rate_se"], o["success_rate_se"])),
                   "longer_trial_probability": superiority(res["combined"]["longest"], res[name]["longest"])}
            for name, o in learners.items() if name != "combined"}


def fig6(cfg, out, n=9, runs=5, threads=None, learners=tuple(LEARNERS)):
    """Success maps over (theta1, theta2) in [-10, 10] deg at x = 0, `runs` runs a point."""
    th = map_axes(n)
    if runs < 1:
        raise ValueError("runs must be at least 1")
    T1, T2 = np.meshgrid(th, th, indexing="ij")
    pts = np.column_stack([np.zeros(T1.size), T1.ravel(), T2.ravel()])
    inits = np.repeat(pts, runs, axis=0)
    run_ids = np.arange(len(inits))
    dt = cfg["double_pole_sim"]["dt"]
    summary = {"grid": {"theta1_deg": th.tolist(), "theta2_deg": th.tolist(), "x_m": 0.0, "runs": runs},
               "learners": {}}
    started, t0 = now(), time.monotonic()
    jobs = [batch_job(learner_cfg(cfg, name), inits, run_ids, label=f"double_pole fig6 {name}", chunk=25,
                      chunk_dir=os.path.join(out, "chunks")) for name in learners]
    maps, longest, results = {}, {}, {}
    for name, res, core_s in zip(learners, run_jobs(jobs, threads, label="double_pole fig6"), LAST_SWEEP["job_busy_s"]):
        results[name] = res
        ok = (res["status"] == SUCCESS).reshape(n, n, runs)
        maps[name] = ok.mean(axis=2)
        longest[name] = np.median(res["longest"].reshape(n, n, runs), axis=2) * dt
        summary["learners"][name] = {**_learner_summary(res, dt), "core_s": round(core_s, 1)}
        atomic_save(os.path.join(out, f"fig6_{name}.npz"), rate=maps[name], longest_s=longest[name],
                    status=res["status"].reshape(n, n, runs), theta_deg=th)
    if "combined" in results:
        summary["combined_versus"] = versus(summary["learners"], results)
    summary["wall_time_s"] = round(time.monotonic() - t0, 1)
    from .plots import plot_map
    plot_map(maps, longest, th, summary, os.path.join(out, "fig6.png"), footer(cfg, f"grid {n} x {n}, {runs} runs a point"))
    return finish(cfg, out, summary, started, core_s=round(sum(LAST_SWEEP["job_busy_s"]), 1))


def fig7(cfg, out, runs=25, threads=None, starts=STARTS):
    """The three learners at two starts: success share with its binomial error, trials to success
    and the longest trial."""
    dt = cfg["double_pole_sim"]["dt"]
    summary = {"runs": runs, "points": {}}
    started, core_s = now(), 0.0
    for key, init in starts.items():
        summary["points"][key] = {"x_m": init[0], "theta1_deg": init[1], "theta2_deg": init[2], "learners": {}}
        results = {}
        for name in LEARNERS:
            res = run_batch(learner_cfg(cfg, name), [init] * runs, np.arange(runs), threads=threads, chunk=5,
                            label=f"double_pole fig7 {key} {name}")
            core_s += sum(LAST_SWEEP["job_busy_s"])
            results[name] = res
            summary["points"][key]["learners"][name] = {
                **_learner_summary(res, dt),
                "trials_to_success": [int(t) if s == SUCCESS else None for t, s in zip(res["trials"], res["status"])]}
        summary["points"][key]["combined_versus"] = versus(summary["points"][key]["learners"], results)
    from .plots import plot_fig7
    plot_fig7(summary, os.path.join(out, "fig7.png"), footer(cfg, f"{runs} runs a start"))
    return finish(cfg, out, summary, started, core_s=round(core_s, 1))


def fig8(cfg, out, init=STARTS["a_lower_tilted"], run=0):
    """The weights after each trial of one run per learner."""
    started = now()
    runs = {}
    for name in LEARNERS:
        res = run_batch(learner_cfg(cfg, name), [init], [run], record_trials=True, progress=False)
        n = int(res["trials"][0])
        rec = res["recs"][0, :n]
        runs[name] = {"status": STATUS_NAMES[int(res["status"][0])], "trials": n, "steps": int(res["steps"][0]),
                      "trial_steps": rec[:, REC_STEPS], "rho": rec[:, REC_RHO:REC_RHO + 6], "w": rec[:, REC_W:REC_W + 6],
                      "final": res["weights"][0]}
    summary = {"init": dict(zip(("x_m", "theta1_deg", "theta2_deg"), init)), "run": run, "learners": {
        name: {"status": r["status"], "trials": r["trials"], "steps": r["steps"], "final_rho": r["final"][:6].tolist(),
               "final_w": r["final"][6:].tolist(), "longest_trial_steps": int(r["trial_steps"].max())}
        for name, r in runs.items()}}
    from .plots import plot_weights
    plot_weights(runs, os.path.join(out, "fig8.png"), f"Weights after each trial, from theta1 = {init[1]} deg, "
                 f"theta2 = {init[2]} deg", footer(cfg, f"run {run}"))
    atomic_save(os.path.join(out, "fig8.npz"), **{f"{n}_{k}": v for n, r in runs.items() for k, v in r.items()
                                                  if isinstance(v, np.ndarray)})
    return finish(cfg, out, summary, started)


def _warm_run(cfg):
    run_batch(cfg.with_overrides({"double_pole_sim.max_trials": 1, "double_pole_sim.max_trial_steps": 10}), [(0.0, 0.0, 0.0)],
              [0], threads=1, progress=False)


# The kernel compiled ahead, beside other work (dual_learner/warm.py): the test session compiles
# every task's parts in the background.
WARM = {"kernel": ("double_pole", _warm_run, "kernel.run_many-")}
