"""base_bridge: the learners on any ROS 2 differential-drive base through its standard topics. It
reads `odom` (nav_msgs/Odometry; `scan`, sensor_msgs/LaserScan, with wall_source scan), publishes the
robot task's `observation` for the learners (the same labelled message robot_sim publishes, from the
same world functions: tasks/robot/bridge.py) and turns the mixer's `command` into `cmd_vel`
(geometry_msgs/Twist, or TwistStamped: cmd_vel_type) with robot_sim's differential drive, clipped to max_linear and max_angular.
Free-running: an observation every 1 / rate from the latest odom; a command is applied when it comes.
Between trials: a zero Twist, the reset service, an odom at the start, a turn in place where the trial
needs its heading. It publishes trial_summary, trial_stats and run_summary as a simulator does.

Never blind: a zero Twist on shutdown, on a non-finite command, and whenever odom has not come for
odom_timeout (the trial waits for it); the goal and the avoided object move live on goal_pose and
avoid_pose (geometry_msgs/PoseStamped, odom frame). The executable is nodes/base_bridge.py."""
import math
import time

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.clock import Clock as RClock
from rclpy.clock import ClockType

from ...nodes import topics
from ...nodes.messages import json_msg, observation_msg, stamp_key
from ...nodes.parameters import ParamError, SchemaNode
from ...nodes.runtime import wait_acked
from ...nodes.sim_node import LEAVE_ACK_S, WAIT_NOTE_S, graph_ready, trial_stats_msg
from .bridge import DONE, RESET, RUN, TURN, BaseBridge

STOP_REPEAT_S = 0.5  # while blind, the zero Twist again this often (wall clock)
CMD_TYPES = {"twist": "geometry_msgs/msg/Twist", "twist_stamped": "geometry_msgs/msg/TwistStamped"}
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"  # rmw's name of an endpoint whose node is not known yet
NAME_WAIT_ROUNDS = 200  # checks (every 50 ms, 10 s) that wait for an endpoint's node name: 2 s was too short once on a slow cold CI run


def cmd_vel_class(kind):
    """cmd_vel's message class for a cmd_vel_type (twist, twist_stamped)."""
    return TwistStamped if kind == "twist_stamped" else Twist
# A reset request unanswered this long is sent again: Fast DDS drops a service's response when the
# client's response reader has not matched yet ("client will not receive response").
RESET_RESEND_S = 5.0


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class BaseBridgeNode(SchemaNode):
    section = "base_bridge"

    def __init__(self, args, context=None):
        super().__init__("base_bridge", args, context)
        if self.cfg["mixer"]["task"] != "robot":
            raise ParamError(f"{self.cfg.source}: /**.task is {self.cfg['mixer']['task']!r}; base_bridge drives the "
                             "robot task")
        b, r = self.cfg["base_bridge"], self.cfg["robot_sim"]
        self.bridge = BaseBridge(self.cfg)
        self.pose = None
        self.odom_at = None      # monotonic time of the last odom
        self.scan_min = None
        self.blind = False       # no odom for odom_timeout: stopped, waiting
        self.stopped_at = 0.0    # the last zero Twist while blind (wall clock)
        self.reset_future = None
        self.reset_asked = 0.0
        self.reset_sent = 0.0
        self.pending = None      # stamp of the observation awaiting its command
        self.latency = []        # odom in -> cmd_vel out [s], per command (bench_bridge.py)
        self.ticks = self.late = 0  # observations that wanted a command, and those whose command came late
        self.obs_odom_at = None
        self.last_ns = 0
        self.n_learners = int(self.cfg["mixer"]["use_ico"]) + int(self.cfg["mixer"]["use_rl"])
        self.outputs = [self.resolve_topic_name(t) for t, on in (("o_ico", self.cfg["mixer"]["use_ico"]),
                                                                  ("o_rl", self.cfg["mixer"]["use_rl"])) if on]
        self.started = False
        self.waiting_since, self.notes = time.monotonic(), 0
        self.cmd_kind = None if b["cmd_vel_type"] == "auto" else b["cmd_vel_type"]  # auto: from the base's subscriber
        self.cmd_pub = None if self.cmd_kind is None else topics.publisher(
            self, "cmd_vel", msg_type=cmd_vel_class(self.cmd_kind))
        self.cmd_sendable = False  # a subscriber of cmd_vel's type is there (else nothing is sent)
        self.cmd_said = None       # the last thing said about cmd_vel's subscribers (each said once)
        self.cmd_unnamed = 0       # checks waited for a subscriber's node name
        self.obs_pub = topics.publisher(self, "observation")
        self.trial_pub = topics.publisher(self, "trial_summary")
        self.stats_pub = topics.publisher(self, "trial_stats")
        self.run_pub = topics.publisher(self, "run_summary")
        topics.subscription(self, "odom", self.on_odom)
        if b["wall_source"] == "scan":
            topics.subscription(self, "scan", self.on_scan)
        topics.subscription(self, "command", self.on_command)
        topics.subscription(self, "goal_pose", lambda m: self.on_object("goal", m))
        topics.subscription(self, "avoid_pose", lambda m: self.on_object("blue", m))
        from std_srvs.srv import Empty, Trigger
        self.reset_type = Trigger if b["reset_type"] == "trigger" else Empty
        self.reset_client = self.create_client(self.reset_type, b["reset_service"])
        wall = RClock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self.bridge.period, self.on_tick)  # the node's clock: sim time under use_sim_time
        self.create_timer(0.05, self.on_watch, clock=wall)
        self.wait_subscribers = r["wait_subscribers"]
        self.trace = [] if r["trace_file"] else None  # robot_sim.trace_file: every trial's path

    # -- inputs -----------------------------------------------------------------------------------
    def on_odom(self, msg):
        p = msg.pose.pose
        self.pose = (p.position.x, p.position.y, yaw_of(p.orientation))
        self.odom_at = time.monotonic()
        if self.blind:
            self.blind = False
            self.get_logger().info("odom is back: the trial goes on")

    def on_scan(self, msg):
        finite = [x for x in msg.ranges if math.isfinite(x) and x >= msg.range_min]
        self.scan_min = min(finite) if finite else None

    def on_object(self, which, msg):
        self.bridge.move(which, msg.pose.position.x, msg.pose.position.y)
        self.get_logger().info(f"{which} moved to ({msg.pose.position.x:.3f}, {msg.pose.position.y:.3f})")

    def on_command(self, msg):
        if len(msg.position) != 1 or self.bridge.phase != RUN or self.blind:
            return
        v, om, finite = self.bridge.velocity(msg.position[0])
        if not finite:
            self.get_logger().warning(f"command {msg.position[0]!r} is not finite: a zero Twist, and the trial ends")
            self.bridge.invalid_command()
        self.drive(v, om)
        if self.pending is not None and stamp_key(msg.header.stamp) == self.pending:
            self.latency.append(time.monotonic() - self.obs_odom_at)
            self.pending = None

    def drive(self, v=0.0, om=0.0):
        if not self.cmd_sendable:  # no base of this type listens: nothing into a type mismatch
            return
        if self.cmd_kind == "twist_stamped":
            m = TwistStamped()
            m.header.stamp = self.get_clock().now().to_msg()
            m.header.frame_id = self.cfg["base_bridge"]["frame_id"]
            t = m.twist
        else:
            m = t = Twist()
        t.linear.x, t.angular.z = float(v), float(om)
        self.cmd_pub.publish(m)

    def check_cmd_vel(self):
        """cmd_vel's subscribers and their types: auto takes the one type they take; a subscriber of
        the other type is said once; nothing is sent while none takes the bridge's type."""
        topic = self.resolve_topic_name("cmd_vel")
        infos = self.get_subscriptions_info_by_topic(topic)
        # An endpoint is seen before its node's name (ROS's graph information comes later): wait
        # for the name a little, so that what is said names it.
        if any(i.node_name == UNKNOWN_NODE for i in infos) and self.cmd_unnamed < NAME_WAIT_ROUNDS:
            self.cmd_unnamed += 1
            return
        self.cmd_unnamed = 0
        by = {}
        for info in infos:
            by.setdefault(info.topic_type, []).append(
                "an unnamed participant" if info.node_name == UNKNOWN_NODE else info.node_name)
        kinds = {k for k, ty in CMD_TYPES.items() if ty in by}
        if self.cmd_kind is None and len(kinds) == 1:
            self.cmd_kind = kinds.pop()
            self.cmd_pub = topics.publisher(self, "cmd_vel", msg_type=cmd_vel_class(self.cmd_kind))
            self.get_logger().info(f"cmd_vel_type auto: {topic}'s subscriber takes {CMD_TYPES[self.cmd_kind]}")
        if self.cmd_kind is None:
            said = ("clash" if kinds else "none")
            if said == "clash":
                msg = (f"{topic}'s subscribers take both Twist ({', '.join(by[CMD_TYPES['twist']])}) and "
                       f"TwistStamped ({', '.join(by[CMD_TYPES['twist_stamped']])}): set base_bridge.cmd_vel_type")
            else:
                msg = f"cmd_vel_type auto: no subscriber on {topic} yet; waiting to learn the base's type"
            if said != self.cmd_said:
                self.cmd_said = said
                (self.get_logger().error if said == "clash" else self.get_logger().warning)(msg)
            return
        mine = CMD_TYPES[self.cmd_kind]
        other = {ty: nodes for ty, nodes in by.items() if ty != mine}
        self.cmd_sendable = mine in by
        said = (self.cmd_sendable, tuple(sorted(other)))
        if other and said != self.cmd_said:
            self.cmd_said = said
            names = "; ".join(f"{', '.join(n)} take{'s' if len(n) == 1 else ''} {ty}" for ty, n in other.items())
            self.get_logger().warning(f"{topic}: {names}; base_bridge sends {mine} (cmd_vel_type "
                                      f"{self.cfg['base_bridge']['cmd_vel_type']})"
                                      + ("" if self.cmd_sendable else ": nothing is sent until a subscriber of "
                                         "that type is there"))

    # -- the graph --------------------------------------------------------------------------------
    def ready(self):
        return self.cmd_sendable and graph_ready(self)

    def on_watch(self):
        """Wall-clock checks: odom's timeout, the graph and the reset service while waiting."""
        now = time.monotonic()
        b = self.cfg["base_bridge"]
        self.check_cmd_vel()
        if self.odom_at is None or now - self.odom_at > b["odom_timeout"]:
            if self.blind and now - self.stopped_at >= STOP_REPEAT_S:
                # Kept stopped while blind: a base that missed the first zero Twist (or one that
                # joined later) gets it again.
                self.stopped_at = now
                self.drive()
            if not self.blind and self.bridge.phase != DONE:
                self.blind = True
                self.stopped_at = now
                self.drive()
                self.get_logger().warning(
                    f"no odom on {self.resolve_topic_name('odom')} for {b['odom_timeout']} s "
                    f"({self.count_publishers(self.resolve_topic_name('odom'))} publishers): a zero Twist; the trial "
                    "waits for odom")
        if not self.started and now - self.waiting_since > WAIT_NOTE_S * (self.notes + 1):
            self.notes += 1
            self.get_logger().warning(
                f"waiting {now - self.waiting_since:.0f} s for the graph: observation has "
                f"{self.obs_pub.get_subscription_count()} of {self.n_learners} learners, command "
                f"{self.count_publishers(self.resolve_topic_name('command'))} of 1 publisher, odom "
                f"{self.count_publishers(self.resolve_topic_name('odom'))} publishers")

    # -- the trials -------------------------------------------------------------------------------
    def on_tick(self):
        if not self.started:
            if not self.ready():
                return
            self.started = True
        if self.blind or self.pose is None:
            return
        br = self.bridge
        if br.phase == RESET:
            self.reset_step()
        elif br.phase == TURN:
            om = br.turn(self.pose)
            self.drive(0.0, om or 0.0)
        if br.phase == RUN:
            self.run_step()

    def reset_step(self):
        br, b = self.bridge, self.cfg["base_bridge"]
        if self.reset_future is None:
            self.drive()
            if not self.reset_client.service_is_ready():
                if time.monotonic() - self.reset_asked > WAIT_NOTE_S:
                    self.reset_asked = time.monotonic()
                    self.get_logger().warning(
                        f"the reset service {self.resolve_service_name(b['reset_service'])} ({b['reset_type']}) is not there: waiting "
                        "(a real base: put it back at robot_sim.start, or give base_bridge.reset_service a homing "
                        "behaviour's service)")
                return
            self.reset_future = self.reset_client.call_async(self.reset_type.Request())
            self.reset_sent = time.monotonic()
            return
        if not self.reset_future.done():
            if time.monotonic() - self.reset_sent > RESET_RESEND_S:
                self.get_logger().warning(f"no answer from the reset service in {RESET_RESEND_S:.0f} s: asking again")
                self.reset_future = None
            return
        if br.at_start(self.pose):
            self.reset_future = None
            br.reset_done(self.pose)

    def run_step(self):
        obs, summary = self.bridge.tick(self.pose, self.scan_min)
        if self.trace is not None:  # as robot_sim's trace: trial, check, t, x, y, heading, phi_G, phi_B, u
            self.trace.append([obs.trial, float(obs.check), self.bridge.steps * self.bridge.period, *self.pose,
                               obs.raw[0], obs.raw[1], 0.0])
        # Stamped with the node's clock (sim time under use_sim_time), strictly increasing: the
        # learners take a repeated stamp for a re-send.
        ns = max(self.get_clock().now().nanoseconds, self.last_ns + 1)
        self.last_ns = ns
        st = Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        self.obs_pub.publish(observation_msg(st, obs))
        if not obs.last:
            if self.latency:  # counted from the first command on: before it the learners are starting
                self.ticks += 1
                self.late += self.pending is not None  # the last observation's command has not come yet
            self.pending, self.obs_odom_at = stamp_key(st), self.odom_at
            return
        self.pending = None
        self.drive()
        self.publish_trial(summary)
        if self.bridge.phase == DONE:
            self.end_run()

    def publish_trial(self, summary):
        self.trial_pub.publish(json_msg(summary))
        self.stats_pub.publish(trial_stats_msg(summary))
        self.get_logger().info(f"trial {summary['trial']}: {summary['steps']} steps, {summary['end']}"
                               + (" (check trial)" if summary["check_trial"] else ""))

    def end_run(self):
        from ...io import atomic_json
        r = self.cfg["robot_sim"]
        summary = self.bridge.run_summary()
        if self.trace is not None:
            import numpy as np

            from ...io import atomic_save
            atomic_save(r["trace_file"], trace=np.array(self.trace))
        if r["run_summary_file"]:
            atomic_json(r["run_summary_file"], summary)
        self.run_pub.publish(json_msg(summary))
        self.get_logger().info(f"run ended: {summary}")
        if r["shutdown_on_done"]:
            self.create_timer(r["shutdown_delay"], self.leave, clock=RClock(clock_type=ClockType.STEADY_TIME))

    def leave(self):
        wait_acked((self.trial_pub, self.stats_pub, self.run_pub), LEAVE_ACK_S)
        self.request_exit()

    def on_shutdown(self):
        """The base stops before the node leaves (and the stop is acknowledged, within a second)."""
        self.drive()
        if self.cmd_pub is not None:
            wait_acked((self.cmd_pub,), 1.0)
        b = self.cfg["base_bridge"]
        if b["latency_file"] and self.latency:
            import numpy as np

            from ...io import atomic_save
            atomic_save(b["latency_file"], latency_s=np.array(self.latency), ticks=self.ticks, late=self.late)

