"""robot_sim: the mobile robot of Sec. 5.2 in pymunk as a node. Its state goes out as odom
(nav_msgs/Odometry: pose in the arena frame `odom`, forward speed and yaw rate in `base_link`) and ir
(sensor_msgs/LaserScan in `base_link`, 8 rays from the front clockwise: ranges from the centre in m,
the body's radius plus the distance beyond it, inf where nothing is within ir_range; intensities hold
the readings on [-1, 1]).

interface protocol (the default): the simulator of the learners' step protocol (sim_node.py).
interface base: only the base, as a Gazebo diff-drive robot is: it takes cmd_vel
(geometry_msgs/Twist or, with cmd_vel_type twist_stamped, TwistStamped: linear.x, angular.z), steps on a timer at real_time_factor, publishes /clock,
odom and scan (the same 8 rays) every step, stops when no cmd_vel came for command_timeout of sim time,
and offers ~/reset (std_srvs/Trigger: back at `start`, the heading drawn within heading_range_deg);
base_bridge runs the trials on it. The executable is nodes/robot_sim.py."""
import math

import numpy as np
from builtin_interfaces.msg import Time
from nav_msgs.msg import Odometry
from rclpy.clock import Clock as RClock
from rclpy.clock import ClockType
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, LaserScan
from std_srvs.srv import Trigger

from ... import slots as S
from ...nodes import topics
from ...nodes.messages import Template
from ...nodes.parameters import ParamError, SchemaNode
from ...nodes.sim_node import SimNode
from .bridge_node import cmd_vel_class
from .kernel import start_heading
from .sim import RobotSim


class RobotSimNode(SimNode):
    section = "robot_sim"
    task = "robot"
    trace_all_trials = True

    def make_state_publishers(self):
        self.odom_pub = topics.publisher(self, "odom")
        self.ir_pub = topics.publisher(self, "ir")
        self.sensing_pub = topics.publisher(self, "sensing")
        self.state_bytes = StateBytes(self.sim)
        return [self.odom_pub, self.ir_pub, self.sensing_pub]

    def trace_row(self):
        """(trial, check trial, t, x, y, heading, phi_G, phi_B, u) of every step of every trial."""
        x, y, a = self.sim.pose
        return [self.sim.obs_trial, float(self.sim.checking), self.sim.steps * self.sim.dt, x, y, a,
                self.sim.raw[0], self.sim.raw[1], 0.0]

    def applied(self, value):
        return value

    def publish_state(self, key):
        v, om = self.sim.velocity(self.command) if math.isfinite(self.command) else (0.0, 0.0)
        self.odom_pub.publish(self.state_bytes.odom(key, self.sim.pose, v, om))
        self.ir_pub.publish(self.state_bytes.scan(key, self.sim))
        self.sensing_pub.publish(SENSING.encode(key, (*self.sim.raw, *self.sim.D)))


# sensing as serialised bytes: the angles to the goal and the object, and their distances.
SENSING_NAMES = ("phi_G", "phi_B", "D_G", "D_B")
SENSING = Template(JointState(name=list(SENSING_NAMES)), [("position", 4, "<f8")])


class StateBytes:
    """odom and the IR scan as serialised bytes (messages.Template): the same messages as
    odom_msg and scan_msg make, at a fraction of their cost per step."""

    def __init__(self, sim):
        self.odom_t = Template(odom_msg(Time(), (0.0, 0.0, 0.0), 0.0, 0.0), [
            ("pose.pose.position.x", None, "<f8"), ("pose.pose.position.y", None, "<f8"),
            ("pose.pose.orientation.z", None, "<f8"), ("pose.pose.orientation.w", None, "<f8"),
            ("twist.twist.linear.x", None, "<f8"), ("twist.twist.angular.z", None, "<f8")])
        n = len(sim.ir()[0])
        self.scan_t = Template(scan_msg(Time(), sim), [("ranges", n, "<f4"), ("intensities", n, "<f4")])
        self.r = float(sim.shape.radius)

    def odom(self, key, pose, v, om):
        x, y, a = pose
        return self.odom_t.encode(key, x, y, math.sin(0.5 * a), math.cos(0.5 * a), v, om)

    def scan(self, key, sim):
        readings, dists = sim.ir()
        return self.scan_t.encode(key, self.r + np.asarray(dists, dtype=float), readings)


def odom_msg(st, pose, v, om):
    x, y, a = pose
    od = Odometry()
    od.header.stamp = st
    od.header.frame_id = "odom"
    od.child_frame_id = "base_link"
    od.pose.pose.position.x = float(x)
    od.pose.pose.position.y = float(y)
    od.pose.pose.orientation.z = math.sin(0.5 * a)
    od.pose.pose.orientation.w = math.cos(0.5 * a)
    od.twist.twist.linear.x = float(v)
    od.twist.twist.angular.z = float(om)
    return od


def scan_msg(st, sim):
    readings, dists = sim.ir()
    scan = LaserScan()
    scan.header.stamp = st
    scan.header.frame_id = "base_link"
    scan.angle_min = 0.0
    scan.angle_increment = -math.pi / 4  # clockwise: front, front-right, right, ...
    scan.angle_max = -7 * math.pi / 4
    # Ranges from the frame's origin (the body's centre), as RViz draws them: the body's radius
    # plus the distance beyond the body; the sensors see from the body's surface outwards.
    r = float(sim.shape.radius)
    scan.range_min = r
    scan.range_max = r + float(sim.ir_range)
    scan.ranges = [r + float(d) for d in dists]
    scan.intensities = [float(r) for r in readings]
    return scan


class RobotBaseNode(SchemaNode):
    """robot_sim with interface base (the module's docstring)."""
    section = "robot_sim"

    def __init__(self, args, context=None):
        super().__init__("robot_sim", args, context)
        c = self.cfg["robot_sim"]
        if self.cfg["mixer"]["task"] != "robot":
            raise ParamError(f"{self.cfg.source}: /**.task is {self.cfg['mixer']['task']!r}; robot_sim simulates task "
                             "'robot'")
        self.sim = RobotSim(self.cfg)  # its pymunk world (its trials are base_bridge's business)
        self.dt_ns = int(round(c["dt"] * 1e9))
        self.tick = 0
        self.v = self.om = 0.0
        self.last_cmd = 0       # the tick of the last cmd_vel
        self.resets = 0
        self.clock_pub = topics.publisher(self, "/clock")
        self.odom_pub = topics.publisher(self, "odom")
        self.scan_pub = topics.publisher(self, "scan")
        self.state_bytes = StateBytes(self.sim)
        self.stamped = c["cmd_vel_type"] == "twist_stamped"
        topics.subscription(self, "cmd_vel", self.on_cmd_vel, msg_type=cmd_vel_class(c["cmd_vel_type"]))
        self.create_service(Trigger, "~/reset", self.on_reset)
        self.create_timer(c["dt"] / c["real_time_factor"], self.on_step,
                          clock=RClock(clock_type=ClockType.STEADY_TIME))
        self.follow_run_end()

    def on_cmd_vel(self, msg):
        t = msg.twist if self.stamped else msg
        v, om = t.linear.x, t.angular.z
        if not (math.isfinite(v) and math.isfinite(om)):
            self.get_logger().warning("a non-finite cmd_vel ignored (the base stops)", throttle_duration_sec=5.0)
            v = om = 0.0
        self.v, self.om, self.last_cmd = v, om, self.tick

    def on_reset(self, _req, resp):
        W = self.sim.W
        heading = start_heading(W, self.cfg["robot_sim"]["seed"], self.cfg["robot_sim"]["run"], self.resets)
        self.resets += 1
        self.sim.place(W[S.W_SX], W[S.W_SY], heading)
        self.v = self.om = 0.0
        resp.success = True
        resp.message = f"at ({W[S.W_SX]:.3f}, {W[S.W_SY]:.3f}), heading {math.degrees(heading):.1f} deg"
        self.get_logger().info("reset: placed " + resp.message)
        return resp

    def on_step(self):
        c = self.cfg["robot_sim"]
        if (self.tick - self.last_cmd) * c["dt"] > c["command_timeout"]:
            self.v = self.om = 0.0  # a base's own safety: no command for a while, stop
        self.sim.move(self.v, self.om)
        self.tick += 1
        ns = self.tick * self.dt_ns
        st = Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        if self.tick % c["clock_every"] == 0:
            self.clock_pub.publish(Clock(clock=st))
        if self.tick % c["state_every"] == 0:
            self.odom_pub.publish(self.state_bytes.odom(ns, self.sim.pose, self.v, self.om))
            self.scan_pub.publish(self.state_bytes.scan(ns, self.sim))


def make(args):
    """robot_sim's node by its interface parameter (read as the node reads its files)."""
    from ...nodes.parameters import load_node_config, ros_names
    ns, name = ros_names(args)
    cfg = load_node_config(args, "robot_sim", ns or "/", name or "robot_sim")
    return (RobotBaseNode if cfg["robot_sim"]["interface"] == "base" else RobotSimNode)(args)


make.section = "robot_sim"

