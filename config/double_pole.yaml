# The double inverted pendulum on a cart (the double_pole task), the paper's outlook: Bogdanov's
# (2004) plant, the paper's cart-pole learners (config/paper.yaml) where the plant allows. What
# differs from the cart-pole is said where it is set.
/**:
  ros__parameters:
    use_sim_time: true
    task: double_pole
    seed: 1
    use_ico: true
    use_rl: true

double_pole_sim:
  ros__parameters:
    dt: 0.01
    gravity: 9.8
    cart_mass: 1.5           # Bogdanov (2004)
    pole1_mass: 0.5
    pole2_mass: 0.75
    pole1_length: 0.5
    pole2_length: 0.75
    pole_inertias: []        # uniform rods, m L^2 / 12 about the centre (Bogdanov)
    force_gain: 25.0         # the cart-pole's acceleration per unit command (10 N / 1.1 kg) on 2.75 kg
    x_limit: 2.4             # the cart-pole's failure limits, for either pole
    theta_limit_deg: 12.0
    reflex_x: 2.35           # and its reflex, each pole voting (dynamics.reflex)
    reflex_theta_deg: 11.5
    reflex_signs: [1, 0]      # the lower pole votes as the cart-pole's; the upper one does not (dynamics.reflex)
    # x and the angles from the failure limits; the speeds the cart-pole's (3.5 m/s, 2 rad/s)
    input_range: [2.4, 3.5, 0.20943951023931956, 2.0, 0.20943951023931956, 2.0]
    input_clip: true
    init_x: 0.0
    init_theta1_deg: 3.0
    init_theta2_deg: -3.0
    init_noise: gaussian
    init_noise_xdot: 0.007
    init_noise_thetadot: 0.004
    init_noise_per_trial: false
    max_trial_steps: 50000   # success: balanced for 500 s, the paper's
    max_trials: 1000

ico_learner:
  ros__parameters:
    n_inputs: 6
    inputs: scaled
    rho0: [1.0]
    mu: 0.1
    rule: authors            # the paper.yaml reading of Eq. 2 (open §2)
    threshold: 0.0
    train_mask: []
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 6
    actor_inputs: raw        # as paper.yaml (open §3)
    critic_inputs: scaled    # 3 centres per scaled input (the cart-pole's boxes have no 6-D form)
    alpha: 0.5
    lam: 0.5
    tau: 0.2                 # gamma = 1 - 0.01 / 0.2 = 0.95
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: doya
    noise_filter: 1.0
    noise_decay: 0.0
    critic_counts: [3, 3, 3, 3, 3, 3]
    critic_centres: [-1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0]
    critic_widths: []        # twice the distance to the nearest centre
    prune: 0.0
    td_terminal: terminal
    td_clip: 0.0
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true
