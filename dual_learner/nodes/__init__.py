"""ROS 2 nodes: thin wrappers around the roles (dual_learner.roles, tasks/<task>/sim.py):
parameters in, messages in, a core call, messages out. Here: the learners, the mixer, the
recorder, what every node shares (parameters, messages, topics, runtime, the simulator protocol in
sim_node), and the executables; each task's own nodes are in its folder (tasks/<task>/node.py),
reached through the task registry."""
import faulthandler
import os
import signal
import sys

EXECUTABLES = ("cartpole_sim", "robot_sim", "double_pole_sim", "task_sim", "base_bridge", "ico_learner", "actor_critic", "mixer", "recorder")


EXECUTORS = ("events", "single")


def executor_kind():
    """The executor the nodes spin (DUAL_LEARNER_EXECUTOR, runtime.make_executor): events (rclpy's
    EventsExecutor, the default) or single (the SingleThreadedExecutor)."""
    return os.environ.get("DUAL_LEARNER_EXECUTOR", "events")


# Signals that arrived while the executable was still importing; run_node reads them.
EARLY_STOP = []


def _note(*_):
    EARLY_STOP.append(True)


# An executable interrupted while it still imports (before its node exists) has nothing to save:
# it leaves with status 0 once the imports are done. The handler only notes the signal: an
# exception raised inside a C extension's initialisation (rclpy's, numpy's) would turn into an
# ImportError. Only in a node's own process (`python -m dual_learner.nodes.X` or an installed node).
if sys.argv and (sys.argv[0] == "-m" or os.path.basename(sys.argv[0]) in EXECUTABLES):
    signal.signal(signal.SIGINT, _note)
    signal.signal(signal.SIGTERM, _note)
    # Every thread's stack to stderr on SIGUSR1, from C (also while the main thread hangs in C++
    # holding the GIL): the harness asks for it when a graph does not reach what a test waits for.
    faulthandler.register(signal.SIGUSR1, all_threads=True)
