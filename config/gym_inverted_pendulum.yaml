# The combined learner on Gymnasium's InvertedPendulum-v5 (MuJoCo; the gym task). The learners'
# parameters are the paper's cart-pole ones (config/paper.yaml) where the plant allows; what
# differs is said where it is set.
/**:
  ros__parameters:
    use_sim_time: true
    task: gym
    seed: 1
    use_ico: true
    use_rl: true

gym_sim:
  ros__parameters:
    env_id: InvertedPendulum-v5
    dt: 0.04                   # 2 MuJoCo steps of 0.02 s
    # Its observation is (x, theta, x_dot, theta_dot): all four are the inputs. Half ranges: the
    # slider's +-1 m, the failure limit 0.2 rad, and about 1.5 times the 95th percentile of the
    # speeds under random actions (0.9 m/s, 2.0 rad/s).
    inputs: [0, 1, 2, 3]
    input_range: [1.0, 0.2, 1.5, 3.0]
    # The reflex: +1 at theta > 0.15 rad, -1 at theta < -0.15 rad, 0.05 rad inside the failure
    # limit (about one step of a pole falling at 1.2 rad/s). The slider's ends do not end a
    # trial, so x has no reflex.
    reflex_components: [1]
    reflex_threshold: [0.15]
    reflex_gain: [1.0]
    # Box(-3, 3): a positive command pushes the cart towards +x, where a pole leaning at theta > 0
    # falls; action = clip(3 O_COM, -3, 3).
    action_scale: 3.0
    reward: failure            # the paper's: -1 at failure, else 0
    success: truncated         # 1000 steps (40 s) without failure: the environment's time limit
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
    tau: 0.8                   # gamma = 1 - 0.04 / 0.8 = 0.95, the paper's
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
