# scripts/bench_dask.py's sweep: four actor learning rates, the combined learner, the 13 x 25
# Fig. 6 grid, 10 runs a point (3,250 runs a variant; about two minutes on 2 cores).
base: paper
vary:
  actor_critic.alpha: [0.3, 0.4, 0.5, 0.6]
learners: [combined]
inits: {grid: [13, 25]}
runs: 10
