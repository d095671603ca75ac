"""What every node shares: parameters from the schema, message packing, QoS, the main()."""
import faulthandler
import json
import os
import signal
import sys
import threading
import time
from array import array

import numpy as np
import rclpy
import rclpy.executors
import yaml
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from .. import config as config_mod
from ..config import ConfigError
from . import EARLY_STOP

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

TOPIC_QOS = {"trial_summary": LOG_QOS, "ico_weights": LOG_QOS, "rl_weights": LOG_QOS, "mixer_weights": LOG_QOS,
             "run_summary": LATCHED_QOS}


def qos_for(topic):
    """The QoS a subscriber of one of the graph's topics needs to match its publisher."""
    return TOPIC_QOS.get(topic.rsplit("/", 1)[-1], STEP_QOS)


def deep_qos(qos):
    """The same QoS with a deep history, for recording subscribers: a reader whose process is
    busy must not lose a step (a reader's depth may exceed the writer's)."""
    from copy import copy
    q = copy(qos)
    q.depth = max(q.depth, 1000)
    return q


OBS_SCALARS = ("reward", "first", "terminal", "last", "check", "trial", "step")


class ParamError(Exception):
    pass


def params_files_from_args(args):
    """Every --params-file given after --ros-args, in order (ROS 2 applies them so; the last wins)."""
    return [args[i + 1] for i, a in enumerate(args[:-1]) if a == "--params-file"]


def cli_params(args, node):
    """The `-p name:=value` (or `--param`) overrides of the command line that reach `node`
    ({name: text}; `-p other_node:name:=value` reaches only other_node)."""
    out = {}
    for i, a in enumerate(args[:-1]):
        if a in ("-p", "--param") and ":=" in args[i + 1]:
            name, _, text = args[i + 1].partition(":=")
            target, _, name = name.rpartition(":")
            if target in ("", node):
                out[name] = text
    return out


def descriptor(p, section):
    live = p.name in config_mod.LIVE.get(section, ())
    text = p.description + (" [live: takes effect from the next step]" if live else " [read-only while the node runs]")
    d = ParameterDescriptor(name=p.name, description=text, read_only=not live)
    if p.choices:
        d.additional_constraints = "one of: " + ", ".join(p.choices)
    if p.kind == "float" and p.lo is not None and p.hi is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(p.lo), to_value=float(p.hi))]
    elif p.kind == "int" and p.lo is not None and p.hi is not None:
        d.integer_range = [IntegerRange(from_value=int(p.lo), to_value=int(p.hi))]
    return d


def _as_schema_type(p, value):
    """ROS reads `-p mu:=1` and `param set mu 1` as integers: a float parameter takes them."""
    if p.kind == "float" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if p.kind == "float_array" and isinstance(value, (list, tuple)):
        return [float(v) if isinstance(v, int) and not isinstance(v, bool) else v for v in value]
    if p.kind.endswith("_array") and value is not None and not isinstance(value, str):
        return list(value)
    return value


_ROS_TYPES = {"float": Parameter.Type.DOUBLE, "int": Parameter.Type.INTEGER, "bool": Parameter.Type.BOOL,
              "str": Parameter.Type.STRING, "float_array": Parameter.Type.DOUBLE_ARRAY,
              "int_array": Parameter.Type.INTEGER_ARRAY}


def load_node_config(args, section, namespace, name):
    """The experiment as the node `name` of `section` in `namespace` reads it: its --params-file
    files (rcl's order and node-name matching, config.from_dict) and, last, its `-p` overrides,
    which win. A graph-wide parameter (config.SHARED, e.g. use_rl) given with -p is the whole
    graph's as this node sees it: the other nodes need the same -p (docs/INTERFACE.md)."""
    paths = params_files_from_args(args)
    node = (section, name)
    cfg = config_mod.load(paths, namespace, node) if paths else config_mod.defaults()
    where = " + ".join(paths) or "<defaults>"
    schema = config_mod.params_of(section)
    overrides = {}
    for key, text in cli_params(args, name).items():
        origin = f"command line -p {key}:={text}"
        if key == "use_sim_time":
            continue
        if key not in schema:
            raise ConfigError(f"{origin}: unknown parameter of {section}")
        p = schema[key]
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            value = text
        value = config_mod.check_value(p, _as_schema_type(p, value), origin)
        overrides[f"{config_mod.WILDCARD if key in config_mod.SHARED else section}.{key}"] = value
    try:
        return cfg.with_overrides(overrides)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def ros_names(args):
    """(namespace, node name) that the command line's `-r __ns:=` and `-r __node:=` give (None
    where it gives none), read before rclpy is initialised."""
    ns = name = None
    for i, a in enumerate(args[:-1]):
        if a in ("-r", "--remap"):
            rule = args[i + 1].rpartition(":__")  # a node-targeted rule `node:__ns:=/x` reads the same
            target = "__" + rule[2] if rule[1] else args[i + 1]
            if target.startswith("__ns:="):
                ns = target[len("__ns:="):]
            elif target.startswith("__node:=") or target.startswith("__name:="):
                name = target.partition(":=")[2]
    return ns, name


class SchemaNode(Node):
    """A node whose parameters are the schema's section `section`; the whole experiment file
    (all sections) is read too, since a learner needs e.g. the simulator's dt. Every parameter is
    declared with its value; the live ones (config.LIVE) take effect from the next step when set,
    the others are read-only."""

    section = None

    def __init__(self, name, args, context=None):
        super().__init__(name, context=context, automatically_declare_parameters_from_overrides=False)
        try:
            cfg = load_node_config(args, self.section, self.get_namespace(), self.get_name())
        except ConfigError as exc:
            raise ParamError(str(exc)) from None
        schema = config_mod.params_of(self.section)
        for p in schema.values():
            if p.name != "use_sim_time":
                # Typed, then given the checked value: an empty list has no ROS type of its own, and
                # a parameter without a value would empty `ros2 param dump` of the whole node.
                ptype = _ROS_TYPES[p.kind]
                self.declare_parameter(p.name, ptype, descriptor(p, self.section), ignore_override=True)
                self._parameters[p.name] = Parameter(p.name, ptype, cfg[self.section][p.name])
        self.cfg = cfg
        self.add_pre_set_parameters_callback(self._coerce)
        self.add_on_set_parameters_callback(self._validate)
        self.add_post_set_parameters_callback(self._apply)

    def follow_run_end(self):
        """With the simulator's shutdown_on_done, leave when the run summary comes: the whole graph
        shuts down with its run. The delay lets the node finish the run's last step and lets late
        subscribers get what it keeps."""
        sim = self.cfg[config_mod.sim_section(self.cfg)]
        if not sim["shutdown_on_done"]:
            return
        delay = sim["shutdown_delay"]

        def leave(_msg):
            from rclpy.clock import Clock as RClock
            from rclpy.clock import ClockType
            # (a callback with a parameter would be handed rclpy's TimerInfo)
            self.create_timer(delay, lambda: self.request_exit(), clock=RClock(clock_type=ClockType.STEADY_TIME))
        self.create_subscription(String, "run_summary", leave, LATCHED_QOS)

    def _coerce(self, params):
        schema = config_mod.params_of(self.section)
        out = []
        for prm in params:
            p = schema.get(prm.name)
            if p is not None and p.kind == "float" and prm.type_ == Parameter.Type.INTEGER:
                prm = Parameter(prm.name, Parameter.Type.DOUBLE, float(prm.value))
            out.append(prm)
        return out

    def _changes(self, params):
        return {f"{self.section}.{prm.name}": _as_schema_type(config_mod.params_of(self.section)[prm.name], prm.value)
                for prm in params if prm.name != "use_sim_time"}

    def _validate(self, params):
        schema = config_mod.params_of(self.section)
        for prm in params:
            if prm.name == "use_sim_time":
                continue
            p = schema.get(prm.name)
            if p is None:
                return SetParametersResult(successful=False, reason=f"{prm.name}: unknown parameter")
            try:
                config_mod.check_value(p, _as_schema_type(p, prm.value), f"{self.section}.{prm.name}")
            except ConfigError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        try:
            self.cfg.with_overrides(self._changes(params))
        except ConfigError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply(self, params):
        changes = self._changes(params)
        if changes:
            self.cfg = self.cfg.with_overrides(changes)
            self.retune()
            self.get_logger().info("set " + ", ".join(f"{k.rpartition('.')[2]} = {v}" for k, v in changes.items()))

    def retune(self):
        """A live parameter changed (self.cfg holds it): take it from the next step on."""

    def request_exit(self, code=0):
        """Leave after this callback: run_node's loop ends (an exception out of a callback would
        be logged as a fault by the EventsExecutor)."""
        self.leave_with = code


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
    from ..roles import Observation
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


EXECUTORS = ("events", "single")


def make_executor(ctx, kind=None):
    """The executor a node spins: rclpy's EventsExecutor by default (its wait and dispatch run in
    C++; the lockstep graph's rate is set by per-message overhead, and this one carries the graph
    past a bare chain on the default executor), or the SingleThreadedExecutor with
    DUAL_LEARNER_EXECUTOR=single (or where rclpy has no EventsExecutor)."""
    kind = kind or os.environ.get("DUAL_LEARNER_EXECUTOR", "events")
    if kind not in EXECUTORS:
        raise ParamError(f"DUAL_LEARNER_EXECUTOR={kind!r}: expected one of {', '.join(EXECUTORS)}")
    if kind == "events":
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:
            kind = "single"
        else:
            return EventsExecutor(context=ctx)
    return rclpy.executors.SingleThreadedExecutor(context=ctx)


def run_node(factory, args=None):
    """main() of every executable: a one-line reason and exit status 2 on bad parameters; SIGINT
    and SIGTERM only ask the spin loop to stop (the context is never shut down under a running
    callback), then the node's save hook runs and the process exits 0."""
    args = sys.argv if args is None else args
    prog = os.path.basename(args[0])
    stop = []

    def ask_stop(*_):
        if not stop:
            # The last resort, a C thread that needs no GIL: should the main thread hang in C++
            # while holding it (so that the watchdog thread below cannot run either), dump every
            # thread's stack and leave, with status 1.
            faulthandler.dump_traceback_later(LEAVE_BOUND_S + 10.0, exit=True)
        stop.append(True)
    signal.signal(signal.SIGINT, ask_stop)
    signal.signal(signal.SIGTERM, ask_stop)
    if EARLY_STOP:
        return 0
    section = getattr(factory, "section", None)
    if section:
        # The files are read before rcl reads them: a missing or broken one is one line (rcl's
        # own refusal is an RCLError traceback).
        ns, name = ros_names(args)
        try:
            load_node_config(args, section, ns or "/", name or section)
        except ConfigError as exc:
            print(f"{prog}: error: {exc}", file=sys.stderr, flush=True)
            return 2
    try:
        init = rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rcl refused the ROS arguments (RCLError)
        reason = " ".join(str(exc).split())
        print(f"{prog}: error: the ROS arguments were refused: {reason}", file=sys.stderr, flush=True)
        return 2
    with init:
        ctx = rclpy.get_default_context()
        try:
            executor = make_executor(ctx)
            node = factory(args)
        except ParamError as exc:
            print(f"{prog}: error: {exc}", file=sys.stderr, flush=True)
            return 2
        executor.add_node(node)
        save = _once(getattr(node, "on_shutdown", lambda: None))
        _arm_watchdog(save)
        try:
            while not stop and ctx.ok() and getattr(node, "leave_with", None) is None:
                executor.spin_once(timeout_sec=0.1)
        except SystemExit as exc:
            node.leave_with = exc.code or 0
        except rclpy.executors.ExternalShutdownException:
            pass
        finally:
            save()
            if stop:
                leave_now()
            teardown(executor, node)
    return getattr(node, "leave_with", None) or 0


def leave_now():
    """After a signal, with everything written: exit without tearing the middleware down.
    The EventsExecutor hands the middleware a listener callback per subscription; unregistering
    or destroying those while messages still arrive (a signal comes mid-run, the other nodes
    still publish) runs into rmw_fastrtps' unsynchronised listener teardown: a lock-order
    inversion between its on_new_message mutex and Fast DDS's reader lock (a hang in C++ that
    holds the GIL, seen here in 1 of 20 SIGINT cases under load; rmw_fastrtps#646 and #890), or
    a callback into a freed subscription (a SIGSEGV in destroy_node). The process's exit frees
    everything at once; the other nodes see this one's endpoints go with its lease."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def teardown(executor, node):
    """At the run's end (no message in flight): the executor first, then the node (the context goes
    after, with rclpy.init's block). The EventsExecutor's remove_node only schedules the removal
    of the node's callbacks for its next spin: destroying the node before its shutdown() would
    free what the middleware's listeners still point to. shutdown() stops the queue, waits for a
    running callback, and unregisters every callback and timer before it returns."""
    executor.shutdown()
    node.destroy_node()


def _once(fn):
    """fn, run at most once whichever thread calls first."""
    lock, done = threading.Lock(), []

    def run():
        with lock:
            if not done:
                done.append(True)
                fn()
    return run


LEAVE_BOUND_S = 10.0  # after SIGINT/SIGTERM, the longest a node may take to leave


def _arm_watchdog(save):
    """A node leaves within LEAVE_BOUND_S of SIGINT or SIGTERM even if the middleware's wait or
    teardown hangs: a thread, woken by the signal itself (Python's wakeup fd is written by the C
    handler, while the main thread may be blocked in C++), waits out the bound, runs the save
    hook if the main thread has not, prints where the main thread is, and exits 0."""
    r, w = os.pipe()
    os.set_blocking(w, False)
    signal.set_wakeup_fd(w)

    def watch():
        os.read(r, 1)
        time.sleep(LEAVE_BOUND_S)
        save()
        print(f"{os.path.basename(sys.argv[0])}: did not leave within {LEAVE_BOUND_S:.0f} s of the signal; "
              "leaving now. Where it was:", file=sys.stderr, flush=True)
        faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
        os._exit(0)
    threading.Thread(target=watch, daemon=True, name="leave-watchdog").start()
