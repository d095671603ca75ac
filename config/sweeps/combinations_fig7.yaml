# The three combinations of ICO and the actor-critic (docs/DESIGN.md, "Combinations") on the
# cart-pole, with the `paper` preset: Fig. 7's two starts, 25 runs each
# (docs/REPORT.md, "Beyond the paper").
base: paper
learners: [combined]
inits: {points: [[1.0, -1.0], [-1.8, -5.0]]}
runs: 25
variants:
  - {label: "parallel (Eq. 10, the paper's)"}
  - {label: "sequential, switch at trial 20", set: {/**.combination: sequential, /**.switch_trial: 20}}
  - {label: "sequential, switch at trial 50", set: {/**.combination: sequential, /**.switch_trial: 50}}
  - {label: "sequential, switch at trial 100", set: {/**.combination: sequential, /**.switch_trial: 100}}
  - {label: "adaptive, reward, eta 0.01", set: {/**.combination: adaptive}}
  - {label: "adaptive, reward, eta 0.1", set: {/**.combination: adaptive, mixer.adapt_rate: 0.1}}
  - {label: "adaptive, reflex, eta 0.01 (departure)", set: {/**.combination: adaptive, mixer.adapt_signal: reflex}}
  - {label: "adaptive, TD error, eta 0.01 (departure)", set: {/**.combination: adaptive, mixer.adapt_signal: td}}
