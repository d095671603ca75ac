"""The paper's cart-pole experiments (Figs. 6-12) on the batch engine; each writes its data,
figures and a machine-readable summary.json into an output folder."""
import math
import os
import time

import numpy as np

from ...config import ConfigError
from ...engine.jobs import LAST_SWEEP, atomic_save, run_jobs
from ...packing import pack
from ...provenance import finish, footer, now
from ..common import LEARNERS, STATUS_NAMES, SUCCESS, SweepSummary, learner_cfg
from .batch import batch_job, run_batch
from .dynamics import pack_plant
from .kernel import REC_RHO, REC_STEPS, REC_W, rollout

PAPER_AREAS = {"combined": 96.0, "actor_critic": 91.0, "ico": 75.0}


def grid_axes(n_theta, n_x):
    if n_theta < 1 or n_x < 1:
        raise ValueError(f"the grid is empty ({n_theta} x {n_x})")
    return np.linspace(-12.0, 12.0, n_theta), np.linspace(-2.4, 2.4, n_x)


def areas(rate):
    """The three counting rules of docs/OPEN_CHOICES.md §7, in percent."""
    return {"mean_rate": float(100 * rate.mean()),
            "any_success": float(100 * (rate > 0).mean()),
            "majority": float(100 * (rate >= 0.5).mean())}


# Runs per chunk of a Fig. 6 sweep: the four-lane kernel's lanes stand idle only at a chunk's
# end, while its longest run (up to millions of steps) finishes: on the 25 x 49 x 3 sweep of make
# bench 400 runs keep them 94-95 % busy, against 88 % with 200 and 61 % with one grid point's 25,
# and a paper-scale map still has 77 chunks a learner for the threads.
FIG6_CHUNK = 400


def fig6(cfg, out, n_theta=25, n_x=49, runs=25, threads=None, learners=tuple(LEARNERS)):
    thetas, xs = grid_axes(n_theta, n_x)
    if runs < 1:
        raise ValueError("runs must be at least 1")
    T, X = np.meshgrid(thetas, xs, indexing="ij")
    pts = np.column_stack([X.ravel(), T.ravel()])
    inits = np.repeat(pts, runs, axis=0)
    run_ids = np.arange(len(inits))
    summary = {"grid": {"theta_deg": thetas.tolist(), "x_m": xs.tolist(), "runs": runs},
               "paper_areas_percent": PAPER_AREAS, "learners": {}}
    maps = {}
    started, t0 = now(), time.monotonic()
    # The learners' runs on one pool: no core waits at the end of one learner for the next.
    jobs = [batch_job(learner_cfg(cfg, name), inits, run_ids, label=f"fig6 {name}", chunk=FIG6_CHUNK,
                      chunk_dir=os.path.join(out, "chunks")) for name in learners]
    done = run_jobs(jobs, threads, label="fig6")
    for name, res, core_s in zip(learners, done, LAST_SWEEP["job_busy_s"]):
        ok = (res["status"] == SUCCESS).reshape(n_theta, n_x, runs)
        rate = ok.mean(axis=2)
        maps[name] = rate
        tr = res["trials"].reshape(n_theta, n_x, runs)
        summary["learners"][name] = {
            "areas_percent": areas(rate),
            "mean_trials_to_success": float(tr[ok].mean()) if ok.any() else None,
            "diverged_runs": int((res["status"] == 2).sum()),
            "total_steps": int(res["steps"].sum()),
            "core_s": round(core_s, 1),  # this learner's kernel seconds, summed over the cores
        }
        atomic_save(os.path.join(out, f"fig6_{name}.npz"), rate=rate, trials=tr, status=res["status"].reshape(
            n_theta, n_x, runs), theta_deg=thetas, x_m=xs)
    summary["wall_time_s"] = round(time.monotonic() - t0, 1)
    from .plots import plot_fig6
    plot_fig6(maps, thetas, xs, summary, os.path.join(out, "fig6.png"),
              footer(cfg, f"grid {n_theta} theta x {n_x} x, {runs} runs a point"))
    return finish(cfg, out, summary, started, core_s=round(sum(LAST_SWEEP["job_busy_s"]), 1))


FIG7_POINTS = {"a_noncritical": (1.0, -1.0), "b_critical": (-1.8, -5.0)}


def fig7(cfg, out, runs=25, threads=None):
    summary = {"runs": runs, "points": {}}
    curves = {}
    started, core_s = now(), 0.0
    for key, (x, th) in FIG7_POINTS.items():
        summary["points"][key] = {"x_m": x, "theta_deg": th, "learners": {}}
        for name in LEARNERS:
            res = run_batch(learner_cfg(cfg, name), [(x, th)] * runs, np.arange(runs), threads=threads,
                            chunk=max(1, runs // (2 * (threads or os.cpu_count() or 1))),
                            label=f"fig7 {key} {name}")
            core_s += sum(LAST_SWEEP["job_busy_s"])
            ok = res["status"] == SUCCESS
            curves[(key, name)] = np.where(ok, res["trials"], np.inf)
            summary["points"][key]["learners"][name] = {
                "success_rate": float(ok.mean()),
                "mean_trials_to_success": float(res["trials"][ok].mean()) if ok.any() else None,
                "trials_to_success": [int(t) if o else None for t, o in zip(res["trials"], ok)],
            }
    max_trials = cfg["cartpole_sim"]["max_trials"]
    from .plots import plot_fig7
    plot_fig7(curves, summary, max_trials, os.path.join(out, "fig7.png"), footer(cfg, f"{runs} runs a point"))
    return finish(cfg, out, summary, started, core_s=round(core_s, 1))


def _record(cfg, init, run=0):
    res = run_batch(cfg, [init], [run], record_trials=True, progress=False)
    n = int(res["trials"][0])
    rec = res["recs"][0, :n]
    return {"status": STATUS_NAMES[int(res["status"][0])], "trials": n, "steps": int(res["steps"][0]),
            "cum_steps": np.cumsum(rec[:, REC_STEPS]), "rho": rec[:, REC_RHO:REC_RHO + 4],
            "w": rec[:, REC_W:REC_W + 4], "final": res["weights"][0]}


def _convergence(r, tol=1e-3):
    """First trial after which every weight stays within tol (relative) of its final value."""
    W = np.column_stack([r["rho"], r["w"]])
    final = W[-1]
    dev = np.abs(W - final).max(axis=1) / max(1.0, np.abs(final).max())
    bad = np.nonzero(dev > tol)[0]
    t = int(bad[-1]) + 2 if bad.size else 1
    return {"trial": t, "step": int(r["cum_steps"][t - 1]) if t - 1 < len(r["cum_steps"]) else None}


def fig8(cfg, out, init=(2.1, 11.0), run=0):
    started = now()
    runs = {name: _record(learner_cfg(cfg, name), init, run) for name in LEARNERS}
    summary = {"init": {"x_m": init[0], "theta_deg": init[1]}, "run": run, "learners": {}}
    for name, r in runs.items():
        s = {"status": r["status"], "trials": r["trials"], "steps": r["steps"],
             "final_rho": r["final"][:4].tolist(), "final_w": r["final"][4:].tolist(),
             "max_abs_weight": float(np.abs(np.column_stack([r["rho"], r["w"]])).max())}
        if r["status"] == "success":
            s["converged_after"] = _convergence(r)
        summary["learners"][name] = s
    from .plots import plot_weights
    plot_weights(runs, os.path.join(out, "fig8.png"), f"Weights after each trial, from x = {init[0]} m, "
                 f"theta = {init[1]} deg (Fig. 8)", footer(cfg, f"run {run}"))
    atomic_save(os.path.join(out, "fig8.npz"), **{f"{n}_{k}": v for n, r in runs.items()
                                                  for k, v in r.items() if isinstance(v, np.ndarray)})
    return finish(cfg, out, summary, started)


FIG9_RHO = (8.0774, 1.8395, 4.2815, 3.0069)
FIG9_W = (-2.5790, 1.9225, 2.4527, 3.2216)


def fixed_weight_run(cfg, rho, w, init=(2.1, 11.0), steps=50000, use_ico=True, use_rl=True):
    """Exploration and learning off, weights held: the trace (t, x, x_dot, theta, theta_dot, F)
    until failure or `steps`."""
    pk = pack(cfg)
    trace = np.zeros((steps + 1, 6))
    n = rollout(pk.P, pack_plant(cfg), np.asarray(rho, float), np.asarray(w, float), pk.rho0,
                (init[0], math.radians(init[1])), steps, use_ico, use_rl, trace)
    return trace[:n + 1]


def fig9_11(cfg, out, init=(2.1, 11.0), steps=50000):
    started = now()
    cases = {"fig9_both": (FIG9_RHO, FIG9_W, True, True),
             "fig10_rho_only": (FIG9_RHO, (0, 0, 0, 0), True, True),
             "fig11_w_only": ((0, 0, 0, 0), FIG9_W, True, True)}
    th_lim = cfg["cartpole_sim"]["theta_limit_deg"]
    summary = {"init": {"x_m": init[0], "theta_deg": init[1]}, "cases": {}}
    traces = {}
    for key, (rho, w, ui, ur) in cases.items():
        tr = fixed_weight_run(cfg, rho, w, init, steps, ui, ur)
        traces[key] = tr
        n = len(tr) - 1
        failed = n < steps
        last = tr[-1]
        first_F = tr[0, 5]
        summary["cases"][key] = {
            "rho": list(rho), "w": list(w), "steps": n, "balanced": not failed,
            "fail_time_s": float(last[0]) if failed else None,
            "fail_theta_deg": float(math.degrees(last[3])) if failed else None,
            "fail_x_m": float(last[1]) if failed else None,
            "initial_force_N": float(first_F),
            "final_state": [float(v) for v in last[1:5]],
        }
        if not failed:
            summary["cases"][key]["theta_limit_deg"] = th_lim
    from .plots import plot_traces
    plot_traces(traces, summary, th_lim, os.path.join(out, "fig9_11.png"),
                footer(cfg, f"fixed weights from x = {init[0]} m, theta = {init[1]} deg, no exploration"))
    return finish(cfg, out, summary, started)


def fig12(cfg, out, init=(2.1, 11.0), delay=100, run=0):
    started = now()
    orders = {"rl_first_ico_after": {"ico_learner.start_trial": delay},
              "ico_first_rl_after": {"actor_critic.start_trial": delay}}
    runs, summary = {}, {"init": {"x_m": init[0], "theta_deg": init[1]}, "delay_trials": delay, "orders": {}}
    for key, ov in orders.items():
        r = _record(cfg.with_overrides(ov), init, run)
        runs[key] = r
        s = {"status": r["status"], "trials": r["trials"], "steps": r["steps"],
             "final_rho": r["final"][:4].tolist(), "final_w": r["final"][4:].tolist()}
        if r["status"] == "success":
            s["converged_after"] = _convergence(r)
        summary["orders"][key] = s
    from .plots import plot_weights
    plot_weights(runs, os.path.join(out, "fig12.png"), f"One learner switched on after {delay} trials (Fig. 12)",
                 footer(cfg, f"run {run}, from x = {init[0]} m, theta = {init[1]} deg"), mark_trial=delay)
    return finish(cfg, out, summary, started)


def _warm_run(cfg):
    run_batch(cfg.with_overrides({"cartpole_sim.max_trials": 1, "cartpole_sim.max_trial_steps": 10}), [(0.0, 0.0)],
              [0], threads=1, progress=False)


def _warm_rollout(cfg):
    fixed_weight_run(cfg, FIG9_RHO, FIG9_W, steps=10)


# The kernels `dual-learner paper` may compile ahead, beside other work (dual_learner/warm.py):
# part: (the preset, a one-trial call on its config with the experiments' argument types, the
# kernel whose cache index says the part is compiled).
WARM = {
    "lanes": ("paper", _warm_run, "lane_kernel.run_lanes-"),  # the four-lane kernel
    "scalar": ("authors_code", _warm_run, "kernel.run_many-"),  # options the lanes do not cover
    "rollout": ("paper", _warm_rollout, "kernel.rollout-"),  # fixed weights (Figs. 9-11)
}


class CartpoleSweep(SweepSummary):
    """The cart-pole's sweeps: initial conditions (a grid like Fig. 6's, or points), each
    (variant, learner)'s success-rate areas, and at points each point's share and trials."""
    inits = True
    default_inits = {"grid": [13, 25]}
    head_cols = ("x_m", "theta_deg", "point")

    def parse_inits(self, inits, source):
        if not isinstance(inits, dict) or len(inits) != 1 or next(iter(inits)) not in ("grid", "points"):
            raise ConfigError(f"{source}: inits: {{grid: [n_theta, n_x]}} or {{points: [[x_m, theta_deg], ...]}}")
        if "grid" in inits:
            g = inits["grid"]
            if not (isinstance(g, list) and len(g) == 2 and all(isinstance(n, int) and n >= 1 for n in g)):
                raise ConfigError(f"{source}: inits: grid: [n_theta, n_x], two counts of at least 1")
            thetas, xs = grid_axes(*g)
            T, X = np.meshgrid(thetas, xs, indexing="ij")
            return np.column_stack([X.ravel(), T.ravel()]), (thetas, xs)
        p = inits["points"]
        ok = isinstance(p, list) and p and all(isinstance(q, list) and len(q) == 2 and
                                              all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in q)
                                              for q in p)
        if not ok:
            raise ConfigError(f"{source}: inits: points: a list of [x_m, theta_deg] pairs")
        return np.array(p, dtype=float), None

    def rows(self, sw, res, cols):
        cols["x_m"] += sw.run_inits[:, 0].tolist()
        cols["theta_deg"] += sw.run_inits[:, 1].tolist()
        cols["point"] += np.repeat(np.arange(len(sw.inits)), sw.runs).tolist()
        cols["run"] += np.arange(len(res["status"])).tolist()

    def entry(self, sw, res, entry):
        ok = res["status"] == SUCCESS
        rate = ok.reshape(len(sw.inits), sw.runs).mean(axis=1)
        rate_map = None
        if sw.grid is not None:
            rate = rate_map = rate.reshape(len(sw.grid[0]), len(sw.grid[1]))
        entry["areas_percent"] = areas(rate)
        entry["mean_trials_to_success"] = float(res["trials"][ok].mean()) if ok.any() else None
        if sw.grid is None:
            okp, trp = ok.reshape(len(sw.inits), sw.runs), res["trials"].reshape(len(sw.inits), sw.runs)
            entry["points"] = [{"x_m": float(x), "theta_deg": float(th), "success_rate": float(o.mean()),
                                "mean_trials_to_success": float(t[o].mean()) if o.any() else None}
                               for (x, th), o, t in zip(sw.inits, okp, trp)]
        return rate_map

    def head(self, sw):
        from ...plots import TITLES
        if sw.grid is None:
            return [f"{TITLES[ln]} at ({x:g} m, {th:g}°): success, trials" for ln in sw.learners for x, th in sw.inits]
        return [h for ln in sw.learners for h in (f"{TITLES[ln]}: mean / any / ≥ 50 %", "mean trials to success")]

    def cells(self, sw, row):
        out = []
        for r in row:
            if sw.grid is None:
                out += [f"{100 * q['success_rate']:.0f} %, {_trials(q['mean_trials_to_success'])}" for q in r["points"]]
            else:
                a = r["areas_percent"]
                out += [f"{a['mean_rate']:.1f} / {a['any_success']:.1f} / {a['majority']:.1f}",
                        _trials(r["mean_trials_to_success"])]
        return out

    def bar(self, r):
        return r["areas_percent"]["mean_rate"], "area under the mean success rate [%]"


def _trials(t):
    return "-" if t is None else f"{t:.1f}"


SWEEP = CartpoleSweep()
