# package.xml's rosdep keys as scripts/check_rosdep_keys.py found them in ros/rosdistro
rosdistro_commit: 8468e88ccd523427f9131e39d2af0938f1c298b2
distros:
- jazzy
- kilted
keys:
  ament_index_python:
    source: distribution.yaml
    jazzy: true
    kilted: true
  geometry_msgs:
    source: distribution.yaml
    jazzy: true
    kilted: true
  nav_msgs:
    source: distribution.yaml
    jazzy: true
    kilted: true
  python3-matplotlib:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-numba:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-numpy:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-pytest:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-rosbags-pip:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-scipy:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-setuptools:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  python3-yaml:
    source: rosdep/python.yaml
    ubuntu: true
    debian: true
  rclpy:
    source: distribution.yaml
    jazzy: true
    kilted: true
  rosgraph_msgs:
    source: distribution.yaml
    jazzy: true
    kilted: true
  sensor_msgs:
    source: distribution.yaml
    jazzy: true
    kilted: true
  std_msgs:
    source: distribution.yaml
    jazzy: true
    kilted: true
  std_srvs:
    source: distribution.yaml
    jazzy: true
    kilted: true
