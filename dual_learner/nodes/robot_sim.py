"""robot_sim: the robot's simulator (tasks/robot/node.py), found through the task registry."""
import sys

from .task_sim import run_task_node


def main(args=None):
    return run_task_node("robot", "robot_sim", args)


if __name__ == "__main__":
    sys.exit(main())
