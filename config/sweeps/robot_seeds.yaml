# The robot's orderings over four noise seeds (50 runs each; with the 200 runs of seed 1 in
# docs/results/robot/fig14_eq5_draw): does the ordering of Fig. 14 hold beyond one seed?
base: robot_eq5_draw
learners: [combined, actor_critic, ico]
runs: 50
variants:
  - {label: "seed 1", set: {"/**.seed": 1}}
  - {label: "seed 1001", set: {"/**.seed": 1001}}
  - {label: "seed 2002", set: {"/**.seed": 2002}}
  - {label: "seed 3003", set: {"/**.seed": 3003}}
