"""cartpole_sim: the cart-pole's simulator (tasks/cartpole/node.py), found through the task registry."""
import sys

from .task_sim import run_task_node


def main(args=None):
    return run_task_node("cartpole", "cartpole_sim", args)


if __name__ == "__main__":
    sys.exit(main())
