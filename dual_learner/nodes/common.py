"""What every node shares: parameters from the schema, message packing, QoS, the main()."""
import json
from array import array
import os
import signal
import sys

import numpy as np
import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from .. import config as config_mod
from ..config import ConfigError

# Per-step topics: reliable, so lockstep never loses a step; a few messages of depth cover the
# one or two in flight (re-sends included).
STEP_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)
# Trial summaries and weights (one message a trial): kept for late subscribers, up to the trial
# limit's order of magnitude, so a subscriber that joins late still gets the whole run.
LOG_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1000,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Run summary: the last one stays available to late subscribers.
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)

TOPIC_QOS = {"trial_summary": LOG_QOS, "ico_weights": LOG_QOS, "rl_weights": LOG_QOS,
             "run_summary": LATCHED_QOS}


def qos_for(topic):
    """The QoS a subscriber of one of the graph's topics needs to match its publisher."""
    return TOPIC_QOS.get(topic.rsplit("/", 1)[-1], STEP_QOS)


OBS_SCALARS = ("reward", "first", "terminal", "last", "check", "trial", "step")


class ParamError(Exception):
    pass


def params_file_from_args(args):
    """The --params-file given after --ros-args, if any."""
    for i, a in enumerate(args[:-1]):
        if a == "--params-file":
            return args[i + 1]
    return None


def descriptor(p):
    d = ParameterDescriptor(name=p.name, description=p.description)
    if p.choices:
        d.additional_constraints = "one of: " + ", ".join(p.choices)
    if p.kind == "float" and p.lo is not None and p.hi is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(p.lo), to_value=float(p.hi))]
    elif p.kind == "int" and p.lo is not None and p.hi is not None:
        d.integer_range = [IntegerRange(from_value=int(p.lo), to_value=int(p.hi))]
    return d


class SchemaNode(Node):
    """A node whose parameters are the schema's section `section`; the whole experiment file
    (all sections) is read too, since a learner needs e.g. the simulator's dt."""

    section = None

    def __init__(self, name, args, context=None):
        super().__init__(name, context=context, automatically_declare_parameters_from_overrides=False)
        path = params_file_from_args(args)
        try:
            cfg = config_mod.load(path) if path else config_mod.defaults()
        except ConfigError as exc:
            raise ParamError(str(exc)) from None
        where = path or "<defaults>"
        schema = config_mod.params_of(self.section)
        overrides = dict(getattr(self, "_parameter_overrides", {}))
        unknown = sorted(set(overrides) - set(schema) - {"use_sim_time"})
        if unknown:
            raise ParamError(f"{where}: {self.section}.{unknown[0]}: unknown parameter")
        values = {}
        for p in schema.values():
            if p.name == "use_sim_time":
                values[p.name] = self.get_parameter("use_sim_time").value
                continue
            default = cfg[self.section][p.name]
            if p.kind.endswith("_array") and not default:
                # An empty list has no ROS type; declare the type explicitly.
                from rclpy.parameter import Parameter
                ptype = Parameter.Type.DOUBLE_ARRAY if p.kind == "float_array" else Parameter.Type.INTEGER_ARRAY
                self.declare_parameter(p.name, ptype, descriptor(p))
                try:
                    val = self.get_parameter(p.name).value
                except rclpy.exceptions.ParameterUninitializedException:
                    val = None
                val = [] if val is None else list(val)
            else:
                if p.kind == "float_array":
                    default = [float(x) for x in default]
                self.declare_parameter(p.name, default, descriptor(p))
                val = self.get_parameter(p.name).value
            if p.kind.endswith("_array"):
                val = list(val)
            try:
                values[p.name] = config_mod.check_value(p, val, f"{where}: {self.section}.{p.name}")
            except ConfigError as exc:
                raise ParamError(str(exc)) from None
        try:
            cfg = cfg.with_overrides({f"{self.section}.{k}": v for k, v in values.items()
                                      if k not in config_mod.SHARED or v != cfg[self.section][k]})
        except ConfigError as exc:
            raise ParamError(f"{where}: {exc}") from None
        self.cfg = cfg
        self.add_on_set_parameters_callback(self._validate)

    def follow_run_end(self):
        """With the simulator's shutdown_on_done, leave when the run summary comes: the whole graph
        shuts down with its run. The delay lets the node finish the run's last step and lets late
        subscribers get what it keeps."""
        sim = self.cfg[config_mod.sim_section(self.cfg)]
        if not sim["shutdown_on_done"]:
            return
        delay = sim["shutdown_delay"]

        def leave(_msg):
            from rclpy.clock import Clock as RClock, ClockType
            self.create_timer(delay, _exit, clock=RClock(clock_type=ClockType.STEADY_TIME))
        self.create_subscription(String, "run_summary", leave, LATCHED_QOS)

    def _validate(self, params):
        schema = config_mod.params_of(self.section)
        for prm in params:
            if prm.name == "use_sim_time":
                continue
            p = schema.get(prm.name)
            if p is None:
                return SetParametersResult(successful=False, reason=f"{prm.name}: unknown parameter")
            try:
                config_mod.check_value(p, list(prm.value) if p.kind.endswith("_array") else prm.value,
                                       f"{self.section}.{prm.name}")
            except ConfigError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)


def _exit():
    raise SystemExit(0)


def labelled(stamp, names, values):
    m = JointState()
    m.header.stamp = stamp
    m.name = list(names)
    m.position = array("d", [float(v) for v in values])
    return m


def stamp_key(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def observation_names(n_inputs, n_reflexes):
    return ([f"x_{k + 1}" for k in range(n_inputs)] + [f"z_{k + 1}" for k in range(n_inputs)]
            + [f"reflex_{r + 1}" for r in range(n_reflexes)] + list(OBS_SCALARS))


_LAYOUTS = {}


def parse_observation(msg, n_inputs):
    """An Observation from the labelled JointState, or ValueError naming what is wrong."""
    from ..stepper import Observation
    names = msg.name
    if len(names) != len(msg.position):
        raise ValueError(f"{len(names)} names but {len(msg.position)} values")
    n_ref = len(names) - 2 * n_inputs - len(OBS_SCALARS)
    layout = _LAYOUTS.get((n_inputs, n_ref))
    if layout is None and n_ref >= 1:
        layout = _LAYOUTS.setdefault((n_inputs, n_ref), observation_names(n_inputs, n_ref))
    if layout is None or names != layout:
        raise ValueError(f"expected the entries {', '.join(observation_names(n_inputs, max(1, n_ref)))}; "
                         f"got {len(names)} entries")
    p = np.asarray(msg.position, dtype=float)
    k = 2 * n_inputs + n_ref
    reward, first, terminal, last, check, trial, step = p[k:].tolist()
    return Observation(p[:n_inputs].copy(), p[n_inputs:2 * n_inputs].copy(), p[2 * n_inputs:k].copy(), reward,
                       bool(first), bool(terminal), bool(last), bool(check), int(trial), int(step))


def observation_msg(stamp, obs):
    n, r = len(obs.raw), len(obs.reflex)
    names = _LAYOUTS.get((n, r)) or _LAYOUTS.setdefault((n, r), observation_names(n, r))
    m = JointState()
    m.header.stamp = stamp
    m.name = names
    m.position = array("d", np.concatenate([obs.raw, obs.scaled, obs.reflex, [
        obs.reward, obs.first, obs.terminal, obs.last, obs.check, obs.trial, obs.step]]).tobytes())
    return m


def json_msg(obj):
    return String(data=json.dumps(obj, sort_keys=True))


def load_npz(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def run_node(factory, args=None):
    """main() of every executable: clean exit on SIGINT/SIGTERM (with the node's save hook),
    a one-line reason and exit status 2 on bad parameters."""
    args = sys.argv if args is None else args
    signal.signal(signal.SIGTERM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt()))
    with rclpy.init(args=args):
        try:
            node = factory(args)
        except ParamError as exc:
            print(f"{os.path.basename(args[0])}: error: {exc}", file=sys.stderr, flush=True)
            return 2
        try:
            rclpy.spin(node)
        except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
            pass
        except SystemExit as exc:
            node.exit_code = exc.code or 0
        finally:
            if hasattr(node, "on_shutdown"):
                node.on_shutdown()
            node.destroy_node()
    return getattr(node, "exit_code", 0)

