# An overlay on config/paper.yaml (load it after that file: `--params-file paper.yaml --params-file
# paper_range15.yaml`; `--config paper_range15` does so). It changes one choice, the velocity
# input ranges (open §1); everything else is paper.yaml's, the initial-velocity noise included
# (0.1 % of paper.yaml's ranges). Units are SI (m, m/s, rad, rad/s).
cartpole_sim:
  ros__parameters:
    # open §1: half ranges for "scaled onto [-1, 1]"; x and theta from the failure limits.
    # x_dot and theta_dot at 1.5 m/s and 1.5 rad/s instead of the authors' program's 3.5 and 2.0
    # (paper.yaml), so the clipped velocity inputs saturate sooner. Chosen after a scan of the
    # ICO-alone area over open choices (docs/REPORT.md, "The ICO area and the open choices"): it
    # is one reading of an unstated range, not the paper's known value.
    input_range: [2.4, 1.5, 0.20943951023931956, 1.5]
