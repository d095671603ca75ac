"""The equations of the paper, compiled with numba; no ROS import anywhere below this package."""
