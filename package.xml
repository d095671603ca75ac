<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>dual_learner</name>
  <version>0.1.0</version>
  <description>Combinatorial learning (ICO learning + continuous actor-critic RL in parallel) of
    Manoonpong, Kolodziejski, Woergoetter and Morimoto (2013): core equations, batch engine and
    ROS 2 nodes.</description>
  <maintainer email="maintainers@dual-learner.invalid">dual_learner maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-setuptools</exec_depend>
  <!-- the recorder's bags; no apt package, rosdep installs it with pip -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- pymunk (robot_sim's world) has no rosdep key: pip install pymunk (README) -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-scipy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
