"""The body of the package's launch files (launch/*.launch.py): one task's graph, each node its own
process in one namespace, all reading one experiment file and, after it, an optional overlay (a
preset such as paper_range15.yaml that holds only what it changes). Needs the `launch` and `launch_ros`
packages of a ROS 2 installation (they are not on the Python package index); the harness
(dual_learner.tools.harness) starts the same graph without them."""
import os

LEARNERS = ("ico_learner", "actor_critic", "mixer")
# Which launch argument switches a learner off (the mixer always runs).
SWITCHES = {"ico_learner": "use_ico", "actor_critic": "use_rl"}


def graph(simulator, default_params, default_namespace):
    """A LaunchDescription with the arguments params_file, overlay_file, namespace, use_ico and use_rl."""
    from ament_index_python.packages import get_package_share_directory
    from launch.actions import DeclareLaunchArgument
    from launch.conditions import IfCondition
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    from launch import LaunchDescription

    share = get_package_share_directory("dual_learner")
    params, ns = LaunchConfiguration("params_file"), LaunchConfiguration("namespace")
    overlay = LaunchConfiguration("overlay_file")
    switches = {name: LaunchConfiguration(name) for name in ("use_ico", "use_rl")}
    ld = LaunchDescription([
        DeclareLaunchArgument("params_file", default_value=os.path.join(share, "config", default_params),
                              description="experiment file (ROS 2 parameter YAML)"),
        # Loading params_file a second time changes nothing: the default is no overlay.
        DeclareLaunchArgument("overlay_file", default_value=params,
                              description="a file loaded after params_file whose values win (an overlay preset)"),
        DeclareLaunchArgument("namespace", default_value=default_namespace, description="the graph's namespace"),
        DeclareLaunchArgument("use_ico", default_value="true", description="run the ICO learner"),
        DeclareLaunchArgument("use_rl", default_value="true", description="run the actor-critic learner"),
    ])
    # Every node must agree on use_ico and use_rl (a /** parameter), so all of them get both.
    for exe in (simulator,) + LEARNERS:
        cond = IfCondition(switches[SWITCHES[exe]]) if exe in SWITCHES else None
        ld.add_action(Node(package="dual_learner", executable=exe, name=exe, namespace=ns, output="screen",
                           parameters=[params, overlay, switches], condition=cond))
    return ld
