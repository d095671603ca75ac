"""The body of the package's launch files (launch/*.launch.py): one task's graph, each node its own
process in one namespace, all reading one experiment file and, after it, an optional overlay (a
preset such as paper_range15.yaml that holds only what it changes). Needs the `launch` and `launch_ros`
packages of a ROS 2 installation (they are not on the Python package index); the harness
(dual_learner.tools.harness) starts the same graph without them, and `ARGUMENTS` / `NODE_PARAMETERS`
say as plain data what the launch files hand each node (a test builds the command lines from them
as launch_ros does)."""
import os

LEARNERS = ("ico_learner", "actor_critic", "mixer")
# Which launch argument switches a learner off (the mixer always runs).
SWITCHES = {"ico_learner": "use_ico", "actor_critic": "use_rl"}
# (name, default or None for the task's own, description) of the launch arguments.
ARGUMENTS = (
    ("params_file", None, "experiment file (ROS 2 parameter YAML)"),
    # Loading params_file a second time changes nothing: the default is no overlay.
    ("overlay_file", "params_file", "a file loaded after params_file whose values win (an overlay preset)"),
    ("namespace", None, "the graph's namespace"),
    ("use_ico", "true", "run the ICO learner"),
    ("use_rl", "true", "run the actor-critic learner"),
)
# Each node's `parameters`, in order: the two files (the overlay only when it is another file:
# files()), then a dict of the switches. launch_ros writes the dict to a temporary file under the
# node's fully qualified name; the switches are graph-wide parameters, which a node section gives
# for the whole graph (config.from_dict).
NODE_PARAMETERS = ("params_file", "overlay_file", {"use_ico": "use_ico", "use_rl": "use_rl"})
# A graph on a base's standard topics (robot_base.launch.py) has these too: its simulator can be
# left out for a user's base (real, or Gazebo), and base_bridge's topics remapped onto the base's.
BASE_ARGUMENTS = (
    ("use_sim", "true", "start robot_sim as the base (false: base_bridge and the learners only, on your base)"),
    ("odom_topic", "odom", "the base's odometry (base_bridge's odom remapped to it)"),
    ("cmd_vel_topic", "cmd_vel", "the base's velocity command (base_bridge's cmd_vel remapped to it)"),
    ("scan_topic", "scan", "the base's laser scan (base_bridge's scan remapped to it)"),
)
SIM_SWITCH = "use_sim"
REMAPS = {"base_bridge": (("odom", "odom_topic"), ("cmd_vel", "cmd_vel_topic"), ("scan", "scan_topic"))}


def nodes(simulator, extra=(), base=False):
    """(executable, the launch argument that must be true for it to start, or None) of a graph:
    the simulator (on a base's topics: switched by use_sim), any extra node (robot_base's
    base_bridge), the learners and the mixer."""
    return ([(simulator, SIM_SWITCH if base else None)]
            + [(exe, SWITCHES.get(exe)) for exe in tuple(extra) + LEARNERS])


def arguments(base=False):
    return ARGUMENTS + (BASE_ARGUMENTS if base else ())


def files(values):
    """The experiment files a node reads, each once: params_file, then overlay_file unless it is the
    same file (its default)."""
    p, o = values["params_file"], values["overlay_file"]
    return [p] if o in ("", p) else [p, o]


def graph(simulator, default_params, default_namespace, default_overlay=None, extra=(), base=False):
    """A LaunchDescription with the arguments of ARGUMENTS (and BASE_ARGUMENTS with base;
    default_overlay: overlay_file's default, an installed preset, instead of none). The nodes are
    made once the arguments are known (OpaqueFunction), so that each file is given once."""
    from ament_index_python.packages import get_package_share_directory
    from launch.actions import DeclareLaunchArgument, LogInfo, OpaqueFunction
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    from launch import LaunchDescription

    share = get_package_share_directory("dual_learner")
    own = {"params_file": os.path.join(share, "config", default_params), "namespace": default_namespace}
    if default_overlay:
        own["overlay_file"] = os.path.join(share, "config", default_overlay)
    arg = {name: LaunchConfiguration(name) for name, _, _ in arguments(base)}
    ld = LaunchDescription([
        DeclareLaunchArgument(name, default_value=own[name] if name in own else arg.get(default, default),
                              description=text)
        for name, default, text in arguments(base)])

    def make_nodes(context):
        values = {name: a.perform(context) for name, a in arg.items()}
        switches = NODE_PARAMETERS[2]
        out = [LogInfo(msg=f"dual_learner: {simulator}'s graph from {' + '.join(files(values))}")]
        for exe, switch in nodes(simulator, extra, base):
            if switch and values[switch].lower() not in ("true", "1"):
                continue
            remaps = [(frm, values[to]) for frm, to in REMAPS.get(exe, ())] if base else []
            out.append(Node(package="dual_learner", executable=exe, name=exe, namespace=values["namespace"],
                            output="screen", remappings=remaps,
                            parameters=files(values) + [{k: arg[v] for k, v in switches.items()}]))
        return out
    ld.add_action(OpaqueFunction(function=make_nodes))
    return ld
