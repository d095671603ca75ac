# Preset robot_group_code (the group's world and controller) and one change at a time: its
# unknown robot speed, white exploration noise, and Eq. 5's noise from the draw (a departure from
# the group's code). 200 runs each; the table gives binomial standard errors.
base: robot_group_code
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "the preset (1.5 m/s)"
  - label: "speed 1.0 m/s"
    set: {"robot_sim.speed": 1.0}
  - label: "speed 2.0 m/s"
    set: {"robot_sim.speed": 2.0}
  - label: "white exploration noise"
    set: {"actor_critic.noise_filter": 1.0}
  - label: "Eq. 5's noise from the draw (a departure from the group's code)"
    set: {"actor_critic.eligibility_noise": draw}
