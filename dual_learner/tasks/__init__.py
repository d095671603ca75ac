"""The tasks, one folder each: the plant or world, its compiled learning run (the batch engine's
kernels), its simulator role (what its ROS node wraps), its experiments and figures.
docs/DESIGN.md lists what a new task provides."""
