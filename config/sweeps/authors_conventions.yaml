# The two conventions of the authors' program that the preset gained (docs/REPORT.md, "The
# authors'-code preset"), each taken back in turn, on the reduced Fig. 6 grid: ICO's reflex seen
# after the step (the paper's Table 1) instead of before it, and the critic's grid kept fixed
# instead of growing. The preset itself is `dual-learner fig6 --config authors_code --grid 13 25
# --runs 5` (docs/results/fig6_authors_13x25x5/).
base: authors_code
learners: [combined, actor_critic, ico]
inits: {grid: [13, 25]}
runs: 5
variants:
  - label: "reflex after the step"
    set: {"ico_learner.reflex_timing": after_step}
  - label: "fixed critic grid"
    set: {"actor_critic.add_bases": false}
  - label: "both: the preset before this round"
    set: {"ico_learner.reflex_timing": after_step, "actor_critic.add_bases": false}
