"""The gym task's subcommand of `dual-learner`: gym_runs, the three learners' learning runs on a
Gymnasium environment through the in-process roles (on the engine's pool, kept and resumed), and
optionally a few of the combined learner's runs as a four-process node graph, timed and
compared with the roles run for run. Its summary.json feeds docs/REPORT.md's gym table."""
import os

from ...commands import Command, dask_option, learners_option, positive


def _options(sp):
    sp.add_argument("--runs", type=positive, default=20, help="learning runs per learner (runs 0..N-1)")
    sp.add_argument("--graph-runs", type=int, default=0, metavar="K",
                    help="also run the combined learner's runs 0..K-1 as a node graph: steps/s, and equal to "
                         "the roles' runs (default 0: none)")
    learners_option(sp)
    dask_option(sp)


def _check(cfg, args):
    from .sim import make_env
    make_env(cfg).close()  # a bad id, a missing package or a mapping that does not fit: before any work
    if args.graph_runs < 0:
        raise ValueError(f"--graph-runs {args.graph_runs}: at least 0")


def _learner_summary(res, seconds, resumed):
    import numpy as np

    from ...stats import quartiles, share
    from ..common import SUCCESS
    ok = res["status"] == SUCCESS
    return {"runs": int(len(ok)), "successes": int(ok.sum()), "success": share(int(ok.sum()), len(ok)),
            "trials_to_success_quartiles": quartiles(res["trials"][ok]),
            "trials": res["trials"].tolist(), "status": res["status"].tolist(),
            "total_steps": int(np.sum(res["steps"])), "seconds": seconds, "resumed_runs": resumed,
            # runs resumed from kept chunks took no time here: no rate then
            "steps_per_s": float(np.sum(res["steps"]) / seconds) if seconds > 0 and not resumed else None}


def _graph(cfg, runs):
    """The combined learner's runs as a four-process graph: each run's trials and final weights
    against its roles run, and the graph's steps per second while it steps (from /clock)."""
    import tempfile
    import time

    import numpy as np
    import yaml
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    from ... import config
    from ...roles import run_in_process
    from ...tools.harness import Graph
    out = []
    for r in range(runs):
        c = cfg.with_overrides({"/**.run": r})
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "params.yaml")
            with open(path, "w") as f:
                yaml.safe_dump(config.to_dict(c), f, sort_keys=False)
            with Graph(path) as g:
                trials = g.record("trial_summary", String)
                rho, w = g.record("ico_weights", JointState), g.record("rl_weights", JointState)
                clock = []
                g.node.create_subscription(Clock, "/clock", lambda m: clock.append((time.monotonic(), m.clock)), 1000)
                g.wait_for(lambda: g.run_summary() is not None, 3600, f"graph run {r}")
                s = g.run_summary()
                g.wait_for(lambda: len(rho) == len(w) == s["trials"], 120, "every trial's weights")
        t0 = time.perf_counter()
        log, weights, summary = run_in_process(c)
        roles_s = time.perf_counter() - t0
        (ta, ca), (tb, cb) = clock[0], clock[-1]
        steps = ((cb.sec - ca.sec) * 1e9 + cb.nanosec - ca.nanosec) / (cfg["gym_sim"]["dt"] * 1e9)
        last = np.concatenate([rho[-1].position, w[-1].position])
        out.append({"run": r, "total_steps": s["total_steps"], "trials": s["trials"],
                    "steps_per_s": steps / (tb - ta) if tb > ta else None,
                    "roles_steps_per_s": summary["total_steps"] / roles_s,
                    "equal": (s == summary and [_steps_of(m) for m in trials] == [t["steps"] for t in log]
                              and np.array_equal(last, weights[-1][:len(last)]))})
    return out


def _steps_of(msg):
    import json
    return json.loads(msg.data)["steps"]


def _run(cfg, args):
    import json
    import time

    from ...engine.jobs import LAST_SWEEP, run_jobs
    from ...io import atomic_write_text
    from ...provenance import now, provenance, write_params
    from ...stats import orderings
    from ..common import SUCCESS, learner_cfg
    from .runs import sweep_job
    os.makedirs(args.out, exist_ok=True)
    started = now()
    summary = {"env_id": cfg["gym_sim"]["env_id"], "source": cfg.source, "runs": args.runs, "learners": {}}
    results = {}
    from ...roles import run_in_process
    # The roles' kernels compiled (or loaded) before the clock starts: steps/s are the learning's.
    run_in_process(cfg.with_overrides({"gym_sim.max_trials": 1, "gym_sim.max_trial_steps": 2}))
    for ln in args.learners:
        t0 = time.monotonic()
        res = run_jobs([sweep_job(learner_cfg(cfg, ln), None, range(args.runs), 2, f"{ln} runs",
                                  os.path.join(args.out, "chunks", ln))], args.threads or 1)[0]
        results[ln] = res
        summary["learners"][ln] = _learner_summary(res, time.monotonic() - t0, LAST_SWEEP["resumed_runs"])
    ok = {ln: res["status"] == SUCCESS for ln, res in results.items()}
    summary["orderings"] = orderings({ln: (int(o.sum()), len(o)) for ln, o in ok.items()},
                                     {ln: results[ln]["trials"][o].tolist() for ln, o in ok.items()},
                                     list(args.learners))
    if args.graph_runs:
        summary["graph"] = _graph(learner_cfg(cfg, "combined"), args.graph_runs)
    summary["provenance"] = provenance(cfg, started)
    write_params(cfg, args.out)
    atomic_write_text(os.path.join(args.out, "summary.json"), json.dumps(summary, indent=1) + "\n")
    from .plots import plot_runs
    plot_runs(summary, os.path.join(args.out, "gym_runs.png"),
              f"{summary['env_id']}, {os.path.basename(cfg.source)}, runs 0-{args.runs - 1}, seed {cfg['gym_sim']['seed']}")
    return [("gym_runs", summary)]


COMMANDS = [Command("gym_runs", "any Gymnasium environment as the plant: the learners' runs (the gym task)",
                    "results/gym_runs", _run, _options, preset="gym_cartpole", check=_check)]


def show(name, summary):
    from ...plots import TITLES
    print(f"== {name}: {summary['env_id']}, {summary['runs']} runs per learner")
    for ln, s in summary["learners"].items():
        q = s["trials_to_success_quartiles"]
        trials = "-" if q is None else f"{q[1]:g} [{q[0]:g}, {q[2]:g}]"
        print(f"  {TITLES[ln]}: {s['successes']} of {s['runs']} succeeded ({100 * s['success']['share']:.0f} ± "
              f"{100 * s['success']['se']:.0f} %); trials to success {trials}; "
              + (f"{s['steps_per_s']:.0f} steps/s" if s["steps_per_s"] else f"{s['resumed_runs']} runs resumed"))
    for g in summary.get("graph", []):
        print(f"  graph run {g['run']}: {g['steps_per_s']:.0f} steps/s (roles {g['roles_steps_per_s']:.0f}); "
              f"{'equal to' if g['equal'] else 'DIFFERS from'} the roles' run")
