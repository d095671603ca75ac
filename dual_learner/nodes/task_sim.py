"""task_sim <task>: the simulator node of any registered task (tasks/__init__.py), for a task that
has no executable of its own (one registered from outside the package in DUAL_LEARNER_TASKS).
The node is the task's own (its Task.node), named after the task's simulator section; the
executables cartpole_sim, robot_sim and base_bridge reach their tasks' nodes the same way."""
import os
import sys

from .. import tasks
from .runtime import run_node


def run_task_node(task_name, executable, args=None):
    args = sys.argv if args is None else args
    try:
        node = tasks.get(task_name).node_for(executable)
    except (LookupError, ValueError, ImportError) as exc:
        print(f"{os.path.basename(args[0])}: {exc}", file=sys.stderr)
        return 2
    return run_node(node, args)


def main(args=None):
    args = sys.argv if args is None else args
    if len(args) < 2 or args[1].startswith("-"):
        print(f"usage: {os.path.basename(args[0])} <task> [--ros-args ...]; the tasks are {', '.join(tasks.names())}",
              file=sys.stderr)
        return 2
    return run_task_node(args[1], "task_sim", [args[0]] + args[2:])


if __name__ == "__main__":
    sys.exit(main())
