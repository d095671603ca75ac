# The fully resolved parameters of this results folder (dual_learner).
/**:
  ros__parameters:
    use_sim_time: true
    seed: 1
    run: 0
    use_ico: true
    use_rl: true
    task: double_pole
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
    friction: true
    force_gain: 10.0
    x_limit: 2.4
    theta_limit_deg: 12.0
    reflex_x: 2.35
    reflex_theta_deg: 11.5
    input_range:
    - 2.4
    - 3.5
    - 0.20943951023931956
    - 2.0
    input_clip: true
    init_x: 2.1
    init_theta_deg: 11.0
    init_noise: gaussian
    init_noise_xdot: 0.007
    init_noise_thetadot: 0.004
    init_noise_per_trial: false
    max_trial_steps: 50000
    max_trials: 1000
    success_rule: single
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
    ir_range: 1.0
    interface: protocol
    cmd_vel_type: twist
robot_world:
  ros__parameters:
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
    cmd_vel_type: auto
    frame_id: base_link
    latency_file: ''
gym_sim:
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
    env_id: CartPole-v1
    env_kwargs: ''
    dt: 0.02
    inputs:
    - 0
    - 1
    - 2
    - 3
    input_range:
    - 2.4
    - 3.5
    - 0.2094
    - 2.0
    reflex_components:
    - 2
    - 0
    reflex_threshold:
    - 0.2007
    - 2.35
    reflex_gain:
    - 1.0
    - -1.0
    reflex_function: ''
    action_scale: 1.0
    reward: failure
    success: truncated
    max_trial_steps: 0
    max_trials: 200
double_pole_sim:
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
    cart_mass: 1.5
    pole1_mass: 0.5
    pole2_mass: 0.75
    pole1_length: 0.5
    pole2_length: 0.75
    pole_inertias: []
    force_gain: 25.0
    x_limit: 2.4
    theta_limit_deg: 12.0
    reflex_x: 2.35
    reflex_theta_deg: 11.5
    reflex_signs:
    - 1
    - 0
    input_range:
    - 2.4
    - 3.5
    - 0.20943951023931956
    - 2.0
    - 0.20943951023931956
    - 2.0
    input_clip: true
    init_x: 0.0
    init_theta1_deg: 3.0
    init_theta2_deg: -3.0
    init_noise: gaussian
    init_noise_xdot: 0.007
    init_noise_thetadot: 0.004
    init_noise_per_trial: false
    max_trial_steps: 50000
    max_trials: 1000
ico_learner:
  ros__parameters:
    n_inputs: 6
    inputs: scaled
    rho0:
    - 1.0
    mu: 0.1
    rule: onset
    threshold: 0.0
    train_mask: []
    reflex_timing: after_step
    start_trial: 0
    weights_file: ''
actor_critic:
  ros__parameters:
    n_inputs: 6
    actor_inputs: raw
    critic_inputs: scaled
    alpha: 0.5
    lam: 0.5
    tau: 0.2
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: doya
    sigma_rate: 0.5
    noise_filter: 1.0
    noise_decay: 0.0
    exploration_cap: 1.0
    eligibility_noise: applied
    unit_draw: normal
    critic_counts:
    - 3
    - 3
    - 3
    - 3
    - 3
    - 3
    critic_centres:
    - -1.0
    - 0.0
    - 1.0
    - -1.0
    - 0.0
    - 1.0
    - -1.0
    - 0.0
    - 1.0
    - -1.0
    - 0.0
    - 1.0
    - -1.0
    - 0.0
    - 1.0
    - -1.0
    - 0.0
    - 1.0
    critic_widths: []
    prune: 0.0
    add_bases: false
    add_activation: 0.6
    add_td: 0.1
    add_width_scale: 1.0
    max_bases: 500
    td_terminal: terminal
    td_clip: 0.0
    td_timing: paper
    w_reset: 0.0
    start_trial: 0
    learn_in_check: true
    weights_file: ''
mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true
    adapt_rate: 0.01
    adapt_signal: reward
