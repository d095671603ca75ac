# The fully resolved parameters of this results folder (dual_learner).
/**:
  ros__parameters:
    use_sim_time: true
    seed: 1
    run: 0
    use_ico: true
    use_rl: true
    task: cartpole
    combination: parallel
    switch_trial: 50
cartpole_sim:
  ros__parameters:
    mode: lockstep
    real_time_factor: 1.0
    command_timeout: 1.0
    shutdown_on_done: true
    shutdown_delay: 2.0
    trace_file: ''
    state_every: 1
    wait_subscribers: 0
    run_summary_file: ''
    clock_every: 10
    dt: 0.01
    gravity: 9.8
    cart_mass: 1.0
    pole_mass: 0.1
    half_length: 0.5
    mu_c: 0.0005
    mu_p: 2.0e-06
    friction: false
    force_gain: 10.0
    x_limit: 2.4
    theta_limit_deg: 12.0
    reflex_x: 2.35
    reflex_theta_deg: 11.499262948
    input_range:
    - 2.4
    - 3.5
    - 0.2094384
    - 2.0
    input_clip: true
    init_x: 2.1
    init_theta_deg: 11.0
    init_noise: uniform
    init_noise_xdot: 0.0001
    init_noise_thetadot: 0.0001
    init_noise_per_trial: true
    max_trial_steps: 50000
    max_trials: 1000
    success_rule: second_success
robot_sim:
  ros__parameters:
    mode: lockstep
    real_time_factor: 1.0
    command_timeout: 1.0
    shutdown_on_done: true
    shutdown_delay: 2.0
    trace_file: ''
    state_every: 1
    wait_subscribers: 0
    run_summary_file: ''
    clock_every: 10
    dt: 0.01
    arena_size: 6.0
    start:
    - 0.0
    - -2.0
    start_heading_deg: 90.0
    heading_range_deg: 45.0
    goal:
    - -1.4
    - 1.2
    blue:
    - 1.4
    - 1.2
    object_radius: 0.15
    sense_range: 4.0
    reward_d: 0.7
    reward_mode: inside
    reset_d: 0.95
    speed: 0.4
    wheel_base: 0.4
    command_clip: 1.0
    robot_radius: 0.2
    reflex_gain: 1.0
    ir_range: 1.0
    max_trial_time: 15.0
    max_trials: 200
    check_headings_deg:
    - -45.0
    - -22.5
    - 0.0
    - 22.5
    - 45.0
    check_after: goal
    success_test: check_trials
    success_streak: 5
    stop_on_success: true
    interface: protocol
base_bridge:
  ros__parameters:
    rate: 0.0
    max_linear: 1.0
    max_angular: 4.0
    odom_timeout: 0.5
    reset_service: robot_sim/reset
    reset_type: trigger
    reset_tolerance: 0.05
    start_heading: reset
    heading_tolerance_deg: 2.0
    turn_gain: 3.0
    wall_source: arena
    scan_margin: 0.02
    latency_file: ''
ico_learner:
  ros__parameters:
    n_inputs: 4
    inputs: scaled
    rho0:
    - 1.0
    mu: 0.1
    rule: authors
    threshold: 0.0
    train_mask: []
    reflex_timing: before_step
    start_trial: 0
    weights_file: ''
actor_critic:
  ros__parameters:
    n_inputs: 4
    actor_inputs: raw
    critic_inputs: raw
    alpha: 0.5
    lam: 0.5
    tau: 0.2
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: learned_sigma
    sigma_rate: 0.5
    noise_filter: 1.0
    noise_decay: 0.0
    exploration_cap: 1.0
    eligibility_noise: applied
    critic_counts:
    - 3
    - 3
    - 6
    - 3
    critic_centres:
    - -1.6
    - 0.0
    - 1.6
    - -2.333333333
    - 0.0
    - 2.333333333
    - -0.174532925
    - -0.104719755
    - -0.034906585
    - 0.034906585
    - 0.104719755
    - 0.174532925
    - -1.333333333
    - 0.0
    - 1.333333333
    critic_widths:
    - 1.13137085
    - 1.13137085
    - 1.13137085
    - 1.649915823
    - 1.649915823
    - 1.649915823
    - 0.049365366
    - 0.049365366
    - 0.049365366
    - 0.049365366
    - 0.049365366
    - 0.049365366
    - 0.942809042
    - 0.942809042
    - 0.942809042
    prune: 0.001
    add_bases: true
    add_activation: 0.6
    add_td: 0.1
    add_width_scale: 1.0
    max_bases: 500
    td_terminal: terminal
    td_clip: 1.0
    td_timing: program
    w_reset: 51.0
    start_trial: 0
    learn_in_check: true
    weights_file: ''
mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: false
    adapt_rate: 0.01
    adapt_signal: reward
