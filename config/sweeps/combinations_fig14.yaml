# The three combinations on the robot, with the recommended robot preset `robot_eq5_draw`:
# Fig. 14's success rate, trials to success and weight ratio of the combined learner, 200 runs each
# (docs/REPORT.md, "Beyond the paper"). The switch counts check trials, as start_trial does.
base: robot_eq5_draw
learners: [combined]
runs: 200
variants:
  - {label: "parallel (Eq. 10, the paper's)"}
  - {label: "sequential, switch at trial 20", set: {/**.combination: sequential, /**.switch_trial: 20}}
  - {label: "sequential, switch at trial 60", set: {/**.combination: sequential, /**.switch_trial: 60}}
  - {label: "adaptive, reward, eta 0.01", set: {/**.combination: adaptive}}
  - {label: "adaptive, reward, eta 0.1", set: {/**.combination: adaptive, mixer.adapt_rate: 0.1}}
  - {label: "adaptive, reflex, eta 0.01 (departure)", set: {/**.combination: adaptive, mixer.adapt_signal: reflex}}
  - {label: "adaptive, TD error, eta 0.01 (departure)", set: {/**.combination: adaptive, mixer.adapt_signal: td}}
