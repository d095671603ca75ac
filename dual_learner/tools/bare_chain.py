"""A bare rclpy chain of the graph's shape, the baseline of scripts/bench_graph.py: a source
publishes a stamped message, two echo processes answer it, a joiner publishes back once it holds
both answers, and the source sends the next one. No learning; the same message types, QoS and
contents as the cart-pole graph's per-step messages (an observation of 16 labelled numbers, the
outputs `o_ico`/`o_rl` with `active`, the command `o_com`), or with --shape one a single labelled
number in each (the chain of the first measurements)."""
import sys
import time

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from ..nodes.messages import observation_names, stamp_key
from ..nodes.runtime import make_executor
from ..nodes.topics import STEP_QOS

SHAPE = {"graph": (observation_names(4, 1), ("active",)), "one": (["x_1"], ())}


class Source(Node):
    def __init__(self, seconds, shape):
        super().__init__("bare_source")
        self.pub = self.create_publisher(JointState, "observation", STEP_QOS)
        self.create_subscription(JointState, "command", self.on_back, STEP_QOS)
        self.n = 0
        self.done = False
        self.spun = True
        self.seconds = seconds
        self.t0 = None
        self.names = SHAPE[shape][0]
        self.create_timer(0.02, self.kick)

    def kick(self):
        if self.t0 is None and self.pub.get_subscription_count() >= 2 and self.count_publishers(
                self.resolve_topic_name("command")) >= 1:
            self.t0 = time.monotonic()
            self.send()
        elif self.t0 is not None and self.n == 0 and time.monotonic() - self.t0 > 0.5:
            # The first message can precede the far side's match: send it again, restart the clock.
            self.t0 = time.monotonic()
            self.send()

    def send(self):
        m = JointState(name=self.names, position=[float(self.n)] * len(self.names))
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(self.n * 10_000_000, 1_000_000_000)
        self.pub.publish(m)

    def on_back(self, msg):
        if stamp_key(msg.header.stamp) != self.n * 10_000_000:
            return  # an answer to a re-sent first message
        self.n += 1
        if time.monotonic() - self.t0 >= self.seconds:
            print(f"bare chain: {self.n} round trips in {time.monotonic() - self.t0:.2f} s", flush=True)
            self.done = True  # the EventsExecutor's loop below reads it
            if self.spun:
                raise SystemExit(0)  # ends rclpy.spin
        self.send()


class Echo(Node):
    def __init__(self, name, out, shape):
        super().__init__(name)
        self.pub = self.create_publisher(JointState, out, STEP_QOS)
        names = [out, *SHAPE[shape][1]]
        self.create_subscription(JointState, "observation", lambda m: self.pub.publish(
            JointState(header=m.header, name=names, position=[m.position[0]] + [1.0] * (len(names) - 1))), STEP_QOS)


class Join(Node):
    def __init__(self):
        super().__init__("bare_join")
        self.pub = self.create_publisher(JointState, "command", STEP_QOS)
        self.held = {}
        for t in ("o_ico", "o_rl"):
            self.create_subscription(JointState, t, lambda m, t=t: self.on(t, m), STEP_QOS)

    def on(self, topic, m):
        k = stamp_key(m.header.stamp)
        slot = self.held.setdefault(k, {})
        slot[topic] = m.position[0]  # (the first entry: the output, as the mixer reads it)
        if len(slot) == 2:
            self.pub.publish(JointState(header=m.header, name=["o_com"], position=[sum(slot.values())]))
            del self.held[k]


def main(argv=None):
    """bare_chain ROLE [SECONDS] [--executor default|events] [--shape graph|one]: default is
    rclpy.spin's own executor, the chain a user would write; events is the graph nodes'
    EventsExecutor."""
    argv = list(sys.argv if argv is None else argv)
    opts = {"--executor": "default", "--shape": "graph"}
    for flag in opts:
        if flag in argv:
            i = argv.index(flag)
            opts[flag] = argv[i + 1]
            del argv[i:i + 2]
    kind, shape = opts["--executor"], opts["--shape"]
    role = argv[1]
    with rclpy.init(args=argv):
        node = {"source": lambda: Source(float(argv[2]), shape), "echo_a": lambda: Echo("bare_echo_a", "o_ico", shape),
                "echo_b": lambda: Echo("bare_echo_b", "o_rl", shape), "join": Join}[role]()
        try:
            if kind == "default":
                rclpy.spin(node)
            else:
                executor = make_executor(rclpy.get_default_context(), kind)
                executor.add_node(node)
                node.spun = False
                # (rclpy.spin with an EventsExecutor did not deliver messages here; a loop does.)
                while rclpy.ok() and not getattr(node, "done", False):
                    executor.spin_once(timeout_sec=0.1)
        except (KeyboardInterrupt, SystemExit, rclpy.executors.ExternalShutdownException):
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
