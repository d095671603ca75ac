"""ros2 launch dual_learner robot.launch.py [params_file:=FILE] [overlay_file:=FILE] [namespace:=/robot]
[use_ico:=true|false] [use_rl:=true|false]: the mobile-robot graph of Sec. 5.2, by default with the
robot subcommands' preset, robot_eq5_draw (an overlay on robot.yaml; overlay_file:=robot.yaml for
the text as read)."""
from dual_learner.launching import graph

SIMULATOR = "robot_sim"
NAMESPACE = "/robot"
PARAMS = "robot.yaml"
OVERLAY = "robot_eq5_draw.yaml"


def generate_launch_description():
    return graph(SIMULATOR, PARAMS, NAMESPACE, OVERLAY)
