"""ros2 launch dual_learner robot_base.launch.py [params_file:=FILE] [overlay_file:=FILE]
[namespace:=/robot] [use_ico:=true|false] [use_rl:=true|false] [use_sim:=true|false]
[odom_topic:=T] [cmd_vel_topic:=T] [scan_topic:=T]: the robot task on a base's standard topics:
robot_sim as a differential-drive base (use_sim:=false: your base instead, on the topics given),
base_bridge, the learners and the mixer."""
from dual_learner.launching import graph

SIMULATOR = "robot_sim"
EXTRA = ("base_bridge",)
NAMESPACE = "/robot"
PARAMS = "robot.yaml"
OVERLAY = "robot_base.yaml"
BASE = True


def generate_launch_description():
    return graph(SIMULATOR, PARAMS, NAMESPACE, OVERLAY, EXTRA, BASE)
