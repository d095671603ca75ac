# The mobile robot of Sec. 5.2 with the choices of the group's robot controller and simulation of
# the same months (docs/OPEN_CHOICES.md, "The group's mobile-robot controller") wherever this
# package's world can express them; every other value is config/robot.yaml's. Departures from that
# controller, each named: its robot's speed is not known here (1.5 m/s chosen so that the goal's
# circle is reached within a trial); delta = 0 at a trial's end is read as delta = R - V; its
# exploration cap of 0.5 and per-step noise reduction near the goal are not modelled (noise_decay
# per goal arrival instead); ICO alone has no exploration noise of its own; its 3 x 3 critic over
# [-2, 2] is kept as the paper's 4 x 4. Units are SI (m, s, rad) unless a name says _deg.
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
    # open §8, the world of the group's simulation: a 35 m square, the objects 10 m apart on the
    # y axis, the start 15 m away on the x axis.
    arena_size: 35.0         # the group's 35 m playground
    start: [15.0, 0.0]       # the group's start
    start_heading_deg: 180.0 # facing the objects
    heading_range_deg: 60.0  # the group's +-60 deg
    goal: [0.0, 5.0]
    blue: [0.0, -5.0]
    object_radius: 0.15
    # open §8, D: 1 = near, linear in d; the radii are the group's (its sensor's D is (d / 10)^2).
    sense_range: 10.0        # D = 1 - d / 10 m; the group's sensor gives (d / 10)^2
    reward_d: 0.553          # reward within 4.47 m (the group's D < 0.2 on (d / 10)^2)
    reset_d: 0.827           # the goal reached within 1.73 m (its D < 0.03)
    reward_mode: inside      # open: R at every step inside a circle ("entry": once, on entering)
    # Steering as in the group's code: wheels at 0.5 +- u (scaled), u clipped to +-1.
    speed: 1.5               # not known from the group's code (see above)
    wheel_base: 0.4
    command_clip: 1.0
    robot_radius: 0.2
    reflex_gain: 1.0         # reflex x0 = phi [rad] inside the circle ("proportional to phi")
    ir_range: 1.0
    max_trial_time: 15.0     # the group's 1,500 steps of 0.01 s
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
    tau: 0.5                 # gamma = 0.98, the group's
    xi: 5.0
    v_max: 50.0
    v_min: 0.0
    exploration: doya        # Eq. 4
    # open §9: the group's low-pass filter e <- 0.99 e + 0.01 n
    noise_filter: 0.01
    # open §9: "exponentially reduced as the robot frequently approached the goal":
    # exploration x exp(-arrivals / 200), the group's divisor.
    noise_decay: 200.0       # the group's divisor (per goal arrival here)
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
    td_clip: 1.0             # the group's clipping
    learn_in_check: false    # the success test changes nothing
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: false        # a learner alone is not halved (the group's)
