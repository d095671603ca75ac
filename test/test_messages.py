"""The per-step messages as serialised bytes (nodes/messages.py Layout): every reader sees the
same sensor_msgs/JointState a rclpy publisher would send, and the nodes read rclpy's own bytes too."""
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from dual_learner import config, tasks
from dual_learner.nodes.messages import (
    ObservationReader,
    Template,
    labelled,
    layout,
    observation_bytes,
    observation_msg,
    parse_observation,
    read_labelled,
    stamp_of,
)

from .conftest import CONFIG

# Names of every length modulo 4 and 8, so that each kind of padding occurs.
NAMES = [["o_com"], ["o_ico", "active"], ["o_rl", "active", "delta"], ["a", "bb", "ccc", "dddd", "eeeee"]]
KEY = 12 * 1_000_000_000 + 340_000_000


@pytest.mark.parametrize("names", NAMES)
def test_layout_bytes_are_the_joint_state(names):
    values = np.arange(len(names), dtype=float) * 0.1 - 0.05
    raw = layout(names).encode(KEY, values)
    m = deserialize_message(raw, JointState)
    assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id) == (12, 340_000_000, "")
    assert list(m.name) == names and list(m.position) == values.tolist()
    assert len(m.velocity) == 0 and len(m.effort) == 0
    # rclpy's bytes of the same message carry the same payload (they differ only in padding,
    # which rclpy leaves uninitialised, and in trailing bytes).
    ref = deserialize_message(serialize_message(labelled(stamp_of(KEY), names, values)), JointState)
    assert ref == m


@pytest.mark.parametrize("names", NAMES)
def test_rclpy_bytes_are_read(names):
    values = np.linspace(-1, 1, len(names))
    raw = serialize_message(labelled(stamp_of(KEY), names, values))
    key, got_names, got = read_labelled(raw, layout(names))
    assert key == KEY and list(got_names) == names and got.tolist() == values.tolist()
    # In another layout (other names) it is read by its names.
    key, got_names, got = read_labelled(raw, layout(["something", "else"]))
    assert list(got_names) == names and got.tolist() == values.tolist()


def test_bad_bytes_refused():
    with pytest.raises(ValueError, match="not a JointState"):
        read_labelled(b"\x00\x01\x00\x00\x05", layout(["o_com"]))
    bad = JointState(name=["a", "b"], position=[1.0])
    with pytest.raises(ValueError, match="2 names but 1 values"):
        read_labelled(serialize_message(bad), layout(["a", "b"]))


@pytest.mark.parametrize("task, file", [("cartpole", "paper.yaml"), ("robot", "robot.yaml")])
def test_observation_bytes_read_back(task, file):
    cfg = config.load([f"{CONFIG}/{file}"])
    sim = tasks.get(task).make_sim(cfg)
    n = cfg["ico_learner"]["n_inputs"]
    reader = ObservationReader(n)
    for i in range(3):
        obs = sim.observation()
        raw = observation_bytes(KEY + i, obs)
        expected = parse_observation(deserialize_message(raw, JointState), n)
        for source in (raw, serialize_message(observation_msg(stamp_of(KEY + i), obs))):
            key, got = reader.read(source)
            assert key == KEY + i
            for f in ("raw", "scaled", "reflex"):
                assert getattr(got, f).tolist() == getattr(expected, f).tolist() == getattr(obs, f).tolist()
                assert getattr(got, f).flags.writeable and getattr(got, f).flags.c_contiguous
            assert (got.reward, got.first, got.terminal, got.last, got.check, got.trial, got.step) == (
                obs.reward, obs.first, obs.terminal, obs.last, obs.check, obs.trial, obs.step)
        sim.step(0.1)
    other = JointState(name=["x_1", "y"], position=[1.0, 2.0])
    with pytest.raises(ValueError, match="expected the entries x_1"):
        reader.read(serialize_message(other))


def test_bags_read_the_bytes():
    """rosbags (the recorder's writer and the bags' readers) decodes the bytes as JointState."""
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_KILTED)
    m = store.deserialize_cdr(layout(["o_ico", "active"]).encode(KEY, [0.25, 1.0]), "sensor_msgs/msg/JointState")
    assert (m.header.stamp.sec, m.header.stamp.nanosec) == (12, 340_000_000)
    assert list(m.name) == ["o_ico", "active"] and m.position.tolist() == [0.25, 1.0]


def test_state_templates_are_the_messages():
    """joint_states, odom and the IR scan as bytes (messages.Template) equal the messages the nodes
    built before, as any subscriber reads them."""
    from builtin_interfaces.msg import Time
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan

    from dual_learner.tasks.cartpole.node import JOINTS
    from dual_learner.tasks.robot.node import StateBytes, odom_msg, scan_msg
    from dual_learner.tasks.robot.sim import RobotSim

    def wire(msg):
        return deserialize_message(serialize_message(msg), type(msg))
    st = stamp_of(KEY)
    js = deserialize_message(JOINTS.encode(KEY, (1.5, -0.1), (0.25, 0.5), (-3.0, 0.0)), JointState)
    assert js == wire(JointState(header=js.header, name=["cart", "pole"], position=[1.5, -0.1], velocity=[0.25, 0.5],
                                 effort=[-3.0, 0.0])) and js.header.stamp == st
    sim = RobotSim(config.load([f"{CONFIG}/robot.yaml"]))
    sb = StateBytes(sim)
    for u in (0.0, 0.7, -0.4):
        v, om = sim.velocity(u)
        assert deserialize_message(sb.odom(KEY, sim.pose, v, om), Odometry) == wire(odom_msg(st, sim.pose, v, om))
        scan = deserialize_message(sb.scan(KEY, sim), LaserScan)
        assert scan == wire(scan_msg(Time(sec=st.sec, nanosec=st.nanosec), sim))
        sim.step(u)
    with pytest.raises(ValueError, match="not found exactly once"):  # the second overwrote the first
        Template(JointState(name=["a"]), [("position", 1, "<f8"), ("position", 1, "<f8")])


def test_template_checks_the_header_and_leaves_its_message_unchanged():
    """A Template writes the stamp at the Header's place, so a message without one is refused;
    the message it is built from keeps its values (the sentinels go into a copy)."""
    from geometry_msgs.msg import Twist
    msg = JointState(name=["a", "b"], position=[1.0, 2.0])
    before = deserialize_message(serialize_message(msg), JointState)
    t = Template(msg, [("position", 2, "<f8")])
    assert msg == before
    js = deserialize_message(t.encode(KEY, (3.0, 4.0)), JointState)
    assert list(js.position) == [3.0, 4.0] and js.name == ["a", "b"] and js.header.stamp == stamp_of(KEY)
    with pytest.raises(ValueError, match="does not begin with a std_msgs/Header"):
        Template(Twist(), [("linear.x", None, "<f8")])
