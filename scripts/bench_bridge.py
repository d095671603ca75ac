"""The base bridge measured (not a test): its latency, odom in to cmd_vel out, and how fast a graph
through it keeps up; then learning runs through it beside the batch engine's runs of the same preset.

    python scripts/bench_bridge.py latency [--factors 1 2 4 8 16] [--seconds 40] [--warmup 20]
    python scripts/bench_bridge.py learning --factor 1 --runs 20 [--parallel 3] [--preset robot_eq5_draw robot_base]
        [--out docs/results/robot/bridge] [--work DIR]

latency: the robot_base graph (robot_sim's base face, base_bridge at 100 Hz of sim time, the learners
and the mixer) runs `seconds` of wall time at each real-time factor. The bridge records, for every
command, the wall time from the odom its observation came from to the cmd_vel it sent
(base_bridge.latency_file), and the ticks whose command had not come by the next tick (late). A
factor keeps up while nearly every command comes within its tick (late below 5 %). Ticks count from
the first command on (before it the learners are starting), after an unmeasured warm-up graph.

learning: `runs` learning runs (run indices 0..runs-1) through the bridge at one factor, `parallel` graphs
at a time, each in its own ROS domain; the success share with its binomial error and the learning
trials to success, beside the engine's Fig. 14 runs of the same preset (the lockstep engine: robot_sim's
protocol, no latency). Writes OUT/bridge_factor<F>.json."""
import argparse
import json
import os
import shutil
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)


def _graph_run(preset, overrides, timeout, log_dir, stop_after=None):
    """One graph through the bridge: its run summary and trial summaries (and the latency file's
    contents), stopped by SIGINT after stop_after seconds if given."""
    from dual_learner.cli import presets_paths
    from dual_learner.tools.harness import Graph
    lat = os.path.join(log_dir, "latency.npz")
    g = Graph(presets_paths(preset), overrides={**overrides, "base_bridge.latency_file": lat}, log_dir=log_dir)
    t0 = time.monotonic()
    with g:
        if stop_after:
            g.wait_for(lambda: time.monotonic() - t0 > stop_after or g.run_summary() is not None, stop_after + 60,
                       "the measuring window")
        else:
            try:
                g.wait_for(lambda: g.run_summary() is not None, timeout, "the run's end")
            except TimeoutError:  # censored, not lost: the trials so far are kept
                pass
            summary = g.run_summary()
            if summary is not None:
                g.wait_for(lambda: len(g.trials) >= summary["all_trials"], 30, "every trial summary")
        trials = [json.loads(m.data) for m in g.trials]
        summary = g.run_summary()
        if summary is None and not stop_after:
            learn = [t for t in trials if not t.get("check_trial")]
            summary = {"status": "unfinished", "trials": len(learn), "all_trials": len(trials),
                       "success_trial": None}
    wall = time.monotonic() - t0
    out = {"summary": summary, "trials": trials, "wall_s": wall}
    if os.path.exists(lat):
        with np.load(lat) as z:
            out["latency_s"] = z["latency_s"].tolist()
            out["late"] = int(z["late"]) if "late" in z.files else None
            out["ticks"] = int(z["ticks"]) if "ticks" in z.files else None
    return out


def latency(args):
    import tempfile
    print("| real-time factor | commands | latency median [ms] | 99th percentile [ms] | late ticks |")
    print("|---|---|---|---|---|")
    rows = []
    if args.warmup > 0:  # the first graph after an edit compiles the nodes' kernels: not measured
        _graph_run(args.preset, {"robot_sim.real_time_factor": 1.0, "robot_sim.max_trials": 1000}, None,
                   tempfile.mkdtemp(prefix="bench_bridge_warmup_"), stop_after=args.warmup)
    for f in args.factors:
        d = tempfile.mkdtemp(prefix="bench_bridge_")
        r = _graph_run(args.preset, {"robot_sim.real_time_factor": float(f), "robot_sim.max_trials": 1000},
                       None, d, stop_after=args.seconds)
        lat = np.array(r.get("latency_s", [])) * 1e3
        late = r["late"] / r["ticks"] if r.get("ticks") else float("nan")
        rows.append({"factor": f, "commands": len(lat), "median_ms": float(np.median(lat)) if lat.size else None,
                     "p99_ms": float(np.percentile(lat, 99)) if lat.size else None, "late_share": late})
        print(f"| {f} | {len(lat)} | {np.median(lat):.2f} | {np.percentile(lat, 99):.2f} | {100 * late:.1f} % |",
              flush=True)
    return rows


def _one(job):
    """One learning run, kept in log_root/run<k>/result.json: a rerun with the same --work resumes
    (and runs again what a deadline cut short; a run that reached its own --timeout stays censored)."""
    preset, factor, run, timeout, until, log_root = job
    d = os.path.join(log_root, f"run{run}")
    kept = os.path.join(d, "result.json")
    res = None
    if os.path.exists(kept):
        with open(kept) as f:
            res = json.load(f)
        if not res.get("cut_by_deadline"):
            return run, res
    cut = False
    if until:  # a deadline for the whole measurement: a run still going then is kept as unfinished
        cut = until - time.time() < timeout
        timeout = min(timeout, until - time.time())
        if timeout < 60:  # no time left: a cut run stays as it was kept
            return run, res or {"summary": {"status": "not run", "trials": 0, "all_trials": 0, "success_trial": None},
                                "trials": [], "wall_s": 0.0}
    if res is not None:
        shutil.rmtree(d)
    res = _graph_run(preset, {"robot_sim.real_time_factor": float(factor), "/**.run": run}, timeout, d)
    if cut and res["summary"]["status"] == "unfinished":
        res["cut_by_deadline"] = True
    with open(kept + ".tmp", "w") as f:
        json.dump(res, f)
    os.replace(kept + ".tmp", kept)
    return run, res


def _late_share(results):
    """Ticks whose command had not come by the next tick, over all ticks of these runs."""
    ticks = sum(r.get("ticks") or 0 for r in results)
    return round(sum(r.get("late") or 0 for r in results) / ticks, 4) if ticks else None


def _latency_ms(results):
    lat = np.concatenate([np.asarray(r.get("latency_s", []), dtype=float) for r in results] + [np.empty(0)]) * 1e3
    return {"median": round(float(np.median(lat)), 2), "p99": round(float(np.percentile(lat, 99)), 2),
            "commands": int(lat.size)} if lat.size else None


def learning(args):
    import tempfile

    from dual_learner import config
    from dual_learner.cli import presets_paths
    from dual_learner.stats import quartiles, share, two_shares
    from dual_learner.tasks.common import SUCCESS, learner_cfg
    from dual_learner.tasks.robot.batch import run_robot_batch
    log_root = args.work or tempfile.mkdtemp(prefix="bridge_runs_")
    os.makedirs(log_root, exist_ok=True)
    print(f"runs kept in {log_root} (rerun with --work {log_root} to resume)", flush=True)
    until = time.time() + args.deadline if args.deadline else None
    jobs = [(args.preset, args.factor, k, args.timeout, until, log_root) for k in range(args.runs)]
    t0 = time.monotonic()
    done = {}
    with ProcessPoolExecutor(args.parallel) as ex:
        for run, res in ex.map(_one, jobs):
            done[run] = res
            s = res["summary"]
            print(f"run {run}: {s['status']} after {s['trials']} learning trials ({s['all_trials']} in all), "
                  f"{res['wall_s']:.0f} s", flush=True)
    # The comparison is over the runs that ended (a run cut by the deadline or not run has no
    # outcome), and the engine's same runs.
    ended = [k for k in range(args.runs) if done[k]["summary"]["status"] not in ("unfinished", "not run")]
    ok = [done[k]["summary"]["status"] == "success" for k in ended]
    tr = [done[k]["summary"]["success_trial"] for k, o in zip(ended, ok) if o]
    cfg = learner_cfg(config.load(presets_paths(args.preset)), "combined")
    eng = run_robot_batch(cfg, np.arange(args.runs), progress=False)
    e_ok = (eng["status"] == SUCCESS)[ended]
    e_tr = eng["success_trial"][ended][e_ok].tolist()
    same = [bool(o) == bool(e) and (not e or done[k]["summary"]["success_trial"] == int(eng["success_trial"][k]))
            for k, o, e in zip(ended, ok, e_ok)]
    d, se, p = two_shares(sum(ok), len(ok), int(e_ok.sum()), len(e_ok))
    # 20 runs a side are few for the z test: Fisher's exact test on the shares, Mann-Whitney on the trials
    from scipy.stats import fisher_exact, mannwhitneyu
    p_fisher = float(fisher_exact([[sum(ok), len(ok) - sum(ok)], [int(e_ok.sum()), len(e_ok) - int(e_ok.sum())]])[1])
    p_trials = (float(mannwhitneyu(tr, e_tr, alternative="two-sided").pvalue) if len(tr) >= 2 and len(e_tr) >= 2
                else None)
    out = {"preset": args.preset, "real_time_factor": args.factor, "runs": len(ended), "runs_asked": args.runs,
           "bridge": {"success": share(sum(ok), len(ok)), "trials_to_success_quartiles": quartiles(tr),
                      "trials_to_success": tr},
           "engine": {"success": share(int(e_ok.sum()), len(e_ok)), "trials_to_success_quartiles": quartiles(e_tr),
                      "trials_to_success": e_tr},
           "share_difference": d, "share_difference_se": se, "p_share_z": p, "p_share": p_fisher,
           "p_trials": p_trials,
           "runs_alike": sum(same),
           "late_share": _late_share([done[k] for k in range(args.runs)]),
           "latency_ms": _latency_ms([done[k] for k in range(args.runs)]),
           "unfinished": sum(done[k]["summary"]["status"] in ("unfinished", "not run") for k in range(args.runs)),
           "timeout_s": args.timeout, "deadline_s": args.deadline, "wall_s": round(time.monotonic() - t0, 1),
           "runs_wall_s": round(sum(done[k]["wall_s"] for k in range(args.runs)), 1),
           "measured": {"date": time.strftime("%Y-%m-%d"), "command": "python scripts/bench_bridge.py " + " ".join(sys.argv[1:]),
                        "cores": os.cpu_count()},
           "per_run": {k: {"status": done[k]["summary"]["status"], "success_trial": done[k]["summary"]["success_trial"],
                           "engine_status": int(eng["status"][k]), "engine_success_trial": int(eng["success_trial"][k]),
                           "wall_s": round(done[k]["wall_s"], 1), "late_share": _late_share([done[k]])}
                       for k in range(args.runs)}}
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, f"bridge_factor{args.factor:g}.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
    b, e = out["bridge"], out["engine"]
    print(f"bridge at x{args.factor:g}: success {100 * b['success']['share']:.0f} +- {100 * b['success']['se']:.0f} % "
          f"of {len(ended)} ended runs, trials {b['trials_to_success_quartiles']}; engine: {100 * e['success']['share']:.0f} +- "
          f"{100 * e['success']['se']:.0f} %, trials {e['trials_to_success_quartiles']}; runs that end alike: "
          f"{out['runs_alike']}; p (Fisher) = {p_fisher:.2f}; wrote {path}")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("latency")
    a.add_argument("--factors", type=float, nargs="+", default=[1, 2, 4, 8, 16])
    a.add_argument("--seconds", type=float, default=40.0)
    a.add_argument("--warmup", type=float, default=20.0, help="seconds of an unmeasured first graph")
    a.add_argument("--preset", nargs="+", default=["robot_eq5_draw", "robot_base"])
    b = sub.add_parser("learning")
    b.add_argument("--factor", type=float, default=1.0)
    b.add_argument("--runs", type=int, default=20)
    b.add_argument("--parallel", type=int, default=3)
    b.add_argument("--timeout", type=float, default=7200.0, help="a run's wall-time bound [s]")
    b.add_argument("--deadline", type=float, help="the whole measurement's wall-time bound [s]: runs still "
                   "going are kept as unfinished (no success), runs not started as not run; the same --work "
                   "runs both again")
    b.add_argument("--preset", nargs="+", default=["robot_eq5_draw", "robot_base"],
                   help="presets, each overlaying the ones before (default: robot_eq5_draw robot_base)")
    b.add_argument("--work", help="where each run is kept as it ends; the same folder resumes")
    b.add_argument("--out", default=os.path.join(ROOT, "docs", "results", "robot", "bridge"))
    args = ap.parse_args()
    (latency if args.cmd == "latency" else learning)(args)


if __name__ == "__main__":
    main()
