# The combined learner on Gymnasium's CartPole-v1 (the gym task: any Gymnasium environment as the
# plant). The learners' parameters are the paper's cart-pole ones (config/paper.yaml) where the
# plant allows; what differs is said where it is set.
/**:
  ros__parameters:
    use_sim_time: true
    task: gym
    seed: 1
    use_ico: true
    use_rl: true

gym_sim:
  ros__parameters:
    env_id: CartPole-v1
    dt: 0.02                   # the environment's tau
    # Its observation is (x, x_dot, theta, theta_dot), as the paper's: all four are the inputs,
    # scaled by the paper's half ranges (x and theta from the failure limits 2.4 m and 12 deg).
    inputs: [0, 1, 2, 3]
    input_range: [2.4, 3.5, 0.20943951023931956, 2.0]
    # The paper's reflex: +1 at theta > 11.5 deg or x < -2.35 m, -1 at the mirror images (0.5 deg
    # and 0.05 m inside the failure limits, as in Sec. 5.1).
    reflex_components: [2, 0]
    reflex_threshold: [0.20071286397934787, 2.35]
    reflex_gain: [1.0, -1.0]
    # Discrete(2): push right (action 1) for a positive command, as the paper's F = 10 O_COM.
    action_scale: 1.0
    reward: failure            # the paper's: -1 at failure, else 0
    success: truncated         # 500 steps (10 s) without failure: the environment's time limit
    max_trials: 200

ico_learner:
  ros__parameters:
    n_inputs: 4
    inputs: scaled
    rho0: [1.0]
    mu: 0.1
    rule: authors
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 4
    actor_inputs: scaled       # the paper's are raw; scaled keeps one convention for every plant
    critic_inputs: scaled
    alpha: 0.5
    lam: 0.5
    tau: 0.4                   # gamma = 1 - 0.02 / 0.4 = 0.95, the paper's
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: doya
    noise_filter: 1.0
    # 3 centres per input on the scaled range; the widths twice the spacing
    critic_counts: [3, 3, 3, 3]
    critic_centres: [-1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0]
    critic_widths: []
    td_terminal: terminal
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true
