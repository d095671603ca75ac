# An example overlay for a TurtleBot3 Burger-like base, in Gazebo or real (load it after
# config/robot.yaml: --params-file robot.yaml --params-file turtlebot3_base.yaml), with the learners
# and base_bridge started without robot_sim, base_bridge's topics remapped onto the base's:
#   ros2 launch dual_learner robot_base.launch.py use_sim:=false overlay_file:=turtlebot3_base.yaml \
#       odom_topic:=/odom cmd_vel_topic:=/cmd_vel scan_topic:=/scan
# Measure the arena and put its numbers in robot_world's section: they are the task's world, which
# base_bridge reads whether or not robot_sim runs.
/**:
  ros__parameters:
    use_sim_time: false       # a real robot: wall time (Gazebo: true, with its /clock)
robot_world:
  ros__parameters:
    speed: 0.15               # forward speed [m/s], below the Burger's 0.22
    wheel_base: 0.16          # its wheel separation [m]: yaw rate = -4 speed u / wheel_base
    robot_radius: 0.1
    arena_size: 3.0           # the square arena, its start and objects in the odom frame [m]
    start: [0.0, -1.0]
    goal: [-0.7, 0.6]
    blue: [0.7, 0.6]
    sense_range: 2.0
base_bridge:
  ros__parameters:
    rate: 20.0                # observations a second (odom comes at ~30 Hz)
    max_linear: 0.22          # the Burger's limits
    max_angular: 2.84
    reset_service: /reset_world   # Gazebo classic's; a real base needs a person or a homing
    reset_type: empty             # behaviour behind a service that returns once it is at start
    start_heading: draw       # a world reset gives one heading: turn to a drawn one
    cmd_vel_type: auto        # the base's type: TwistStamped on Jazzy's TurtleBot3, Twist before
    wall_source: scan         # the walls as the laser sees them
    scan_margin: 0.05
