# The ICO-alone Fig. 6 area under the cart-pole task's open choices, one change at a time to the
# `paper` preset (docs/REPORT.md, "The ICO area and the open choices"): 13 theta x 25 x, 3 runs
# a point, about 4 minutes on 2 cores.
base: paper
learners: [ico]
inits: {grid: [13, 25]}
runs: 3
variants:
  - {label: "the `paper` preset (3.5 m/s, 2.0 rad/s)"}
  - {label: "μ = 0.01", set: {ico_learner.mu: 0.01}}
  - {label: "μ = 0.5", set: {ico_learner.mu: 0.5}}
  - {label: "μ = 1.0", set: {ico_learner.mu: 1.0}}
  - {label: "inputs raw (not scaled)", set: {ico_learner.inputs: raw}}
  - {label: "scaled inputs not clipped", set: {cartpole_sim.input_clip: false}}
  - {label: "ẋ, θ̇ half ranges 1.0 m/s, 1.0 rad/s", set: {cartpole_sim.input_range: [2.4, 1.0, 0.20943951023931956, 1.0]}}
  - {label: "ẋ, θ̇ half ranges 1.5 m/s, 1.5 rad/s (`paper_range15`)", set: {cartpole_sim.input_range: [2.4, 1.5, 0.20943951023931956, 1.5]}}
  - {label: "ẋ, θ̇ half ranges 2.0 m/s, 2.0 rad/s", set: {cartpole_sim.input_range: [2.4, 2.0, 0.20943951023931956, 2.0]}}
  - {label: "ẋ, θ̇ half ranges 2.5 m/s, 2.0 rad/s", set: {cartpole_sim.input_range: [2.4, 2.5, 0.20943951023931956, 2.0]}}
  - {label: "ẋ, θ̇ half ranges 3.5 m/s, 1.5 rad/s", set: {cartpole_sim.input_range: [2.4, 3.5, 0.20943951023931956, 1.5]}}
  - {label: "ẋ, θ̇ half ranges 1.5 m/s, 2.0 rad/s", set: {cartpole_sim.input_range: [2.4, 1.5, 0.20943951023931956, 2.0]}}
  - {label: "reflex at 2.2 m, 10°", set: {cartpole_sim.reflex_x: 2.2, cartpole_sim.reflex_theta_deg: 10.0}}
  - {label: "no friction", set: {cartpole_sim.friction: false}}
  - {label: "initial velocities drawn every trial", set: {cartpole_sim.init_noise_per_trial: true}}
  - {label: "initial velocity noise x10", set: {cartpole_sim.init_noise_xdot: 0.07, cartpole_sim.init_noise_thetadot: 0.04}}
  - {label: "at most 100 trials", set: {cartpole_sim.max_trials: 100}}
