# An overlay on config/paper.yaml (load it after that file; `--config authors_code` does so): the
# conventions read from the authors' cart-pole program (archive/morimoto/pole_balancing_2d/
# rl_rbf_ico/cart_pole.c and NGnet.c in the group's public repository gorobots_edu; docs/REPORT.md
# compares the two run by run). Every value not named here is paper.yaml's. The one departure left:
# its unit draw is a sum of 12 uniforms minus 6 and its random numbers are rand()'s (here Box-Muller
# on the package's counter-based noise), so runs agree in distribution, not one by one.
# (actor_critic.unit_draw: sum12 draws the program's sum; measured, it changes nothing measurable:
# docs/OPEN_CHOICES.md, open choice 15.)
cartpole_sim:
  ros__parameters:
    friction: false          # the program has no friction terms
    init_noise: uniform      # x_dot, theta_dot uniform in +-1e-4
    init_noise_xdot: 0.0001
    init_noise_thetadot: 0.0001
    init_noise_per_trial: true   # drawn anew at every trial
    reflex_theta_deg: 11.499262948   # the program's reflex at |theta| > 0.2007 rad
    input_range: [2.4, 3.5, 0.2094384, 2.0]   # its ICO scaling: theta over +-0.2094384 rad
    success_rule: second_success  # after the first 50,000-step trial exploration and ICO learning
                                  # are off for good; the next 50,000-step trial ends the run

ico_learner:
  ros__parameters:
    reflex_timing: before_step   # output_icolearning sees the reflex of the state before each step,
                                 # against the one before it (a failing step that jumps past the
                                 # reflex band teaches nothing), and learns with that state's inputs

actor_critic:
  ros__parameters:
    exploration: learned_sigma   # sigma = xi / (1 + e^-s), xi 5; eps = sigma n in both updates
    # Grid over x +-2.4, x_dot +-3.5, theta +-12 deg, theta_dot +-2: w = range / (2 n), centres
    # at min + w + 2 w j, activation exp(-1/2 ((u - c) / w)^2), i.e. sigma = sqrt(2) w.
    critic_centres: [-1.6, 0.0, 1.6,
                     -2.333333333, 0.0, 2.333333333,
                     -0.174532925, -0.104719755, -0.034906585, 0.034906585, 0.104719755, 0.174532925,
                     -1.333333333, 0.0, 1.333333333]
    critic_widths: [1.13137085, 1.13137085, 1.13137085,
                    1.649915823, 1.649915823, 1.649915823,
                    0.049365366, 0.049365366, 0.049365366, 0.049365366, 0.049365366, 0.049365366,
                    0.942809042, 0.942809042, 0.942809042]
    prune: 0.001             # normalized activations below 0.001 set to 0
    add_bases: true          # NGnet.c's incsbox_update: a new basis at x' (width the grid's, weight 0)
                             # where |delta| > 0.1 and no basis's activation there exceeds 0.6, up to
                             # 500 bases (add_td, add_activation and max_bases keep the program's values)
    td_clip: 1.0
    td_timing: program       # learn after the plant step at x'; the pre-update V(x') is kept
    w_reset: 51.0            # the program's (int)|k| > 50 reset (measured: +5 points for the combined learner)

mixer:
  ros__parameters:
    zeta_alone: false        # a learner alone drives the force: F = 10 u
