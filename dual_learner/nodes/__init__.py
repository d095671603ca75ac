"""ROS 2 nodes: thin wrappers around dual_learner.stepper (parameters in, messages in, a core call,
messages out)."""
