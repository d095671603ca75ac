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
# Each node's `parameters`, in order: the two files, then a dict of the switches. launch_ros writes
# the dict to a temporary file under the node's fully qualified name; the switches are graph-wide
# parameters, which a node section gives for the whole graph (config.from_dict).
NODE_PARAMETERS = ("params_file", "overlay_file", {"use_ico": "use_ico", "use_rl": "use_rl"})


def nodes(simulator, extra=()):
    """(executable, the launch argument that must be true for it to start, or None) of a graph:
    the simulator, any extra node (robot_base's base_bridge), the learners and the mixer."""
    return [(exe, SWITCHES.get(exe)) for exe in (simulator,) + tuple(extra) + LEARNERS]


def graph(simulator, default_params, default_namespace, default_overlay=None, extra=()):
    """A LaunchDescription with the arguments of ARGUMENTS (default_overlay: overlay_file's default,
    an installed preset, instead of none)."""
    from ament_index_python.packages import get_package_share_directory
    from launch.actions import DeclareLaunchArgument
    from launch.conditions import IfCondition
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    from launch import LaunchDescription

    share = get_package_share_directory("dual_learner")
    own = {"params_file": os.path.join(share, "config", default_params), "namespace": default_namespace}
    if default_overlay:
        own["overlay_file"] = os.path.join(share, "config", default_overlay)
    arg = {name: LaunchConfiguration(name) for name, _, _ in ARGUMENTS}
    ld = LaunchDescription([
        DeclareLaunchArgument(name, default_value=own[name] if name in own else arg.get(default, default),
                              description=text)
        for name, default, text in ARGUMENTS])
    params = [arg[p] if isinstance(p, str) else {k: arg[v] for k, v in p.items()} for p in NODE_PARAMETERS]
    for exe, switch in nodes(simulator, extra):
        ld.add_action(Node(package="dual_learner", executable=exe, name=exe, namespace=arg["namespace"],
                           output="screen", parameters=params,
                           condition=IfCondition(arg[switch]) if switch else None))
    return ld
