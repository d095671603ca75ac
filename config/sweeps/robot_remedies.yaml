# Remedies for the orbiting actor of the `robot` preset (docs/REPORT.md, "Remedies scanned"):
# readings of open choices first, then departures from the text; 200 runs per learner and variant.
base: robot
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "`robot`"
  - label: "reading: filter constant 0.05"
    set: {"actor_critic.noise_filter": 0.05}
  - label: "reading: filter constant 0.2"
    set: {"actor_critic.noise_filter": 0.2}
  - label: "reading: Eq. 5's ε from the draw"
    set: {"actor_critic.eligibility_noise": "draw"}
  - label: "reading: δ = 0 at a trial's end"
    set: {"actor_critic.td_terminal": "none"}
  - label: "reading: the draw and the 0.39 reset radius"
    set: {"robot_sim.reset_d": 0.883, "actor_critic.eligibility_noise": "draw"}
  - label: "reading: the draw and δ = 0 at the end"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none"}
  - label: "… and a lone learner not halved (`robot_eq5_draw`)"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none", "mixer.zeta_alone": false}
  - label: "… the draw, δ = 0, and noise_decay 200"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none", "actor_critic.noise_decay": 200.0}
  - label: "… the draw, δ = 0, and the 0.39 reset radius"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none", "robot_sim.reset_d": 0.883}
  - label: "… the draw, δ = 0, and filter constant 0.2"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none", "actor_critic.noise_filter": 0.2}
  - label: "… the draw, δ = 0, and γ 0.98 with δ clipped"
    set: {"actor_critic.eligibility_noise": "draw", "actor_critic.td_terminal": "none", "actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0}
  - label: "departure: exploration capped at 0.5 (`exploration_cap: 0.1`, the group's)"
    set: {"actor_critic.exploration_cap": 0.1}
  - label: "departure: the group's 3 × 3 critic on [−2, 2] (width 1)"
    set: {"actor_critic.critic_counts": [3, 3], "actor_critic.critic_centres": [-2.0, 0.0, 2.0, -2.0, 0.0, 2.0], "actor_critic.critic_widths": [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
  - label: "departure: the group's controller (reset radius, γ 0.98, δ clipped, ±60° starts, noise_decay 200, a lone learner not halved, cap, δ = 0 at the end, 3 × 3 critic)"
    set: {"robot_sim.reset_d": 0.883, "mixer.zeta_alone": false, "actor_critic.tau": 0.5, "actor_critic.td_clip": 1.0, "robot_sim.heading_range_deg": 60.0, "actor_critic.noise_decay": 200.0, "actor_critic.exploration_cap": 0.1, "actor_critic.td_terminal": "none", "actor_critic.critic_counts": [3, 3], "actor_critic.critic_centres": [-2.0, 0.0, 2.0, -2.0, 0.0, 2.0], "actor_critic.critic_widths": [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
