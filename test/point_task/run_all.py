"""Run by test_task_interface in a process of its own, with DUAL_LEARNER_TASKS set before anything
is imported: the point mass on the batch engine (kept chunks, a resumed rerun), through the
in-process roles, and as a lockstep graph of separate processes. Prints one JSON document."""
import json
import sys
import tempfile

import numpy as np


def main(path, graph_run):
    from dual_learner import config, tasks
    from dual_learner.engine.jobs import LAST_SWEEP
    from dual_learner.roles import run_in_process
    from dual_learner.tasks.task import LEARNERS, learner_cfg

    from .batch import run_point_batch
    cfg = config.load(path)
    out = {"tasks": list(tasks.names()), "section": config.sim_section(cfg), "roles": {}, "engine": {}}
    for learner in LEARNERS:
        c = learner_cfg(cfg, learner)
        runs = []
        for r in range(3):
            log, w, s = run_in_process(c.with_overrides({"/**.run": r}))
            runs.append({"steps": [t["steps"] for t in log], "weights": w.tolist(), "status": s["status"],
                         "total_steps": s["total_steps"]})
        out["roles"][learner] = runs
        with tempfile.TemporaryDirectory() as d:
            first = run_point_batch(c, np.arange(3), chunk_dir=d)
            again = run_point_batch(c, np.arange(3), chunk_dir=d)
            out["engine"][learner] = {k: v.tolist() for k, v in first.items()}
            out["engine"][learner].update(resumed=LAST_SWEEP["resumed_runs"],
                                          rerun_equal=all(np.array_equal(first[k], again[k]) for k in first))
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    from dual_learner.tools.harness import Graph
    with Graph(path, overrides={"/**.run": graph_run}) as g:
        trials = g.record("trial_summary", String)
        rho = g.record("ico_weights", JointState)
        w = g.record("rl_weights", JointState)
        g.wait_for(lambda: g.run_summary() is not None, 300, "run end")
        g.wait_for(lambda: len(rho) == len(w) == g.run_summary()["trials"], 120, "all weights")

        def by_stamp(msgs):
            return sorted(msgs, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))
        out["graph"] = {"summary": g.run_summary(), "steps": [json.loads(m.data)["steps"] for m in trials],
                        "weights": [list(a.position) + list(b.position) for a, b in zip(by_stamp(rho), by_stamp(w))],
                        "nodes": sorted(g.procs)}
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
