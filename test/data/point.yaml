# The third task of test/point_task: a point mass between two walls (DUAL_LEARNER_TASKS=point=test.point_task).
/**:
  ros__parameters:
    use_sim_time: true
    task: point
    seed: 3
    use_ico: true
    use_rl: true

point_sim:
  ros__parameters:
    dt: 0.05
    init_v: 0.7
    max_trial_steps: 150
    max_trials: 12

ico_learner:
  ros__parameters:
    n_inputs: 2
    inputs: scaled
    rho0: [1.0]
    mu: 0.05
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 2
    actor_inputs: scaled
    critic_inputs: scaled
    alpha: 0.5
    lam: 0.5
    tau: 1.0
    xi: 1.0
    critic_counts: [3, 3]
    critic_centres: [-1.0, 0.0, 1.0, -1.0, 0.0, 1.0]
    critic_widths: []
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
