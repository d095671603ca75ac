"""The double pole as a node graph of separate processes (double_pole_sim, the learners, the mixer),
bit for bit equal to the batch engine."""
import json

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from dual_learner.presets import preset_paths  # noqa: E402
from dual_learner.tasks.double_pole.batch import run_batch  # noqa: E402
from dual_learner.tools.harness import ros_graph  # noqa: E402,F401  (the fixture)

from .conftest import stderr_lines  # noqa: E402


def _by_stamp(msgs):
    return sorted(msgs, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))


def test_the_double_pole_graph_equals_the_engine(ros_graph):
    g = ros_graph(preset_paths("double_pole"), overrides={"double_pole_sim.max_trials": 12})
    trials = g.record("trial_summary", String)
    rho = g.record("ico_weights", JointState)
    w = g.record("rl_weights", JointState)
    state = g.record("joint_states", JointState)
    g.wait_for(lambda: g.run_summary() is not None, 180, "run end")
    g.wait_for(lambda: len(rho) == len(w) == len(trials) == g.run_summary()["trials"], 120, "all weights and trials")
    assert g.namespace == "/double_pole" and "double_pole_sim" in g.nodes
    r = run_batch(g.cfg, [(0.0, 3.0, -3.0)], [0], record_trials=True, progress=False)
    n = int(r["trials"][0])
    assert n == 12 == g.run_summary()["trials"]
    assert [json.loads(m.data)["steps"] for m in trials] == r["recs"][0, :n, 0].astype(int).tolist()
    graph_w = np.array([list(a.position) + list(b.position) for a, b in zip(_by_stamp(rho), _by_stamp(w))])
    # Bitwise: the nodes call the kernel's own compiled functions in its order.
    assert np.array_equal(graph_w, r["recs"][0, :n, 1:13])
    # The state goes out as three joints: the cart, the lower and the upper pole.
    g.wait_for(lambda: len(state) > 0, 60, "a joint state")
    assert list(state[0].name) == ["cart", "pole1", "pole2"] and len(state[0].position) == 3
    g.wait_for(lambda: all(p.poll() is not None for p in g.procs.values()), 120, "the graph shut down")
    assert all(p.returncode == 0 for p in g.procs.values())


def test_the_running_double_pole_graph_has_the_documented_topics(ros_graph):
    from .test_graph import readme_topics
    g = ros_graph(preset_paths("double_pole"))
    table = readme_topics("/double_pole")
    assert len(table) >= 10
    g.wait_connected(180)
    g.wait_for(lambda: all(t in g.topics() for t in table), 120, "every documented topic")
    seen = g.topics()
    assert {t: seen[t] for t in table} == {t: [typ] for t, typ in table.items()}
    assert {t for t in seen if t.startswith("/double_pole/") or t == "/clock"} == set(table)


def test_task_sim_double_pole_is_the_same_node_and_refuses_a_bad_value_in_one_line():
    import subprocess
    import sys
    for exe in (["dual_learner.nodes.task_sim", "double_pole"], ["dual_learner.nodes.double_pole_sim"]):
        r = subprocess.run([sys.executable, "-m", *exe, "--ros-args", "--params-file", preset_paths("double_pole")[0],
                            "-p", "pole1_mass:=-1.0"], capture_output=True, text=True, timeout=120,
                           env={**__import__("os").environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})
        assert r.returncode == 2, (exe, r.stderr)
        lines = stderr_lines(r.stderr)
        assert len(lines) == 1, r.stderr
        assert lines[0].endswith(": error: command line -p pole1_mass:=-1.0: -1.0 is out of range (> 0.0)"), r.stderr
