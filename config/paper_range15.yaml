# The `paper` preset with narrower velocity input ranges (open §1, below); everything else as
# in paper.yaml: the paper as printed (Sec. 5.1, Table 1), each open choice of
# docs/OPEN_CHOICES.md resolved and marked "open §n".
# Units are SI (m, m/s, rad, rad/s) unless a name says _deg.
/**:
  ros__parameters:
    use_sim_time: true
    seed: 1
    use_ico: true            # which learners run (Eq. 10); every node reads these
    use_rl: true

cartpole_sim:
  ros__parameters:
    dt: 0.01                 # RK4 step [s]
    gravity: 9.8
    cart_mass: 1.0
    pole_mass: 0.1
    half_length: 0.5
    friction: true           # Eq. 11-12 with mu_c, mu_p
    mu_c: 0.0005
    mu_p: 0.000002
    force_gain: 10.0         # F = 10 O_COM, not limited
    x_limit: 2.4
    theta_limit_deg: 12.0
    reflex_x: 2.35
    reflex_theta_deg: 11.5
    # open §1: half ranges for "scaled onto [-1, 1]"; x and theta from the failure limits.
    # This preset differs from `paper` only here: x_dot and theta_dot at 1.5 m/s and 1.5 rad/s
    # instead of the authors' program's 3.5 and 2.0, so the clipped velocity inputs saturate
    # sooner. Chosen after a scan of the ICO-alone area over open choices (docs/REPORT.md,
    # "The ICO area and the open choices"): it is one reading of an unstated range, not the
    # paper's known value.
    input_range: [2.4, 1.5, 0.20943951023931956, 1.5]
    input_clip: true
    init_x: 2.1
    init_theta_deg: 11.0
    # "std of 0.1 % of signal ranges": 0.001 x the full range (2 x 3.5 m/s, 2 x 2.0 rad/s),
    # drawn once per run, so that every trial restarts from "the same initial state".
    init_noise: gaussian
    init_noise_xdot: 0.007
    init_noise_thetadot: 0.004
    init_noise_per_trial: false
    max_trial_steps: 50000   # success: balanced for 500 s
    max_trials: 1000
    success_rule: single

ico_learner:
  ros__parameters:
    n_inputs: 4
    inputs: scaled
    rho0: [1.0]
    mu: 0.1
    # open §2: "changed only for the positive derivatives of the reflex ... to avoid negative
    # correlations" read as the onset of the reflex (|x0| rising) with rho_k += mu |dx0| |x_k|,
    # as in the authors' program. The signed readings (rule: literal, dx0 > 0; rule: onset,
    # mu x_k dx0) drive rho_x negative at the walls; ICO alone then succeeded at 1 % and 4 % of a
    # 9 x 13 grid (README), against 79 % with this rule.
    rule: authors
    threshold: 0.0
    train_mask: []
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 4
    actor_inputs: raw        # open §3: raw states (the Fig. 9-11 check supports raw)
    critic_inputs: raw
    alpha: 0.5
    lam: 0.5
    tau: 0.2                 # gamma = 1 - 0.01 / 0.2 = 0.95
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: doya        # Eq. 4
    noise_filter: 1.0        # white noise
    noise_decay: 0.0
    # open §4: 3 x 3 x 6 x 3 centres on the boxes of Barto, Sutton & Anderson (1983): x boxes
    # split at +-0.8 m (centres at the box midpoints -1.6, 0, 1.6), theta at 0, +-1, +-6 deg
    # (midpoints +-0.5, +-3.5, +-9 deg); the x_dot and theta_dot boxes (split at +-0.5 m/s and
    # +-50 deg/s) are open-ended, and their outer centres are put where the authors' grid has
    # them, +-2.333 m/s and +-1.333 rad/s. Closing the outer boxes at +-1.5 m/s and +-150 deg/s
    # instead (centres +-1.0 m/s, +-1.745 rad/s) lowered the combined learner's Fig. 6 area from
    # 88.9 % to 82.1 % on a 9 x 13 x 3 grid (docs/REPORT.md).
    critic_counts: [3, 3, 6, 3]
    critic_centres: [-1.6, 0.0, 1.6,
                     -2.333333333, 0.0, 2.333333333,
                     -0.157079632679, -0.06108652382, -0.00872664626, 0.00872664626, 0.06108652382, 0.157079632679,
                     -1.333333333, 0.0, 1.333333333]
    critic_widths: []        # twice the distance to the nearest neighbouring centre, per dimension
    prune: 0.0
    td_terminal: terminal    # open §5: delta = R - V(x) at failure
    td_clip: 0.0             # no clipping
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true         # open §6: zeta scales a lone learner too
