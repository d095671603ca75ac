# The low-pass exploration noise's two effects apart: its small amplitude and its correlation
# with phi (the filter's output sd per unit draw is (0.01 / 1.99)^0.5 = 0.071); 200 runs each.
base: robot
learners: [combined, actor_critic, ico]
runs: 200
variants:
  - label: "low-pass (the preset)"
  - label: "white"
    set: {"actor_critic.noise_filter": 1.0}
  - label: "white, at the filter's amplitude (ξ = 5 · 0.071)"
    set: {"actor_critic.noise_filter": 1.0, "actor_critic.xi": 0.354440602504168}
  - label: "low-pass, at white noise's amplitude (ξ = 5 / 0.071)"
    set: {"actor_critic.xi": 70.53367989832941}
