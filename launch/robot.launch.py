"""ros2 launch dual_learner robot.launch.py [params_file:=FILE] [namespace:=/robot]
[use_ico:=true|false] [use_rl:=true|false]: the mobile-robot graph of Sec. 5.2."""
from dual_learner.launching import graph

SIMULATOR = "robot_sim"
NAMESPACE = "/robot"
PARAMS = "robot.yaml"


def generate_launch_description():
    return graph(SIMULATOR, PARAMS, NAMESPACE)
