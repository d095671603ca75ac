"""ROS 2 nodes: thin wrappers around the roles (dual_learner.roles, tasks/<task>/sim.py):
parameters in, messages in, a core call, messages out."""
import os
import signal
import sys

EXECUTABLES = ("cartpole_sim", "robot_sim", "ico_learner", "actor_critic", "mixer", "recorder")


def _leave(*_):
    raise SystemExit(0)


# An executable interrupted while it still imports (before its node exists) has nothing to save:
# it leaves with status 0 instead of a KeyboardInterrupt traceback. run_node installs the real
# handlers. Only in a node's own process (`python -m dual_learner.nodes.X` or an installed node).
if sys.argv and (sys.argv[0] == "-m" or os.path.basename(sys.argv[0]) in EXECUTABLES):
    signal.signal(signal.SIGINT, _leave)
    signal.signal(signal.SIGTERM, _leave)
