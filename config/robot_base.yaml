# An overlay on config/robot.yaml (load it after that file; `--config robot_base` does so): the
# robot task of Sec. 5.2 on a base's standard topics. robot_sim runs as a differential-drive base
# only (interface: base: cmd_vel in; odom, scan and /clock out; a reset service), as a Gazebo
# diff-drive robot would, and base_bridge (its defaults: docs/INTERFACE.md, "The base bridge") turns
# odom into the learners' observation and their command into cmd_vel, free-running. The learners and
# the mixer are unchanged. For another base, keep robot.yaml's world (start, goal, blue, arena,
# speed) true to the real one and set base_bridge's limits and reset service:
# config/examples/turtlebot3_base.yaml.
robot_sim:
  ros__parameters:
    interface: base
    clock_every: 1            # the bridge's timer runs on sim time: a /clock every step
    command_timeout: 0.5      # the base stops after 0.5 s of sim time without cmd_vel
