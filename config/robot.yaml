# The mobile robot of Sec. 5.2 as printed, each open choice (docs/OPEN_CHOICES.md §8-9 and the
# paper's silences) marked "open". Units are SI (m, s, rad) unless a name says _deg.
/**:
  ros__parameters:
    use_sim_time: true
    task: robot
    seed: 1
    use_ico: true
    use_rl: true

robot_sim:
  ros__parameters:
    dt: 0.01                 # the paper's simulator step
    ir_range: 1.0

# The task's world and its trials: robot_sim and base_bridge both read this section (a key for
# either node reaches it too), whichever of them runs.
robot_world:
  ros__parameters:
    # open §8, the arena (docs/REPORT.md draws it): a 6 m square; start 1 m from the bottom wall
    # facing up; the objects 3.5 m from the start, 23.6 deg left (green) and right (blue) of the
    # mean heading, so both lie inside the +-45 deg start range and both inputs matter; going
    # straight ahead passes between the two reward circles, so no reward comes for free.
    arena_size: 6.0
    start: [0.0, -2.0]
    start_heading_deg: 90.0
    heading_range_deg: 45.0  # the paper's random start heading in [-45, 45] deg
    goal: [-1.4, 1.2]
    blue: [1.4, 1.2]
    object_radius: 0.15
    # open §8, D: 1 = near (D = 1 - d / 4 m), as the reward at D > 0.7 and the reset at D > 0.95
    # need; reward circles of 1.2 m radius, 2.8 m apart centre to centre (0.4 m clear); the robot
    # "reaches" an object within 0.2 m.
    sense_range: 4.0
    reward_d: 0.7
    reset_d: 0.95
    reward_mode: inside      # open: R at every step inside a circle ("entry": once, on entering)
    # open: speed and size of a small wheeled robot; 15 s at 0.4 m/s covers 6 m, the straight path
    # to the goal's circle is 2.3 m. Steering as in the group's robot code: wheels at 0.5 +- u
    # (scaled), u clipped to +-1, so the sharpest turn is 4 rad/s.
    speed: 0.4
    wheel_base: 0.4
    command_clip: 1.0
    robot_radius: 0.2
    reflex_gain: 1.0         # reflex x0 = phi [rad] inside the circle ("proportional to phi")
    max_trial_time: 15.0     # the paper's 15 s per trial
    max_trials: 200          # the paper's 200 trials per experiment
    # open, Fig. 14's "success": after every learning trial, the policy with exploration and
    # learning off must reach the goal from all five headings -45 ... 45 deg (the test stops at
    # the first heading that fails). Testing only after trials that reached the goal favours the
    # learners with a reflex; it gave combined 26 %, ICO 46 %, actor-critic 14 % (40 runs).
    check_headings_deg: [-45.0, -22.5, 0.0, 22.5, 45.0]
    check_after: every
    stop_on_success: true

ico_learner:
  ros__parameters:
    n_inputs: 2              # phi_G, phi_B
    inputs: raw              # open: phi in rad (the reflex and the threshold are in the same unit)
    rho0: [1.0, 1.0]         # two reflexes, green and blue
    mu: 0.005
    # open §9: the group's robot code: an update only where |x0| rises by more than a threshold,
    # rho += mu |dx0| |phi|; the threshold 0.53 is theirs (rad here: a 30 deg deviation at entry).
    rule: authors
    threshold: 0.53
    train_mask: [1, 0,       # the green reflex trains rho_G only
                 0, 1]       # the blue reflex trains rho_B only
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 2
    actor_inputs: raw
    critic_inputs: raw
    alpha: 0.001
    lam: 0.7
    tau: 0.2
    xi: 5.0
    v_max: 50.0
    v_min: 0.0
    exploration: doya        # Eq. 4
    # open §9: the group's low-pass filter e <- 0.99 e + 0.01 n
    noise_filter: 0.01
    # open §9: "exponentially reduced as the robot frequently approached the goal":
    # exploration x exp(-arrivals / 20); the group's code used 200, which in 200 trials hardly
    # reduces it (docs/REPORT.md compares).
    noise_decay: 20.0
    # 4 x 4 bases over (phi_G, phi_B), centres evenly over [-pi, pi]; width = twice the distance
    # to the nearest centre (pi)
    critic_counts: [4, 4]
    critic_centres: [-2.356194490192345, -0.7853981633974483, 0.7853981633974483, 2.356194490192345,
                     -2.356194490192345, -0.7853981633974483, 0.7853981633974483, 2.356194490192345]
    critic_widths: []
    prune: 0.0
    # open: at an object or a wall delta = R - V(x). With the reward at every step inside the
    # circle, arriving ends the reward stream, and the actor's updates inside the green circle
    # turn it away from the goal (docs/REPORT.md); td_terminal: absorbing (R / (1 - gamma) - V)
    # removes that, but did not raise the success rates (docs/REPORT.md).
    td_terminal: terminal
    td_clip: 0.0
    learn_in_check: false    # the success test changes nothing
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true
