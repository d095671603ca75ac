# scripts/bench_dask.py's sweep: two actor learning rates, the combined learner, the 13 x 25
# Fig. 6 grid, 6 runs a point (1,950 runs a variant; about a minute on 2 cores).
base: paper
vary:
  actor_critic.alpha: [0.4, 0.5]
learners: [combined]
inits: {grid: [13, 25]}
runs: 6
