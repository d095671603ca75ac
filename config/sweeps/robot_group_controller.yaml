# The group's robot controller (docs/OPEN_CHOICES.md), where this world's parameters can
# express it, one change at a time and together, against the `robot` preset; 200 runs each.
base: robot
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "`robot` (config/robot.yaml)"
  - label: "white exploration noise (noise_filter 1)"
    set: {"actor_critic.noise_filter": 1.0}
  - label: "reset radius 0.39 of the reward radius (reset_d 0.883)"
    set: {"robot_sim.reset_d": 0.883}
  - label: "a lone learner not halved (zeta_alone false)"
    set: {"mixer.zeta_alone": false}
  - label: "gamma 0.98 (tau 0.5), delta clipped to +-1"
    set: {"actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0}
  - label: "learning starts in +-60 deg"
    set: {"robot_sim.heading_range_deg": 60.0}
  - label: "the group's controller, all of the above but the noise"
    set: {"robot_sim.reset_d": 0.883, "mixer.zeta_alone": false, "actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0, "robot_sim.heading_range_deg": 60.0, "actor_critic.noise_decay": 200.0}
  - label: "the group's controller and white noise"
    set: {"robot_sim.reset_d": 0.883, "mixer.zeta_alone": false, "actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0, "robot_sim.heading_range_deg": 60.0, "actor_critic.noise_decay": 200.0, "actor_critic.noise_filter": 1.0}
  - label: "white noise and the 0.39 reset radius"
    set: {"actor_critic.noise_filter": 1.0, "robot_sim.reset_d": 0.883}
