"""A node's parameters: the schema's section declared with the experiment file's values, the
command line's -p overrides, live changes checked against the schema."""
import yaml
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from .. import config as config_mod
from ..config import ConfigError
from . import topics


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
    schema = config_mod.node_params(section)
    overrides = {}
    for key, text in cli_params(args, name).items():
        origin = f"command line -p {key}:={text}"
        if key == "use_sim_time":
            continue
        if key not in schema:
            raise ConfigError(f"{origin}: unknown parameter of {section}")
        p, held = schema[key]
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            value = text
        value = config_mod.check_value(p, _as_schema_type(p, value), origin)
        overrides[f"{config_mod.WILDCARD if key in config_mod.SHARED else held}.{key}"] = value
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
        # its own section's parameters and those of the sections it joins (config.JOINED)
        self._params = config_mod.node_params(self.section)
        schema = [p for p, _ in self._params.values() if p.name != "use_sim_time"]
        # Typed, then given the checked value, then made read-only where it is: an empty list has no
        # ROS type of its own, a parameter without a value would empty `ros2 param dump` of the
        # whole node, and a read-only parameter cannot be set after its declaration.
        final = {}
        for p in schema:
            d = final[p.name] = descriptor(p, self._params[p.name][1])
            d.type = _ROS_TYPES[p.kind].value
            writable = ParameterDescriptor()
            writable.name, writable.description, writable.read_only = d.name, d.description, False
            self.declare_parameter(p.name, _ROS_TYPES[p.kind], writable, ignore_override=True)
        for res, p in zip(self.set_parameters([Parameter(p.name, _ROS_TYPES[p.kind], cfg[self._params[p.name][1]][p.name])
                                                for p in schema]), schema):
            if not res.successful:
                raise ParamError(f"{self.section}.{p.name}: {res.reason}")
        for p in schema:
            self.set_descriptor(p.name, final[p.name])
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
        topics.subscription(self, "run_summary", leave)

    def _coerce(self, params):
        out = []
        for prm in params:
            p = self._params.get(prm.name, (None,))[0]
            if p is not None and p.kind == "float" and prm.type_ == Parameter.Type.INTEGER:
                prm = Parameter(prm.name, Parameter.Type.DOUBLE, float(prm.value))
            out.append(prm)
        return out

    def _changes(self, params):
        return {f"{self._params[prm.name][1]}.{prm.name}": _as_schema_type(self._params[prm.name][0], prm.value)
                for prm in params if prm.name != "use_sim_time"}

    def _validate(self, params):
        for prm in params:
            if prm.name == "use_sim_time":
                continue
            p = self._params.get(prm.name, (None,))[0]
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
