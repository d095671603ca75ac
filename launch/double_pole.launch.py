"""ros2 launch dual_learner double_pole.launch.py [params_file:=FILE] [namespace:=/double_pole]
[use_ico:=true|false] [use_rl:=true|false]: the double pole's graph (the paper's outlook)."""
from dual_learner.launching import graph

SIMULATOR = "double_pole_sim"
NAMESPACE = "/double_pole"
PARAMS = "double_pole.yaml"


def generate_launch_description():
    return graph(SIMULATOR, PARAMS, NAMESPACE)
