"""What both simulator nodes share: /clock, the observation of each step, trial and run
summaries, lockstep (step only when the command stamped with the current observation's time
arrives, re-send on a timeout) and free-running modes, the trace file, the pause, resume and
reset_run services. A subclass names its task and section and supplies the four hooks declared
at the end of SimNode (its state publishers, its state messages, its trace rows, the applied input);
tasks/cartpole/node.py is the smallest."""
import faulthandler
import os
import sys
import threading
import time

import numpy as np
from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import SetBool, Trigger

from .. import tasks
from . import topics
from .messages import COMMAND, json_msg, layout, observation_bytes, read_labelled
from .parameters import SchemaNode
from .runtime import wait_acked

LEAVE_ACK_S = 5.0  # how long leave() waits for the kept summaries' acknowledgements
WAIT_NOTE_S = 10.0  # before the first step, say what the graph still lacks this often


def _force_exit(bound):
    print(f"the node did not leave within {bound:.0f} s of the run's end (its results were already written); "
          "exiting", file=sys.stderr, flush=True)
    os._exit(0)


# The numbers of a trial summary on the typed topic trial_stats (std_msgs/Float64MultiArray,
# the labels in layout.dim[0].label), for plotting tools.
TRIAL_STATS = ("trial", "steps", "success", "check_trial", "total_steps")


def trial_stats_msg(summary):
    """trial_stats: a trial summary's numbers, named in the layout (robot_sim, cartpole_sim and the
    base bridge publish the same)."""
    m = Float64MultiArray(data=[float(summary.get(k, 0)) for k in TRIAL_STATS])
    m.layout.dim = [MultiArrayDimension(label=",".join(TRIAL_STATS), size=len(TRIAL_STATS), stride=len(TRIAL_STATS))]
    return m


def graph_ready(node):
    """The graph is connected: every learner listens, its output has a publisher and the mixer's
    subscriber, the mixer publishes commands, and the wait_subscribers outside subscribers of
    trial_summary are matched (else step 0's outputs could go unheard and the first command come
    only with a re-send). `node`: a simulator node or the base bridge (obs_pub, n_learners,
    outputs, trial_pub, wait_subscribers)."""
    return (node.obs_pub.get_subscription_count() >= node.n_learners
            and node.count_publishers(node.resolve_topic_name("command")) >= 1
            and all(node.count_publishers(t) >= 1 and node.count_subscribers(t) >= 1 for t in node.outputs)
            and node.trial_pub.get_subscription_count() >= node.wait_subscribers)


class SimNode(SchemaNode):
    """A task's simulator node. A subclass sets `section` (its parameter section, also the node's
    name) and `task` (its registry name), and defines the hooks at the end of this class."""
    section = None
    task = None
    trace_all_trials = False  # the trace file keeps every trial (else the last)
    HOOKS = ("make_state_publishers", "publish_state", "trace_row", "applied")

    def __init_subclass__(cls, **kw):
        """A task's node (one that names its task) that lacks a hook is refused where it is
        defined, not at its first step."""
        super().__init_subclass__(**kw)
        missing = [h for h in SimNode.HOOKS if getattr(cls, h) is getattr(SimNode, h)]
        if cls.task is not None and missing:
            raise TypeError(f"{cls.__name__} (task {cls.task!r}) must define {', '.join(missing)} "
                            "(nodes/sim_node.py, SimNode's hooks)")

    def __init__(self, args):
        super().__init__(self.section, args)
        if self.cfg["mixer"]["task"] != self.task:
            from .parameters import ParamError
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
        self.outputs = [self.resolve_topic_name(t) for t, on in (("o_ico", self.cfg["mixer"]["use_ico"]),
                                                                  ("o_rl", self.cfg["mixer"]["use_rl"])) if on]
        self.clock_pub = topics.publisher(self, "/clock")
        self.obs_pub = topics.publisher(self, "observation")
        self.state_pubs = self.make_state_publishers()
        self.trial_pub = topics.publisher(self, "trial_summary")
        self.stats_pub = topics.publisher(self, "trial_stats")
        self.run_pub = topics.publisher(self, "run_summary")
        self.cmd_layout = layout(COMMAND)
        topics.subscription(self, "command", self.on_command, raw=True)
        self.pending = None  # stamp of the observation awaiting its command
        self.sent_at = 0.0
        self.started = False
        self.paused = False
        self.held = None     # a command that arrived while paused
        self.command = 0.0
        self.free = c["mode"] == "free"
        self.wait_subscribers = c["wait_subscribers"]
        self.create_service(SetBool, "~/pause", self.on_pause)
        self.create_service(Trigger, "~/resume", self.on_resume)
        self.create_service(Trigger, "~/reset_run", self.on_reset_run)
        self.waiting_since, self.notes = time.monotonic(), 0
        self.create_timer(0.02, self.on_timer, clock=self._wall_clock())
        if self.free:
            self.create_timer(c["dt"] / c["real_time_factor"], self.on_free_tick, clock=self._wall_clock())

    def make_sim(self):
        """The task's simulator role, found through the registry."""
        return tasks.get(self.task).make_sim(self.cfg)

    def _wall_clock(self):
        from rclpy.clock import Clock as RClock
        from rclpy.clock import ClockType
        return RClock(clock_type=ClockType.STEADY_TIME)

    def stamp(self):
        ns = self.tick * self.dt_ns
        return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    def retune(self):
        c = self.cfg[self.section]
        self.clock_every, self.state_every = c["clock_every"], c["state_every"]

    def ready(self):
        return graph_ready(self)

    def say_waiting(self):
        """What the first step waits for, every WAIT_NOTE_S: a graph that never starts says why,
        and names the node of every endpoint it counted (a foreign one shows up by its name)."""
        now = time.monotonic()
        if now - self.waiting_since < WAIT_NOTE_S * (self.notes + 1):
            return
        self.notes += 1
        m = self.cfg["mixer"]
        obs, cmd = self.resolve_topic_name("observation"), self.resolve_topic_name("command")
        self.get_logger().warning(
            f"waiting {now - self.waiting_since:.0f} s for the graph: observation has "
            f"{self.obs_pub.get_subscription_count()} of {self.n_learners} learners subscribed (use_ico "
            f"{str(m['use_ico']).lower()}, use_rl {str(m['use_rl']).lower()}), command "
            f"{self.count_publishers(cmd)} of 1 publisher (the mixer), the learners' "
            f"outputs {[self.count_publishers(t) for t in self.outputs]} publishers, trial_summary "
            f"{self.trial_pub.get_subscription_count()} of {self.wait_subscribers} outside subscribers; "
            f"nodes seen: observation's subscribers {self._nodes_of(obs, False)}, command's publishers "
            f"{self._nodes_of(cmd, True)}"
            + "".join(f", {t}'s publishers {self._nodes_of(t, True)}" for t in self.outputs))

    def _nodes_of(self, topic, publishers):
        """The full names of the nodes with an endpoint on `topic`, sorted, in brackets."""
        infos = (self.get_publishers_info_by_topic if publishers else self.get_subscriptions_info_by_topic)(topic)
        names = sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in infos)
        return "[" + ", ".join(names) + "]"

    # -- services ----------------------------------------------------------------------------
    def on_pause(self, req, resp):
        if req.data:
            self.paused = True
            resp.message = f"paused at step {self.sim.total} (trial {self.sim.trial})" + (
                "; holding its command" if self.held is not None else "")
        else:
            self._resume()
            resp.message = f"running from step {self.sim.total}"
        resp.success = True
        self.get_logger().info(resp.message)
        return resp

    def on_resume(self, _req, resp):
        self._resume()
        resp.success, resp.message = True, f"running from step {self.sim.total}"
        self.get_logger().info(resp.message)
        return resp

    def _resume(self):
        self.paused = False
        if self.held is not None:
            value, self.held = self.held, None
            self.apply(value)

    def on_reset_run(self, _req, resp):
        """The simulator's run starts again from trial 0 (the learners keep their weights)."""
        self.sim = self.make_sim()
        self.held = None
        self.tick += 1  # stamps keep increasing, so no learner takes the new run for a re-send
        resp.success, resp.message = True, "run reset to trial 0"
        self.get_logger().info(resp.message)
        if self.started:
            self.advance()
        return resp

    def publish_step(self):
        key = self.tick * self.dt_ns
        obs = self.sim.observation()
        # The observation first: the learners start on it while the rest is published.
        self.obs_pub.publish(observation_bytes(key, obs))
        clock = self.tick % self.clock_every == 0 or obs.last
        # The plant's state only to a subscriber: nobody is lost nothing, and building and sending
        # it would take a core from the learners (two cores, four processes).
        state = (self.tick % self.state_every == 0 or obs.last) and self.state_subscribed()
        if clock:
            self.clock_pub.publish(Clock(clock=self.stamp()))
        if state:
            self.publish_state(key)
        if self.trace_file:
            if obs.first and not self.trace_all_trials:
                self.trace = []
            self.trace.append(self.trace_row())
        self.pending = None if obs.last else key
        self.sent_at = time.monotonic()
        return obs

    def state_subscribed(self):
        """Whether any state topic has a subscriber (make_state_publishers returns the state's
        publishers; a task's that returns None publishes its state regardless)."""
        return self.state_pubs is None or any(p.get_subscription_count() for p in self.state_pubs)

    def advance(self):
        """Publish observations until one needs a command (a trial's last needs none)."""
        while True:
            obs = self.publish_step()
            if not obs.last:
                return
            if self.sim.done:
                self.end_run()
                return
            self.sim.next_trial()
            self.tick += 1

    def end_run(self):
        """The run's end: the trace and the run summary written and published, and with
        shutdown_on_done the node's exit scheduled, guarded by watchdogs."""
        from ..io import atomic_json, atomic_save
        c = self.cfg[self.section]
        if self.trace_file:
            atomic_save(self.trace_file, trace=np.array(self.trace))
        summary = self.sim.run_summary()
        if c["run_summary_file"]:
            atomic_json(c["run_summary_file"], summary)
        self.run_pub.publish(json_msg(summary))
        self.get_logger().info(f"run ended: {summary}")
        if c["shutdown_on_done"]:
            # Linger so that late subscribers still get the kept trial and run summaries.
            self.create_timer(c["shutdown_delay"], self.leave, clock=self._wall_clock())
            # Everything is written by now: should the middleware's teardown hang, leave anyway.
            bound = c["shutdown_delay"] + LEAVE_ACK_S + 15.0
            watchdog = threading.Timer(bound, _force_exit, args=(bound,))
            watchdog.daemon = True
            watchdog.start()
            # And should the hang hold the GIL (no Python thread runs), a C thread: the stacks,
            # then status 1.
            faulthandler.dump_traceback_later(bound + 10.0, exit=True)

    def leave(self):
        """Exit once every matched subscriber has acknowledged the kept summaries (bounded)."""
        wait_acked((self.trial_pub, self.stats_pub, self.run_pub), LEAVE_ACK_S)
        self.request_exit()

    def on_command(self, raw):
        try:
            key, _, values = read_labelled(raw, self.cmd_layout)
        except ValueError as exc:
            self.get_logger().warning(f"malformed command ignored: {exc}", throttle_duration_sec=5.0)
            return
        if len(values) != 1:
            self.get_logger().warning(f"command with {len(values)} values (expected 1) ignored",
                                      throttle_duration_sec=5.0)
            return
        value = float(values[0])
        if self.free:
            self.command = value
            return
        if self.pending is None or key != self.pending:
            # A re-sent command (its step is done) is expected; a stamp never sent is foreign.
            if self.pending is not None and key > self.pending:
                sec, ns = divmod(key, 1_000_000_000)
                self.get_logger().warning(f"command stamped {sec}.{ns:09d} does not match the awaited step: ignored",
                                          throttle_duration_sec=5.0)
            return
        self.command = value
        if self.paused:
            self.held = value
            return
        self.apply(value)

    def on_free_tick(self):
        """Free-running: step with the latest command, whatever its stamp."""
        if self.started and not self.sim.done and not self.paused:
            self.apply(self.command)

    def apply(self, value):
        if self.trace:
            self.trace[-1][-1] = self.applied(value)  # the input applied from the recorded state
        summary = self.sim.step(value)
        if summary is not None:
            self.publish_trial(summary)
            if summary.get("reason", summary.get("end")) == "invalid command":
                self.get_logger().warning(f"trial {summary['trial']}: invalid command {value!r} refused "
                                          "(the trial ends as failed)")
        self.tick += 1
        self.advance()

    def publish_trial(self, summary):
        self.trial_pub.publish(json_msg(summary))
        self.stats_pub.publish(trial_stats_msg(summary))
        self.get_logger().info(f"trial {summary['trial']}: {summary['steps']} steps, "
                               f"{summary.get('reason', summary.get('end'))}"
                               + (" (check trial)" if summary.get("check_trial") else ""))

    def on_timer(self):
        if not self.started:
            if self.ready():
                self.started = True
                self.advance()
            else:
                self.say_waiting()
            return
        if self.count_publishers(self.resolve_topic_name("command")) > 1:
            self.get_logger().warning("the command topic has more than one publisher: steps may be driven by a "
                                      "foreign node", throttle_duration_sec=10.0)
        if self.free or self.paused:
            return
        timeout = self.cfg[self.section]["command_timeout"]
        if self.pending is not None and time.monotonic() - self.sent_at > timeout:
            self.get_logger().warning(f"no command for step {self.sim.total} after {timeout} s: re-sending",
                                      throttle_duration_sec=10.0)
            self.tick_resend()

    def tick_resend(self):
        self.obs_pub.publish(observation_bytes(self.tick * self.dt_ns, self.sim.observation()))
        self.sent_at = time.monotonic()

    # -- what a task's simulator node supplies -----------------------------------------------
    def make_state_publishers(self):
        """Make the plant's state publishers (joint_states, odom, ...), once, in __init__ (self.sim
        exists by then). Returns them as a list, so that publish_state runs only while one has a
        subscriber, or None: publish_state then runs regardless."""
        raise NotImplementedError(f"{type(self).__name__} must define make_state_publishers")

    def publish_state(self, key):
        """Publish the plant's state messages, stamped `key` (ns since the run's start); every
        state_every steps and at a trial's last step. self.command is the latest command."""
        raise NotImplementedError(f"{type(self).__name__} must define publish_state")

    def trace_row(self):
        """The trace file's row of the current step (with trace_file set): a list of floats whose
        last entry is a placeholder for the input applied from this state (`applied` fills it)."""
        raise NotImplementedError(f"{type(self).__name__} must define trace_row")

    def applied(self, value):
        """The plant input that the command `value` gives from the current state (the cart-pole's
        force; the robot's command itself), for the trace's last column."""
        raise NotImplementedError(f"{type(self).__name__} must define applied")
