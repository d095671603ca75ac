"""recorder: records a graph's topics into a rosbag2 bag (MCAP storage, with metadata.yaml) through
the `rosbags` library, so that `ros2 bag info`, `ros2 bag play`, Foxglove and rosbags can open a run
without `ros2 bag`. Parameters: topics (names, relative to the namespace; default: the graph's topics of
nodes/topics.py, the task read from the --params-file files), output (the bag's folder, which must
not exist yet), stop_on_run_end (leave with the run, after its run summary). Each topic is written with
the QoS profile its publisher offers (metadata.yaml's offered_qos_profiles, so that a replay keeps the
latched and transient-local topics so)."""
import os
import sys
import time

from rclpy.node import Node
from std_msgs.msg import String

from ..io import atomic_write_text
from .parameters import ParamError
from .runtime import run_node
from .topics import LATCHED_QOS, TYPES, deep_qos, default_topics, msg_class, qos_for

ROS_DISTRO = "kilted"  # the distribution of the rclpy wheels and of the typestore below


def offered_qos(qos):
    """rosbags' Qos of an rclpy QoSProfile, as rosbag2 writes a publisher's offered profile
    (infinite durations as rmw's 2147483647 s 4294967295 ns)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
    never = QosTime(2147483647, 4294967295)
    return Qos(QosHistory.KEEP_LAST if qos.history == HistoryPolicy.KEEP_LAST else QosHistory.KEEP_ALL, qos.depth,
               QosReliability.RELIABLE if qos.reliability == ReliabilityPolicy.RELIABLE else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
               else QosDurability.VOLATILE, never, never, QosLiveliness.AUTOMATIC, never, False)


READY_BOUND_S = 30.0  # the longest the recorder waits for the graph's publishers to match


class Recorder(Node):
    def __init__(self, args):
        super().__init__("recorder")
        from rcl_interfaces.msg import ParameterDescriptor
        from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

        from .. import config
        from ..config import ConfigError
        from .parameters import params_files_from_args
        try:
            paths = params_files_from_args(args)
            cfg = config.load(paths, self.get_namespace()) if paths else config.defaults()
        except ConfigError as exc:
            raise ParamError(str(exc)) from None
        for name, default, text in (("topics", default_topics(cfg), "topics to record, relative to the "
                                     "namespace (default: the task's topics of the graph)"),
                                    ("output", "", "the bag's folder (created; must not exist)"),
                                    ("stop_on_run_end", True, "leave after the run summary")):
            try:
                self.declare_parameter(name, default, ParameterDescriptor(description=text, read_only=True))
            except (InvalidParameterTypeException, InvalidParameterValueException) as exc:
                raise ParamError(f"recorder: {name}: {exc}") from None
        topics = list(self.get_parameter("topics").value)
        out = self.get_parameter("output").value
        if not out:
            raise ParamError("recorder: output: the bag's folder is needed (-p output:=DIR)")
        if os.path.exists(out):
            raise ParamError(f"recorder: output: {out} exists already (a bag is written into a new folder)")
        unknown = [t for t in topics if t not in TYPES]
        if unknown:
            raise ParamError(f"recorder: topics: {unknown[0]} is not a topic of the graph (known: {', '.join(TYPES)})")
        from rosbags.rosbag2 import StoragePlugin, Writer
        from rosbags.typesys import Stores, get_typestore
        store = get_typestore(Stores.ROS2_KILTED)
        self.writer = Writer(out, version=9, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.out = out
        self.count = 0
        self.subs, self.pending = {}, []
        for topic in topics:
            name = self.resolve_topic_name(topic)
            conn = self.writer.add_connection(name, TYPES[topic], typestore=store,
                                              offered_qos_profiles=[offered_qos(qos_for(topic))])
            sub = (msg_class(TYPES[topic]), topic, lambda raw, c=conn: self.on_message(c, raw), deep_qos(qos_for(topic)))
            if topic == "trial_summary":
                self.pending.append(sub)
            else:
                self.subs[name] = self.create_subscription(*sub, raw=True)
        if self.pending:
            # trial_summary last: a simulator with wait_subscribers starts once this subscriber is
            # matched, so it waits until every publisher of the graph so far is matched here, the
            # mixer's command among them (messages sent before a match would be lost).
            from rclpy.clock import Clock, ClockType
            self.ready_by = time.monotonic() + READY_BOUND_S
            self.ready_timer = self.create_timer(0.02, self.check_ready, clock=Clock(clock_type=ClockType.STEADY_TIME))
        if self.get_parameter("stop_on_run_end").value:
            self.create_subscription(String, "run_summary", self.on_run_end, LATCHED_QOS)
        self.get_logger().info(f"recording {len(topics)} topics into {out}")

    def check_ready(self):
        """Subscribe to trial_summary once every recorded topic's publishers are matched (and the
        command has one), or after READY_BOUND_S with a warning."""
        cmd = self.resolve_topic_name("command")
        ready = all(sub.get_publisher_count() >= self.count_publishers(name) for name, sub in self.subs.items())
        ready = ready and (cmd not in self.subs or self.subs[cmd].get_publisher_count() >= 1)
        late = time.monotonic() > self.ready_by
        if not (ready or late):
            return
        if late and not ready:
            self.get_logger().warning(f"not every publisher matched within {READY_BOUND_S:.0f} s; recording anyway")
        self.ready_timer.cancel()
        for sub in self.pending:
            self.create_subscription(*sub, raw=True)
        self.pending = []

    def on_message(self, conn, raw):
        self.writer.write(conn, time.time_ns(), raw)
        self.count += 1

    def on_run_end(self, _msg):
        from rclpy.clock import Clock, ClockType
        self.create_timer(2.0, self.leave, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def leave(self):
        self.leave_with = 0  # run_node's loop ends after this callback

    def on_shutdown(self):
        self.writer.close()  # writes metadata.yaml
        # rosbags names itself as the distribution; `ros2 bag` reads the ROS distribution here.
        meta = os.path.join(self.out, "metadata.yaml")
        with open(meta) as f:
            text = f.read()
        atomic_write_text(meta, text.replace("ros_distro: rosbags", f"ros_distro: {ROS_DISTRO}"))
        self.get_logger().info(f"{self.count} messages recorded")


def main(args=None):
    return run_node(Recorder, args)


if __name__ == "__main__":
    sys.exit(main())
