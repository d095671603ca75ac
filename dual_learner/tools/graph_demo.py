"""The main job: a task's graph as separate processes in lockstep with the combined learner until
success. Cart-pole (--config paper): from (2.1 m, 11 deg) until a trial balances; a figure of the
weights per trial and of the successful trial's states and force. Robot (--config robot): until
the success test passes; a figure of the weights and of every trial's path."""
import argparse
import json
import os
import signal
import sys
import time

import numpy as np
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from .. import tasks
from .harness import Graph

HEARTBEAT_S = 15.0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="dual-learner-graph-demo", description=__doc__)
    ap.add_argument("--config", action="append", default=None,
                    help="preset name or file (default: paper); given again, each overlays the ones before")
    ap.add_argument("--out", default="results/graph_demo")
    ap.add_argument("--max-trials", type=int, default=None, help="override the simulator's max_trials")
    ap.add_argument("--run", type=int, default=None, help="override /**.run (the noise streams)")
    ap.add_argument("--timeout", type=float, default=1800.0, help="wall-time limit [s]")
    ap.add_argument("--record", default=None, metavar="DIR",
                    help="also record the run as a rosbag2 bag (MCAP storage) into this new folder")
    args = ap.parse_args(argv)
    from ..cli import presets_paths
    from ..config import ConfigError
    try:
        path = presets_paths(args.config or ["paper"])
        trace_file = os.path.abspath(os.path.join(args.out, "last_trial.npz"))
        from .. import config
        sim = config.sim_section(config.load(path))
        ov = {f"{sim}.trace_file": trace_file}
        if args.max_trials:
            ov[f"{sim}.max_trials"] = args.max_trials
        if args.run is not None:
            ov["/**.run"] = args.run
        from ..cli import check_out
        check_out(args.out)
        g = Graph(path, overrides=ov, record=args.record, log_dir=os.path.join(args.out, "logs"))
    except (ConfigError, ValueError) as exc:
        print(f"dual-learner-graph-demo: error: {exc}", file=sys.stderr)
        return 2
    from ..provenance import now
    t0, started = time.monotonic(), now()
    trials, weights = [], {}

    printed = [0]
    kinds = [k for k, on in (("rho", g.cfg["mixer"]["use_ico"]), ("w", g.cfg["mixer"]["use_rl"])) if on]
    counts = dict.fromkeys(kinds, 0)

    def flush():
        # A trial's line once its summary and every learner's weights for it have arrived.
        while printed[0] < len(trials) and all(k in weights.get(printed[0], {}) for k in kinds):
            s, wt = trials[printed[0]], weights[printed[0]]
            what = s.get("reason") or (("check " if s["check_trial"] else "") + s["end"])
            print(f"trial {s['trial']:4d}  steps {s['steps']:6d}  {what:11s}  "
                  + "  ".join(f"{k} {np.round(wt[k], 3).tolist()}" for k in kinds), flush=True)
            printed[0] += 1

    def on_trial(m):
        trials.append(json.loads(m.data))
        beat["steps"], beat["at"] = round(clock[0] / g.cfg[sim]["dt"]), time.monotonic()
        flush()

    def on_weights(kind):
        def f(m):
            weights.setdefault(counts[kind], {})[kind] = list(m.position)
            counts[kind] += 1
            flush()
        return f


    clock, beat = [0], {"at": time.monotonic(), "steps": 0}

    def heartbeat():
        # A line every HEARTBEAT_S while a long trial runs (a 50,000-step trial takes minutes).
        now = time.monotonic()
        if now - beat["at"] < HEARTBEAT_S:
            return False
        beat["at"] = now
        steps = round(clock[0] / g.cfg[sim]["dt"]) - beat["steps"]
        if steps > 0:
            print(f"  ... trial {len(trials)}: about {steps} steps so far ({now - t0:.0f} s)", flush=True)
        elif not trials:
            print(f"  ... waiting for the graph to start ({now - t0:.0f} s: the nodes load or compile their "
                  "kernels, up to a few minutes the first time)", flush=True)
        return False

    def on_clock(m):
        clock[0] = m.clock.sec + 1e-9 * m.clock.nanosec

    # Ctrl-C sets a flag that the wait below reads: a KeyboardInterrupt raised inside rclpy's C++
    # (taking a message) comes out as a RuntimeError and a traceback. A second Ctrl-C is the default.
    stop = []

    def on_signal(signum, _frame):
        stop.append(signum)
        signal.signal(signal.SIGINT, signal.default_int_handler)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    summary = None
    try:
        with g:
            from rosgraph_msgs.msg import Clock

            from ..nodes.topics import qos_for
            g.node.create_subscription(String, "trial_summary", on_trial, qos_for("trial_summary"))
            g.node.create_subscription(JointState, "ico_weights", on_weights("rho"), qos_for("ico_weights"))
            g.node.create_subscription(JointState, "rl_weights", on_weights("w"), qos_for("rl_weights"))
            g.node.create_subscription(Clock, "/clock", on_clock, 10)
            print(f"graph: {', '.join(g.nodes)} (domain {g.domain_id}, logs in {g.log_dir})", flush=True)
            g.wait_for(lambda: stop or g.run_summary() is not None or heartbeat(), args.timeout, "the end of the run")
            if stop:
                raise KeyboardInterrupt
            n_all = g.run_summary().get("all_trials", g.run_summary()["trials"])
            g.wait_for(lambda: len(trials) == n_all, 30, "every trial summary")
            g.wait_for(lambda: all(counts[k] >= len(trials) for k in kinds), 30, "every trial's weights")
            summary = g.run_summary()
    except KeyboardInterrupt:
        # The nodes were stopped on the way out of `with`; the finished trials are kept, a second
        # Ctrl-C notwithstanding.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        flush()
        done = min([len(trials)] + [counts[k] for k in kinds])
        _save(args.out, g, trials[:done], weights, kinds, None, time.monotonic() - t0, started)
        print(f"dual-learner-graph-demo: interrupted after {done} finished trials ({time.monotonic() - t0:.0f} s); "
              f"kept them in {os.path.join(args.out, 'summary.json')}", file=sys.stderr)
        return 130
    wall = time.monotonic() - t0
    n_checks = summary.get("all_trials", summary["trials"]) - summary["trials"]
    checks = (f" (and {n_checks} check trials of the success test, from its fixed headings with learning and "
              "exploration off)" if n_checks else "")
    print(f"run: {summary['status']} after {summary['trials']} learning trials{checks}, {summary['total_steps']} "
          f"steps, {wall:.0f} s ({summary['total_steps'] / wall:.0f} steps/s)")
    flush()
    rho, w = _save(args.out, g, trials, weights, kinds, summary, wall, started)
    # The simulator kept the last trial's states and forces (no per-step traffic to this process).
    with np.load(trace_file) as z:
        tr = z["trace"]
    from ..provenance import footer
    note = footer(g.cfg, f"the node graph, run {g.cfg['mixer']['run']}")
    if sim == "robot_sim":
        tasks.get("robot").load("plots").plot_robot_demo(g.cfg, rho, w, trials, tr, os.path.join(args.out, "robot_demo.png"), note)
    else:
        tasks.get("cartpole").load("plots").plot_graph_demo(rho, w, tr, os.path.join(args.out, "graph_demo.png"), note)
    print(f"wrote {args.out}")
    return 0 if summary["status"] == "success" else 1


def _save(out, g, trials, weights, kinds, summary, wall, started):
    """summary.json: the run's summary (None when interrupted), every finished trial's summary and
    the learners' weights after it (rho, w: the rows the engine's run gives, to compare)."""
    from ..engine.jobs import atomic_json
    from ..provenance import provenance, write_params
    per = {k: np.array([weights[i][k] for i in sorted(weights) if i < len(trials) and k in weights[i]])
           for k in ("rho", "w")}
    write_params(g.cfg, out)
    atomic_json(os.path.join(out, "summary.json"), {
        "run": summary, "interrupted": summary is None, "trials": trials, "wall_time_s": wall,
        "weights_after_each_trial": {k: per[k].tolist() for k in kinds},
        "provenance": provenance(g.cfg, started)})
    return per["rho"], per["w"]

if __name__ == "__main__":
    sys.exit(main())
