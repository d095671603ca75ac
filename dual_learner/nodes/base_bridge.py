"""base_bridge: the learners on a real base's topics (tasks/robot/bridge_node.py), found through the task registry."""
import sys

from .task_sim import run_task_node


def main(args=None):
    return run_task_node("robot", "base_bridge", args)


if __name__ == "__main__":
    sys.exit(main())
