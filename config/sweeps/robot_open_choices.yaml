# The robot task's open choices, one at a time against the `robot` preset (docs/REPORT.md):
# Fig. 14's success rates, trials to success and the combined learner's weight ratio, 200 runs
# per learner and variant.
base: robot
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "`robot` (config/robot.yaml)"
  - label: "success test only after a goal arrival"
    set: {"robot_sim.check_after": "goal"}
  - label: "td_terminal: absorbing"
    set: {"actor_critic.td_terminal": "absorbing"}
  - label: "td_terminal: bootstrap"
    set: {"actor_critic.td_terminal": "bootstrap"}
  - label: "reward_mode: entry"
    set: {"robot_sim.reward_mode": "entry"}
  - label: "noise_decay: 200 (the group's code)"
    set: {"actor_critic.noise_decay": 200.0}
  - label: "noise_decay: 5"
    set: {"actor_critic.noise_decay": 5.0}
  - label: "ICO threshold 0.3 rad"
    set: {"ico_learner.threshold": 0.3}
  - label: "wheel_base 0.8 m (half the turn rate)"
    set: {"robot_sim.wheel_base": 0.8}
  - label: "actor on phi / pi"
    set: {"actor_critic.actor_inputs": "scaled"}
  - label: "arena 8 m"
    set: {"robot_sim.arena_size": 8.0}
