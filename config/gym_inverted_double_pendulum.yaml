# The combined learner on Gymnasium's InvertedDoublePendulum-v5 (MuJoCo; the gym task): the
# paper's future work, "the double-pendulum scenario". The learners' parameters are the paper's
# cart-pole ones (config/paper.yaml) where the plant allows; what differs is said where it is set.
/**:
  ros__parameters:
    use_sim_time: true
    task: gym
    seed: 1
    use_ico: true
    use_rl: true

gym_sim:
  ros__parameters:
    env_id: InvertedDoublePendulum-v5
    dt: 0.05                   # 5 MuJoCo steps of 0.01 s
    # Its observation is (x, sin th1, sin th2, cos th1, cos th2, x_dot, th1_dot, th2_dot, a
    # constraint force): the inputs are x, the two sines and the three speeds (the cosines
    # repeat the sines near upright, the force is 0). Half ranges: the slider's +-1 m, sines of
    # 0.5, and about the 95th percentile of the speeds under random actions (3 m/s, 6 rad/s).
    inputs: [0, 1, 2, 5, 6, 7]
    input_range: [1.0, 0.5, 0.5, 3.0, 6.0, 6.0]
    # The reflex: either link's sine beyond 0.25 (about 14 deg), signed so that +1 asks to push
    # towards +x, where both links lean at positive angles; the two cancel when they lean apart.
    # A trial ends when the tip sinks to 1 m (about 34 deg of the lower link alone).
    reflex_components: [1, 2]
    reflex_threshold: [0.25, 0.25]
    reflex_gain: [1.0, 1.0]
    action_scale: 1.0          # Box(-1, 1): action = clip(O_COM, -1, 1)
    reward: failure            # the paper's: -1 at failure, else 0
    success: truncated         # 1000 steps (50 s) without failure: the environment's time limit
    max_trials: 200

ico_learner:
  ros__parameters:
    n_inputs: 6
    inputs: scaled
    rho0: [1.0]
    mu: 0.1
    rule: authors
    start_trial: 0

actor_critic:
  ros__parameters:
    n_inputs: 6
    actor_inputs: scaled       # the paper's are raw; scaled keeps one convention for every plant
    critic_inputs: scaled
    alpha: 0.5
    lam: 0.5
    tau: 1.0                   # gamma = 1 - 0.05 / 1.0 = 0.95, the paper's
    xi: 5.0
    v_max: 0.0
    v_min: -1.0
    exploration: doya
    noise_filter: 1.0
    # 3 centres per input on the scaled range; the widths twice the spacing
    critic_counts: [3, 3, 3, 3, 3, 3]
    critic_centres: [-1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0]
    critic_widths: []
    td_terminal: terminal
    start_trial: 0

mixer:
  ros__parameters:
    zeta: 0.5
    zeta_alone: true
