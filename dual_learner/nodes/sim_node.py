"""What both simulator nodes share: /clock, the observation of each step, trial and run
summaries, lockstep (step only when the command stamped with the current observation's time
arrives, re-send on a timeout) and free-running modes, the trace file. A subclass makes the plant
and publishes its own state messages."""
import time

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from .common import (LATCHED_QOS, LOG_QOS, STEP_QOS, SchemaNode, _exit, json_msg, observation_msg,
                     stamp_key)


class SimNode(SchemaNode):
    section = None
    task = None
    trace_all_trials = False  # the trace file keeps every trial (else the last)

    def __init__(self, args):
        super().__init__(self.section, args)
        if self.cfg["mixer"]["task"] != self.task:
            from .common import ParamError
            raise ParamError(f"{self.cfg.source}: /**.task is {self.cfg['mixer']['task']!r}; {self.section} "
                             f"simulates task {self.task!r}")
        c = self.cfg[self.section]
        self.sim = self.make_sim()
        self.dt_ns = int(round(c["dt"] * 1e9))
        self.clock_every = c["clock_every"]
        self.state_every = c["state_every"]
        self.trace_file = c["trace_file"]
        self.trace = []
        self.tick = 0
        self.n_learners = int(self.cfg["mixer"]["use_ico"]) + int(self.cfg["mixer"]["use_rl"])
        self.clock_pub = self.create_publisher(Clock, "/clock", QoSProfile(depth=10))
        self.obs_pub = self.create_publisher(JointState, "observation", STEP_QOS)
        self.make_state_publishers()
        self.trial_pub = self.create_publisher(String, "trial_summary", LOG_QOS)
        self.run_pub = self.create_publisher(String, "run_summary", LATCHED_QOS)
        self.create_subscription(JointState, "command", self.on_command, STEP_QOS)
        self.pending = None  # stamp of the observation awaiting its command
        self.sent_at = 0.0
        self.started = False
        self.exit_code = 0
        self.command = 0.0
        self.free = c["mode"] == "free"
        self.create_timer(0.02, self.on_timer, clock=self._wall_clock())
        if self.free:
            self.create_timer(c["dt"] / c["real_time_factor"], self.on_free_tick, clock=self._wall_clock())

    def _wall_clock(self):
        from rclpy.clock import Clock as RClock, ClockType
        return RClock(clock_type=ClockType.STEADY_TIME)

    def stamp(self):
        ns = self.tick * self.dt_ns
        return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    def ready(self):
        """The graph is connected: every learner listens and the mixer publishes commands."""
        return (self.obs_pub.get_subscription_count() >= self.n_learners
                and self.count_publishers(self.resolve_topic_name("command")) >= 1)

    def publish_step(self):
        st = self.stamp()
        obs = self.sim.observation()
        # The observation first: the learners start on it while the rest is published.
        self.obs_pub.publish(observation_msg(st, obs))
        if self.tick % self.clock_every == 0 or obs.last:
            self.clock_pub.publish(Clock(clock=st))
        if self.trace_file:
            if obs.first and not self.trace_all_trials:
                self.trace = []
            self.trace.append(self.trace_row())
        if self.tick % self.state_every == 0 or obs.last:
            self.publish_state(st)
        return self._pending(st, obs)

    def _pending(self, st, obs):
        self.pending = None if obs.last else stamp_key(st)
        self.sent_at = time.monotonic()
        return obs

    def advance(self):
        """Publish observations until one needs a command (a trial's last needs none)."""
        while True:
            obs = self.publish_step()
            if not obs.last:
                return
            if self.sim.done:
                if self.trace_file:
                    from ..io import atomic_save
                    atomic_save(self.trace_file, trace=np.array(self.trace))
                self.run_pub.publish(json_msg(self.sim.run_summary()))
                self.get_logger().info(f"run ended: {self.sim.run_summary()}")
                if self.cfg[self.section]["shutdown_on_done"]:
                    # Linger so that late subscribers still get the kept trial and run summaries.
                    self.create_timer(self.cfg[self.section]["shutdown_delay"], _exit, clock=self._wall_clock())
                return
            self.sim.next_trial()
            self.tick += 1

    def on_command(self, msg):
        if self.free:
            if len(msg.position) == 1:
                self.command = msg.position[0]
            return
        if self.pending is None or stamp_key(msg.header.stamp) != self.pending:
            return  # a re-sent or stale command: its step is done already
        value = msg.position[0] if len(msg.position) == 1 else float("nan")
        self.command = value
        self.apply(value)

    def on_free_tick(self):
        """Free-running: step with the latest command, whatever its stamp."""
        if self.started and not self.sim.done:
            self.apply(self.command)

    def apply(self, value):
        if self.trace:
            self.trace[-1][-1] = self.applied(value)  # the input applied from the recorded state
        summary = self.sim.step(value)
        if summary is not None:
            self.trial_pub.publish(json_msg(summary))
            if summary.get("reason", summary.get("end")) == "invalid command":
                self.get_logger().warning(f"trial {summary['trial']}: invalid command {value!r} refused")
        self.tick += 1
        self.advance()

    def on_timer(self):
        if not self.started:
            if self.ready():
                self.started = True
                self.advance()
            return
        if self.free:
            return
        timeout = self.cfg[self.section]["command_timeout"]
        if self.pending is not None and time.monotonic() - self.sent_at > timeout:
            self.get_logger().warning(f"no command for step {self.sim.total} after {timeout} s: re-sending")
            self.tick_resend()

    def tick_resend(self):
        st = self.stamp()
        self.obs_pub.publish(observation_msg(st, self.sim.observation()))
        self.sent_at = time.monotonic()
