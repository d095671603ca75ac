# Fig. 14 under two readings of "success" (docs/OPEN_CHOICES.md §14): the success test's check
# trials (fixed headings, exploration and learning off; the presets') or learning trials, with
# exploration on, from their random headings: success_streak of them in a row reach the goal. The
# paper explains the actor-critic's slowness by its exploration ("due to the exploration, the robot
# sometimes has difficulties to go back to the goal"), which only the second reading can see. Both
# robot presets, 200 runs each; the table gives binomial standard errors. Not used to pick a preset.
base: robot
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "robot, check trials"
  - label: "robot, 5 learning trials in a row"
    set: {"robot_sim.success_test": learning_trials, "robot_sim.success_streak": 5}
  - label: "robot, 1 learning trial"
    set: {"robot_sim.success_test": learning_trials, "robot_sim.success_streak": 1}
  - label: "robot_eq5_draw, check trials"
    set: {"actor_critic.eligibility_noise": draw, "actor_critic.td_terminal": none, "mixer.zeta_alone": false}
  - label: "robot_eq5_draw, 5 learning trials in a row"
    set: {"actor_critic.eligibility_noise": draw, "actor_critic.td_terminal": none, "mixer.zeta_alone": false,
          "robot_sim.success_test": learning_trials, "robot_sim.success_streak": 5}
  - label: "robot_eq5_draw, 1 learning trial"
    set: {"actor_critic.eligibility_noise": draw, "actor_critic.td_terminal": none, "mixer.zeta_alone": false,
          "robot_sim.success_test": learning_trials, "robot_sim.success_streak": 1}
