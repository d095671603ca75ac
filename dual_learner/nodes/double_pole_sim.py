"""double_pole_sim: the double pole's simulator (tasks/double_pole/node.py), found through the task
registry (`task_sim double_pole` runs the same node)."""
import sys

from .task_sim import run_task_node


def main(args=None):
    return run_task_node("double_pole", "double_pole_sim", args)


if __name__ == "__main__":
    sys.exit(main())
