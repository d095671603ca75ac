"""The robot graph (robot_sim, ico_learner, actor_critic, mixer as processes) through the harness."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import JointState, LaserScan  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from dual_learner.cli import preset_paths  # noqa: E402
from dual_learner.tasks.robot.batch import run_robot_batch  # noqa: E402
from dual_learner.tasks.robot.kernel import R_RHO, R_STEPS, R_W, R_ZETA  # noqa: E402
from dual_learner.tools.harness import ros_graph  # noqa: E402,F401  (the fixture)

from .conftest import CONFIG  # noqa: E402
from .test_graph import readme_topics  # noqa: E402

ROBOT = os.path.join(CONFIG, "robot.yaml")
# Four learning trials of at most 4 s, the success test after every one (one heading).
SHORT = {"robot_sim.max_trials": 4, "robot_sim.max_trial_time": 4.0, "robot_sim.check_after": "every",
         "robot_sim.check_headings_deg": [0.0], "robot_sim.stop_on_success": False, "/**.run": 2}


def _by_stamp(msgs):
    return sorted(msgs, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))


@pytest.mark.parametrize("preset", ["robot", "robot_eq5_draw", "robot_group_code"])
def test_robot_graph_equals_engine(ros_graph, preset):
    g = ros_graph(preset_paths(preset), overrides=SHORT)
    assert g.namespace == "/robot" and g.nodes[0] == "robot_sim"
    trials = g.record("trial_summary", String)
    rho = g.record("ico_weights", JointState)
    w = g.record("rl_weights", JointState)
    odom = g.record("odom", Odometry)
    ir = g.record("ir", LaserScan)
    # The running graph's topics are the README's.
    table = readme_topics("/robot")
    assert len(table) >= 11
    g.wait_for(lambda: all(t in g.topics() for t in table), 60, "every documented topic")
    seen = g.topics()
    for topic, typ in table.items():
        assert seen[topic] == [typ], topic
    assert {t for t in seen if t.startswith("/robot/") or t == "/clock"} == set(table)
    g.wait_for(lambda: g.run_summary() is not None, 240, "run end")
    run = g.run_summary()
    g.wait_for(lambda: len(trials) == run["all_trials"] and len(rho) == len(w) == run["all_trials"], 120,
               "all summaries")
    log = [json.loads(m.data) for m in trials]
    r = run_robot_batch(g.cfg, [2], record_trials=True, progress=False)
    learning = [i for i, t in enumerate(log) if not t["check_trial"]]
    assert len(learning) == 4 and run["trials"] == 4 and run["total_steps"] == int(r["steps"][0])
    assert [log[i]["steps"] for i in learning] == r["recs"][0, :, R_STEPS].astype(int).tolist()
    # Bitwise equal weights after every learning trial: pymunk moves the robot as the engine does.
    graph_w = np.array([list(a.position) + list(b.position) for a, b in zip(_by_stamp(rho), _by_stamp(w))])
    assert np.array_equal(graph_w[learning], r["recs"][0, :, R_RHO:R_W + 2])
    # The robot's state in the conventional messages.
    assert odom and ir
    o = odom[-1]
    assert o.header.frame_id == "odom" and o.child_frame_id == "base_link"
    half = g.cfg["robot_world"]["arena_size"] / 2.0
    assert abs(o.pose.pose.position.x) < half and abs(o.pose.pose.position.y) < half
    assert o.twist.twist.linear.x == pytest.approx(g.cfg["robot_world"]["speed"])
    s = ir[-1]
    assert len(s.ranges) == len(s.intensities) == 8 and all(-1.0 <= v <= 1.0 for v in s.intensities)
    # Ranges from base_link's origin (the centre), as RViz draws them: radius + distance beyond the body.
    r, reach = g.cfg["robot_world"]["robot_radius"], g.cfg["robot_sim"]["ir_range"]
    # (LaserScan's fields are float32.)
    assert all(m.header.frame_id == "base_link" and m.range_min == pytest.approx(r)
               and m.range_max == pytest.approx(r + reach) for m in ir)
    hits = [(rg, it) for m in ir for rg, it in zip(m.ranges, m.intensities) if math.isfinite(rg)]
    if preset != "robot_group_code":  # its 35 m arena has no wall within reach of four 4 s trials
        assert hits, "no IR ray saw a wall in this run"
    assert all(rg == pytest.approx(r + (1.0 - it) * reach / 2.0, abs=1e-6) and r - 1e-6 <= rg <= r + reach + 1e-6
               for rg, it in hits)
    g.wait_for(lambda: all(p.poll() is not None for p in g.procs.values()), 120, "the graph shut down")
    assert all(p.returncode == 0 for p in g.procs.values())


def test_robot_sim_refuses_bad_geometry(tmp_path, ros_domain):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(ROBOT).read().replace("goal: [-1.4, 1.2]", "goal: [-3.4, 1.2]"))
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    r = subprocess.run([sys.executable, "-m", "dual_learner.nodes.robot_sim", "--ros-args", "--params-file",
                        str(bad)], capture_output=True, text=True, timeout=300, env=env)
    assert r.returncode == 2
    assert "robot_world.goal" in r.stderr and "outside the arena" in r.stderr and str(bad) in r.stderr
    # A robot file given to the cart-pole simulator is refused too.
    r = subprocess.run([sys.executable, "-m", "dual_learner.nodes.cartpole_sim", "--ros-args", "--params-file",
                        ROBOT], capture_output=True, text=True, timeout=300, env=env)
    assert r.returncode == 2 and "task" in r.stderr


def test_robot_graph_free_running(ros_graph):
    g = ros_graph(ROBOT, overrides={"robot_sim.mode": "free", "robot_sim.real_time_factor": 5.0,
                                    "robot_sim.max_trials": 2, "robot_sim.max_trial_time": 1.0,
                                    "robot_sim.check_after": "never"})
    trials = g.record("trial_summary", String)
    g.wait_for(lambda: g.run_summary() is not None, 120, "run end")
    g.wait_for(lambda: len(trials) == 2, 120, "two trial summaries")
    log = [json.loads(m.data) for m in trials]
    assert [t["trial"] for t in log] == [0, 1] and not any(t["check_trial"] for t in log)
    assert "re-sending" not in g.log("robot_sim")


@pytest.mark.parametrize("combination", [
    # 8 s trials, so that ICO has learned something to hand over; the switch counts check trials
    # as the start_trial gates do: trial 4 is the third learning trial.
    {"/**.combination": "sequential", "/**.switch_trial": 3, "robot_sim.max_trials": 3,
     "robot_sim.max_trial_time": 8.0, "/**.run": 3},
    {"/**.combination": "adaptive", "mixer.adapt_rate": 0.5, "mixer.adapt_signal": "reflex",
     "robot_sim.max_trials": 3, "robot_sim.max_trial_time": 8.0, "/**.run": 3},
])
def test_robot_graph_equals_engine_in_the_other_combinations(ros_graph, combination):
    g = ros_graph(ROBOT, overrides={**SHORT, **combination})
    trials = g.record("trial_summary", String)
    rho = g.record("ico_weights", JointState)
    w = g.record("rl_weights", JointState)
    zeta = g.record("mixer_weights", JointState)
    g.wait_for(lambda: g.run_summary() is not None, 240, "run end")
    run = g.run_summary()
    g.wait_for(lambda: len(trials) == run["all_trials"] and len(rho) == len(w) == run["all_trials"], 120,
               "all summaries")
    log = [json.loads(m.data) for m in trials]
    learning = [i for i, t in enumerate(log) if not t["check_trial"]]
    r = run_robot_batch(g.cfg, [g.cfg["mixer"]["run"]], record_trials=True, progress=False)
    graph_w = np.array([list(a.position) + list(b.position) for a, b in zip(_by_stamp(rho), _by_stamp(w))])
    assert np.array_equal(graph_w[learning], r["recs"][0, :, R_RHO:R_W + 2])
    if combination["/**.combination"] == "adaptive":
        g.wait_for(lambda: len(zeta) == run["all_trials"], 120, "the mixer's weights of every trial")
        z = np.array([list(m.position) for m in _by_stamp(zeta)])[learning]
        assert np.array_equal(z, r["recs"][0, :, R_ZETA:R_ZETA + 2]) and not np.allclose(z, 0.5)
    else:
        lw = graph_w[learning]
        assert (lw[:2, 2:] == 0).all() and (lw[:2, :2] != 0).any()  # ICO alone learned first
        assert (lw[-1, :2] == lw[-2, :2]).all()  # then it stopped, and the actor started from its weights
        assert np.allclose(lw[-1, 2:], lw[-2, :2], atol=1e-3) and (lw[-1, 2:] != 0).all()
