"""The learners on a base's standard topics through base_bridge, as separate processes: a run on
robot_sim's base face recorded as a bag; the bridge alone against a stand-in base, for its safety
(zero Twist on shutdown, on a NaN command, without odom; cmd_vel within its limits) and its warnings."""
import json
import math
import os
import signal

import pytest

rclpy = pytest.importorskip("rclpy")
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from dual_learner.cli import preset_paths  # noqa: E402
from dual_learner.tools.harness import ros_graph  # noqa: E402,F401  (the fixture)


def test_a_run_through_the_bridge_is_recorded_as_a_bag(ros_graph, tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    bag = tmp_path / "bag"
    g = ros_graph(preset_paths("robot_base"), overrides={"robot_sim.max_trials": 3, "robot_sim.real_time_factor": 4.0},
                  record=str(bag))
    assert g.nodes[:2] == ["robot_sim", "base_bridge"]
    # The running graph's topics are the base table's (nodes/topics.py, docs/INTERFACE.md), no more.
    from dual_learner.nodes import topics as table
    want = {t.name if t.name.startswith("/") else "/robot/" + t.name: t.type for t in table.TOPICS
            if t.graph == "base" and not t.when}
    g.wait_for(lambda: all(t in g.topics() for t in want), 120, "every topic of the base table")
    seen = g.topics()
    assert {t: seen[t] for t in want} == {t: [ty] for t, ty in want.items()}
    assert {t for t in seen if t.startswith("/robot/")} == {t for t in want if t.startswith("/robot/")}
    g.wait_for(lambda: g.run_summary() is not None, 600, "the run's end")
    summary = g.run_summary()
    g.wait_for(lambda: len(g.trials) == summary["all_trials"], 120, "every trial summary")
    g.wait_for(lambda: all(p.poll() is not None for p in g.procs.values()), 60, "the graph shut down")
    assert all(p.returncode == 0 for p in g.procs.values()), {n: g.log(n)[-1500:] for n in g.procs}
    assert summary["trials"] == 3 or summary["status"] == "success"
    assert "cmd_vel_type auto: /robot/cmd_vel's subscriber takes geometry_msgs/msg/Twist" in g.log("base_bridge")
    # Every trial began after a reset of the base.
    assert g.log("robot_sim").count("reset: placed at") >= len(g.trials)
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert topics["/robot/cmd_vel"] == "geometry_msgs/msg/Twist" and topics["/robot/odom"] == "nav_msgs/msg/Odometry"
        got = {}
        for conn, _t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    assert len(got["/robot/odom"]) > 100 and len(got["/robot/cmd_vel"]) > 100
    assert [m.data for m in got["/robot/trial_summary"]] == [m.data for m in g.trials]
    turning = [m.angular.z for m in got["/robot/cmd_vel"]]
    assert max(abs(w) for w in turning) <= g.cfg["base_bridge"]["max_angular"] and any(w != 0.0 for w in turning)


def _odom(x, y, yaw):
    m = Odometry()
    m.header.frame_id = "odom"
    m.pose.pose.position.x, m.pose.pose.position.y = float(x), float(y)
    m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return m


def test_the_bridge_never_drives_blind(ros_graph):
    cfg_over = {"base_bridge.max_angular": 1.0, "base_bridge.odom_timeout": 0.3, "/**.use_sim_time": False,
                "robot_sim.check_after": "never", "/**.use_rl": False}
    g = ros_graph(preset_paths("robot_base"), overrides=cfg_over, nodes=["base_bridge"])
    g.stand_in_for_learners()
    cmd = g.record("cmd_vel", Twist)
    obs = g.record("observation", JointState)
    command = g.publisher("command", JointState)
    odom = g.publisher("odom", Odometry)
    # No odom publisher and no reset service yet: it warns, naming them, and stops the base.
    g.wait_for(lambda: "no odom on /robot/odom" in g.log("base_bridge"), 60, "the odom warning")
    g.wait_for(lambda: len(cmd) > 0, 120, "a cmd_vel")
    assert all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in cmd)
    sx, sy = g.cfg["robot_world"]["start"]
    g.wait_for(lambda: (odom.publish(_odom(sx, sy, 1.0)), "the reset service /robot/robot_sim/reset (trigger) is "
                        "not there" in g.log("base_bridge"))[1], 60, "the reset warning")
    assert not obs and all(m.angular.z == 0.0 for m in cmd)  # it waits, without driving
    resets = []

    def on_reset(_req, resp):
        resets.append(1)
        resp.success = True
        return resp
    g.node.create_service(Trigger, "robot_sim/reset", on_reset)
    g.wait_for(lambda: (odom.publish(_odom(sx, sy, 1.0)), len(obs) >= 1)[1], 60, "the first observation")
    assert resets and dict(zip(obs[0].name, obs[0].position))["first"] == 1.0
    # A command becomes cmd_vel within the limits (u = 1: yaw rate -4 speed / wheel_base, clipped to -1).
    n = len(cmd)
    m = JointState(name=["o_com"], position=[1.0])
    m.header = obs[-1].header
    g.wait_for(lambda: (command.publish(m), odom.publish(_odom(sx, sy, 1.0)),
                        any(c.angular.z != 0.0 for c in cmd[n:]))[2], 30, "a driving cmd_vel")
    driving = next(c for c in cmd[n:] if c.angular.z != 0.0)
    assert driving.angular.z == -1.0 and driving.linear.x == pytest.approx(g.cfg["robot_world"]["speed"])
    # A NaN command: a zero Twist at once, and the trial ends as invalid.
    n = len(cmd)
    nan = JointState(name=["o_com"], position=[float("nan")])
    nan.header = obs[-1].header
    g.wait_for(lambda: (command.publish(nan), odom.publish(_odom(sx, sy, 1.0)),
                        any(json.loads(t.data)["end"] == "invalid command" for t in g.trials))[2], 30,
               "the trial's end")
    g.wait_for(lambda: any(c.linear.x == 0.0 and c.angular.z == 0.0 for c in cmd[n:]), 60, "the zero Twist")
    g.wait_for(lambda: cmd[-1].linear.x == 0.0 and cmd[-1].angular.z == 0.0, 60, "the base stopped")
    assert "is not finite" in g.log("base_bridge")
    # Odom stops: a zero Twist, a warning, and no observation until it comes back.
    g.wait_for(lambda: g.log("base_bridge").count("no odom on") >= 2, 120, "the second odom warning")
    k = len(obs)
    assert cmd[-1].linear.x == 0.0 and cmd[-1].angular.z == 0.0
    g.wait_for(lambda: (odom.publish(_odom(sx, sy, 1.0)), "odom is back" in g.log("base_bridge"))[1], 120, "odom back")
    assert len(obs) >= k
    # Shutdown: the last cmd_vel is a zero Twist.
    n = len(cmd)
    g.wait_for(lambda: (command.publish(m), odom.publish(_odom(sx, sy, 1.0)), len(cmd) > n + 2)[2], 120, "commands")
    os.killpg(g.procs["base_bridge"].pid, signal.SIGINT)
    assert g.procs["base_bridge"].wait(30) == 0
    g.wait_for(lambda: cmd[-1].linear.x == 0.0 and cmd[-1].angular.z == 0.0, 60, "the stop")


def test_a_twist_stamped_base_is_found_by_auto_and_driven_with_stamps(ros_graph):
    from geometry_msgs.msg import TwistStamped
    g = ros_graph(preset_paths("robot_base"), overrides={"robot_sim.max_trials": 2, "robot_sim.real_time_factor": 4.0,
                                                           "robot_sim.cmd_vel_type": "twist_stamped",
                                                           "base_bridge.frame_id": "my_base"})
    cmd = g.record("cmd_vel", TwistStamped)
    g.wait_for(lambda: len(g.trials) >= 1, 600, "a trial on the TwistStamped base")
    assert ("cmd_vel_type auto: /robot/cmd_vel's subscriber takes geometry_msgs/msg/TwistStamped"
            in g.log("base_bridge"))
    assert cmd and all(m.header.frame_id == "my_base" for m in cmd) and any(m.twist.angular.z != 0.0 for m in cmd)
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in cmd]
    assert stamps == sorted(stamps) and stamps[-1] > 0  # the bridge's sim time
    assert "reset: placed at" in g.log("robot_sim")


def test_a_cmd_vel_subscriber_of_the_other_type_is_said_once_and_sent_nothing(ros_graph):
    from geometry_msgs.msg import TwistStamped
    g = ros_graph(preset_paths("robot_base"), overrides={"base_bridge.cmd_vel_type": "twist", "/**.use_rl": False},
                  nodes=["base_bridge"])
    g.stand_in_for_learners()
    g.record("cmd_vel", TwistStamped)
    said = ("/robot/cmd_vel: harness takes geometry_msgs/msg/TwistStamped; base_bridge sends geometry_msgs/msg/Twist "
            "(cmd_vel_type twist): nothing is sent")
    g.wait_for(lambda: said in g.log("base_bridge"), 60, "the type warning")
    g.wait_for(lambda: "waiting 10 s for the graph" in g.log("base_bridge"), 120, "a later warning")
    assert g.log("base_bridge").count(said) == 1 and not g.trials
    # Now a Twist subscriber too (a second participant): the zero Twist of a blind bridge reaches it.
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=g.domain_id)
    try:
        from rclpy.executors import SingleThreadedExecutor
        node = rclpy.create_node("base", namespace="/robot", context=ctx)
        got = []
        node.create_subscription(Twist, "cmd_vel", got.append, 10)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        g.wait_for(lambda: (ex.spin_once(timeout_sec=0.05), bool(got))[1], 60, "a zero Twist")
        assert all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in got)
        ex.shutdown()
        node.destroy_node()
    finally:
        ctx.try_shutdown()


def test_auto_takes_the_first_type_and_says_when_another_appears(ros_graph):
    from geometry_msgs.msg import TwistStamped
    g = ros_graph(preset_paths("robot_base"), overrides={"/**.use_rl": False}, nodes=["base_bridge"])
    g.stand_in_for_learners()
    g.wait_for(lambda: "cmd_vel_type auto: no subscriber on /robot/cmd_vel yet" in g.log("base_bridge"), 60,
               "the waiting warning")
    g.record("cmd_vel", Twist)
    g.wait_for(lambda: "subscriber takes geometry_msgs/msg/Twist" in g.log("base_bridge"), 60, "auto's choice")
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=g.domain_id)
    try:
        node = rclpy.create_node("stamped_base", namespace="/robot", context=ctx)
        node.create_subscription(TwistStamped, "cmd_vel", lambda m: None, 10)
        said = ("/robot/cmd_vel: stamped_base takes geometry_msgs/msg/TwistStamped; base_bridge sends "
                "geometry_msgs/msg/Twist (cmd_vel_type auto)\n")
        g.wait_for(lambda: said in g.log("base_bridge"), 60, "the other type's warning")
        node.destroy_node()
    finally:
        ctx.try_shutdown()
    assert g.log("base_bridge").count("stamped_base takes") == 1


class _Info:
    def __init__(self, node_name, topic_type):
        self.node_name, self.topic_type = node_name, topic_type


class _Said:
    def __init__(self):
        self.lines = []

    def info(self, m):
        self.lines.append(("info", m))

    def warning(self, m):
        self.lines.append(("warning", m))

    def error(self, m):
        self.lines.append(("error", m))


@pytest.mark.parametrize("kind, subs, chosen, sendable, said", [
    ("auto", [], None, False, ("warning", "waiting to learn the base's type")),
    ("auto", [("base", "Twist")], "twist", True, ("info", "subscriber takes geometry_msgs/msg/Twist")),
    ("auto", [("base", "TwistStamped")], "twist_stamped", True, ("info", "takes geometry_msgs/msg/TwistStamped")),
    ("auto", [("a", "Twist"), ("b", "TwistStamped")], None, False,
     ("error", "take both Twist (a) and TwistStamped (b): set base_bridge.cmd_vel_type")),
    ("twist", [("b", "TwistStamped")], "twist", False, ("warning", "b takes geometry_msgs/msg/TwistStamped; base_bridge "
                                                        "sends geometry_msgs/msg/Twist (cmd_vel_type twist): nothing")),
    ("twist_stamped", [("a", "Twist"), ("b", "TwistStamped")], "twist_stamped", True,
     ("warning", "a takes geometry_msgs/msg/Twist; base_bridge sends geometry_msgs/msg/TwistStamped")),
])
def test_cmd_vel_s_type_is_decided_from_its_subscribers(kind, subs, chosen, sendable, said, monkeypatch):
    # BaseBridgeNode.check_cmd_vel on a stand-in of the node (its subscribers as the graph gives them),
    # checked twice: what it says, it says once.
    from types import SimpleNamespace

    from dual_learner.tasks.robot import bridge_node
    monkeypatch.setattr(bridge_node.topics, "publisher", lambda node, name, msg_type=None: msg_type)
    log = _Said()
    fake = SimpleNamespace(
        cmd_kind=None if kind == "auto" else kind, cmd_pub=None, cmd_sendable=False, cmd_said=None, cmd_unnamed=0,
        cfg={"base_bridge": {"cmd_vel_type": kind}}, resolve_topic_name=lambda t: "/robot/" + t,
        get_subscriptions_info_by_topic=lambda t: [_Info(n, f"geometry_msgs/msg/{ty}") for n, ty in subs],
        get_logger=lambda: log)
    for _ in range(2):
        bridge_node.BaseBridgeNode.check_cmd_vel(fake)
    assert fake.cmd_kind == chosen and fake.cmd_sendable == sendable
    if chosen is not None and kind == "auto":
        assert fake.cmd_pub is bridge_node.cmd_vel_class(chosen)
    assert [level for level, _m in log.lines].count(said[0]) == 1 and said[1] in " ".join(m for _l, m in log.lines)


def test_a_hung_harness_teardown_is_left_behind_with_its_domain_held(monkeypatch, capsys):
    # Fast DDS can deadlock while deleting a writer (eProsima/Fast-DDS#6502): the harness then leaves
    # its node's teardown behind, within its bound, and keeps the domain from the next graph.
    import fcntl
    import threading

    from dual_learner.tools import harness
    g = harness.Graph(preset_paths("robot_base"), nodes=[])
    g.start()
    lock_fd, dom = g._domain_lock, g.domain_id
    release, real_destroy = threading.Event(), g._node.destroy_node
    monkeypatch.setattr(g._node, "destroy_node", lambda: (release.wait(), real_destroy()))
    monkeypatch.setattr(harness, "TEARDOWN_BOUND_S", 0.5)
    g.stop()
    assert "did not end within" in capsys.readouterr().err
    probe = os.open(os.path.join(harness._LOCKS, f"{dom}.lock"), os.O_RDWR)
    try:
        with pytest.raises(OSError):
            fcntl.flock(probe, fcntl.LOCK_EX | fcntl.LOCK_NB)  # still held
    finally:
        os.close(probe)
        release.set()
        harness.release_domain(lock_fd)


def test_the_bridge_alone_holds_the_world_of_a_base_file(ros_graph):
    """On a user's base robot_sim does not run: base_bridge holds robot_world (the task's world) as
    parameters of its own, with the values the base's file gives (config/examples/turtlebot3_base.yaml)."""
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter_client import AsyncParameterClient
    files = preset_paths("robot") + [os.path.join(os.path.dirname(preset_paths("robot")[0]), "examples",
                                                  "turtlebot3_base.yaml")]
    g = ros_graph(files, overrides={"/**.use_rl": False, "/**.use_sim_time": False}, nodes=["base_bridge"])
    c = AsyncParameterClient(g.node, f"{g.namespace}/base_bridge")
    g.wait_for(c.services_are_ready, 60, "base_bridge's parameter services")
    got = g.answer(lambda: c.get_parameters(["goal", "speed", "arena_size", "max_linear"]), "base_bridge's parameters")
    goal, speed, arena, max_linear = got.values
    assert goal.type == ParameterType.PARAMETER_DOUBLE_ARRAY and list(goal.double_array_value) == [-0.7, 0.6]
    assert speed.double_value == 0.15 and arena.double_value == 3.0 and max_linear.double_value == 0.22
    assert g.cfg["robot_world"]["goal"] == [-0.7, 0.6]
