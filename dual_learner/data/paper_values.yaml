# The paper's numbers and statements that a rerun is checked against (dual_learner/report.py), each
# with where in the paper it stands (Manoonpong, Kolodziejski, Woergoetter, Morimoto 2013, Adv.
# Complex Systems 16) and the rule of its verdict. `path` is read from the experiment's
# summary.json; `kind`:
#   number: reproduced when |ours - paper| <= tolerance, else not reproduced;
#   below / above: ours < paper / ours > paper;
#   holds: the statement holds (`expect`: the values given; `at_least`: each value at least that);
#   order: the values of `paths` in the order given, each larger than the next (`direction:
#     increasing`: each smaller). With `test`, an order rests on the runs behind it: each two
#     neighbouring values are compared by a two-sided test, `shares` (Fisher's exact test of the
#     success shares of the per-run lists in `samples`, None for a run without success), `trials`
#     (Mann-Whitney of the successful runs' trials in `samples`) or `points` (Fisher's exact test of
#     the Fig. 6 grid points counted by each percentage), the p-values Holm-adjusted over all the
#     tests of the experiment, level 0.05 (report.LEVEL). Reproduced when every pair differs
#     significantly in the order claimed (and, with `margin`, the larger value is at least margin
#     times the smaller: "far fewer"); not reproduced when a pair differs significantly the other
#     way, or every pair differs as claimed but short of the margin; otherwise "not shown at this
#     scale" (a tie at this number of runs).
- id: fig6_combined_any
  experiment: fig6
  where: "Sec. 5.1, Fig. 6a: the combined learner balances for about 96 % of the initial conditions"
  path: learners.combined.areas_percent.any_success
  paper: 96
  tolerance: 5
  unit: "% (points with any success; docs/OPEN_CHOICES.md §7)"
- id: fig6_actor_critic_any
  experiment: fig6
  where: "Sec. 5.1, Fig. 6b: the actor-critic alone, about 91 %"
  path: learners.actor_critic.areas_percent.any_success
  paper: 91
  tolerance: 5
  unit: "% (points with any success)"
- id: fig6_ico_any
  experiment: fig6
  where: "Sec. 5.1, Fig. 6c: ICO alone, about 75 %"
  path: learners.ico.areas_percent.any_success
  paper: 75
  tolerance: 5
  unit: "% (points with any success)"
- id: fig6_combined_mean
  experiment: fig6
  where: "Sec. 5.1, Fig. 6a, under the mean success rate"
  path: learners.combined.areas_percent.mean_rate
  paper: 96
  tolerance: 5
  unit: "% (mean success rate over the grid)"
- id: fig6_actor_critic_mean
  experiment: fig6
  where: "Sec. 5.1, Fig. 6b, under the mean success rate"
  path: learners.actor_critic.areas_percent.mean_rate
  paper: 91
  tolerance: 5
  unit: "% (mean success rate)"
- id: fig6_ico_mean
  experiment: fig6
  where: "Sec. 5.1, Fig. 6c, under the mean success rate"
  path: learners.ico.areas_percent.mean_rate
  paper: 75
  tolerance: 5
  unit: "% (mean success rate)"
- id: fig6_order
  experiment: fig6
  where: "Sec. 5.1: combinatorial learning was the best, then the actor-critic, then ICO"
  kind: order
  test: points
  paths: [learners.combined.areas_percent.any_success, learners.actor_critic.areas_percent.any_success,
          learners.ico.areas_percent.any_success]
- id: fig7a_all_succeed
  experiment: fig7
  where: "Sec. 5.1, Fig. 7a: at (1.0 m, -1 deg) all three learners succeed"
  kind: holds
  paths: [points.a_noncritical.learners.combined.success_rate, points.a_noncritical.learners.actor_critic.success_rate,
          points.a_noncritical.learners.ico.success_rate]
  at_least: 0.9
- id: fig7a_order
  experiment: fig7
  where: "Sec. 5.1, Fig. 7a: ICO is fastest, the combined learner second, the actor-critic slowest (mean trials)"
  kind: order
  direction: increasing
  test: trials
  paths: [points.a_noncritical.learners.ico.mean_trials_to_success,
          points.a_noncritical.learners.combined.mean_trials_to_success,
          points.a_noncritical.learners.actor_critic.mean_trials_to_success]
  samples: [points.a_noncritical.learners.ico.trials_to_success,
            points.a_noncritical.learners.combined.trials_to_success,
            points.a_noncritical.learners.actor_critic.trials_to_success]
- id: fig7b_ico_fails
  experiment: fig7
  where: "Sec. 5.1, Fig. 7b: at (-1.8 m, -5 deg) ICO alone fails"
  kind: below
  path: points.b_critical.learners.ico.success_rate
  paper: 0.5
  unit: "success share"
- id: fig7b_combined_faster
  experiment: fig7
  where: "Sec. 5.1, Fig. 7b: the combined learner needs fewer trials than the actor-critic"
  kind: order
  direction: increasing
  test: trials
  paths: [points.b_critical.learners.combined.mean_trials_to_success,
          points.b_critical.learners.actor_critic.mean_trials_to_success]
  samples: [points.b_critical.learners.combined.trials_to_success,
            points.b_critical.learners.actor_critic.trials_to_success]
- id: fig8_converges
  experiment: fig8
  where: "Sec. 5.1, Fig. 8: at (2.1 m, 11 deg) the combined learner's weights converge after about 70 trials"
  path: learners.combined.converged_after.trial
  paper: 70
  tolerance: 35
  unit: trials
- id: fig8_ico_diverges
  experiment: fig8
  where: "Sec. 5.1, Fig. 8a: ICO alone never succeeds there, its weights grow"
  kind: holds
  expect: {learners.ico.status: trial_limit}
- id: fig9_balanced
  experiment: fig9
  where: "Sec. 5.1, Fig. 9: with both parts of the converged weights the pole is balanced"
  kind: holds
  expect: {cases.fig9_both.balanced: true}
- id: fig10_falls_negative
  experiment: fig9
  where: "Sec. 5.1, Fig. 10: the ICO part alone: a strong positive force, the pole falls to -12 deg"
  kind: below
  path: cases.fig10_rho_only.fail_theta_deg
  paper: -12
  unit: deg
- id: fig10_force_positive
  experiment: fig9
  where: "Sec. 5.1, Fig. 10: the ICO part alone pushes with a strong positive force"
  kind: above
  path: cases.fig10_rho_only.initial_force_N
  paper: 0
  unit: N (the first force)
- id: fig11_falls_positive
  experiment: fig9
  where: "Sec. 5.1, Fig. 11: the actor part alone: the pole falls to +12 deg"
  kind: above
  path: cases.fig11_w_only.fail_theta_deg
  paper: 12
  unit: deg
- id: fig11_force_negative
  experiment: fig9
  where: "Sec. 5.1, Fig. 11: the actor part alone pushes with a strong negative force"
  kind: below
  path: cases.fig11_w_only.initial_force_N
  paper: 0
  unit: N (the first force)
- id: fig12_both_converge
  experiment: fig12
  where: "Sec. 5.1, Fig. 12: one learner started 100 trials after the other still ends in convergence"
  kind: holds
  expect: {orders.rl_first_ico_after.status: success, orders.ico_first_rl_after.status: success}
- id: fig14_order
  experiment: fig14
  where: "Sec. 5.2, Fig. 14: success rate: combinatorial highest, actor-critic lower, ICO lowest"
  kind: order
  test: shares
  paths: [learners.combined.success_rate, learners.actor_critic.success_rate, learners.ico.success_rate]
  samples: [learners.combined.trials_to_success, learners.actor_critic.trials_to_success,
            learners.ico.trials_to_success]
- id: fig14_trials_combined
  experiment: fig14
  where: "Sec. 5.2, Fig. 14: trials to success: the combined learner far fewer than the actor-critic (medians)"
  kind: order
  direction: increasing
  test: trials
  margin: 1.5  # "far fewer": the actor-critic's median at least 1.5 times the combined learner's
  paths: [learners.combined.trials_to_success_quartiles.1, learners.actor_critic.trials_to_success_quartiles.1]
  samples: [learners.combined.trials_to_success, learners.actor_critic.trials_to_success]
- id: fig14_trials_ico
  experiment: fig14
  where: "Sec. 5.2, Fig. 14: trials to success: ICO far fewer than the actor-critic (medians)"
  kind: order
  direction: increasing
  test: trials
  margin: 1.5  # "far fewer": the actor-critic's median at least 1.5 times ICO's
  paths: [learners.ico.trials_to_success_quartiles.1, learners.actor_critic.trials_to_success_quartiles.1]
  samples: [learners.ico.trials_to_success, learners.actor_critic.trials_to_success]
- id: fig14_ratio
  experiment: fig14
  where: "Sec. 5.2: the converged weights give (rho_G + w_G) / (rho_B + w_B) = 2.9 +- 0.6 across runs"
  path: learners.combined.weight_ratio.median
  paper: 2.9
  tolerance: 0.6
  unit: "(the median over the successful combined runs)"
- id: fig15_combined_converges
  experiment: fig15
  where: "Sec. 5.2, Fig. 15: with combinatorial learning the weights converge and the robot approaches the goal"
  kind: holds
  expect: {fig15.learners.combined.status: success}
- id: fig17_both_reach_goal
  experiment: fig15
  where: "Sec. 5.2, Fig. 17c: with both parts' weights at about 3e4 steps the robot always moves to the goal"
  kind: holds
  paths: [fig17_20.states.fig17_3e4_steps.controllers.all weights.goal_rate]
  at_least: 1.0
  unit: (the share of 11 headings in ±45° reaching the goal)
- id: fig17_actor_alone_sometimes_not
  experiment: fig15
  where: "Sec. 5.2, Fig. 17d: with the actor's weights alone it sometimes goes to blue or straight on"
  kind: below
  path: fig17_20.states.fig17_3e4_steps.controllers.ICO zeroed (actor alone).goal_rate
  paper: 1.0
  unit: (the share of headings reaching the goal)
- id: fig20_all_weights_reach_goal
  experiment: fig15
  where: "Sec. 5.2, Fig. 20a: the printed weights (0.245, 0.036, 0.224, 0.117) reach the goal from every heading"
  kind: holds
  paths: [fig17_20.states.paper_fig20_weights.controllers.all weights.goal_rate]
  at_least: 1.0
  unit: (the share of headings)
- id: fig20_shortest_vs_ico
  experiment: fig15
  where: "Sec. 5.2, Fig. 20: all weights give shorter paths than ICO's weights alone (the printed weights)"
  kind: order
  paths: ["fig17_20.states.paper_fig20_weights.controllers.actor zeroed (ICO alone).mean_path_s_to_goal",
          "fig17_20.states.paper_fig20_weights.controllers.all weights.mean_path_s_to_goal"]
  unit: (mean time to the goal [s])
- id: fig20_shortest_vs_actor
  experiment: fig15
  where: "Sec. 5.2, Fig. 20: all weights give shorter paths than the actor's weights alone (the printed weights)"
  kind: order
  paths: ["fig17_20.states.paper_fig20_weights.controllers.ICO zeroed (actor alone).mean_path_s_to_goal",
          "fig17_20.states.paper_fig20_weights.controllers.all weights.mean_path_s_to_goal"]
  unit: (mean time to the goal [s])
