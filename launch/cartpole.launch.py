"""ros2 launch dual_learner cartpole.launch.py [params_file:=FILE] [namespace:=/cartpole]
[use_ico:=true|false] [use_rl:=true|false]: the cart-pole graph of Sec. 5.1."""
from dual_learner.launching import graph

SIMULATOR = "cartpole_sim"
NAMESPACE = "/cartpole"
PARAMS = "paper.yaml"


def generate_launch_description():
    return graph(SIMULATOR, PARAMS, NAMESPACE)
