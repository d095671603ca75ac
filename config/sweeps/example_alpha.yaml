# The actor's learning rate at two values, the combined learner and the actor-critic, over a
# 5 x 9 grid of Fig. 6's initial conditions, 2 runs a point (a few seconds).
base: paper
vary:
  actor_critic.alpha: [0.1, 0.5]
learners: [combined, actor_critic]
inits: {grid: [5, 9]}
runs: 2
