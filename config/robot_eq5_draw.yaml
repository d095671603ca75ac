# An overlay on config/robot.yaml (load it after that file: `--params-file robot.yaml --params-file
# robot_eq5_draw.yaml`; `--config robot_eq5_draw` does so): three readings of open choices, each
# measured in docs/REPORT.md ("Remedies for the orbiting actor"). Everything else is robot.yaml's.
#
# Why: with the low-pass filtered exploration, the noise that Eq. 5 multiplies with phi_G is the
# noise of the last second, which has already turned the robot; inside the goal's circle it is
# anti-correlated with phi_G (-0.38), so alpha delta eps phi_G drives w_G negative and the actor
# learns to orbit the goal. Eq. 4 defines eps from a unit Gaussian draw; reading Eq. 5's eps as
# that draw's (the filtered noise still steers the robot) removes the correlation.
actor_critic:
  ros__parameters:
    # open: Eq. 5's epsilon is Eq. 4's, from the unfiltered unit draw (robot.yaml and the group's
    # robot controller: the applied, filtered noise).
    eligibility_noise: draw
    # open: delta = 0 at a trial's last step, as in the group's robot controller (robot.yaml:
    # delta = R - V): arriving at the goal no longer ends the reward stream with a penalty.
    td_terminal: none

mixer:
  ros__parameters:
    # open: a learner alone is not halved by zeta (the group's robot controller; robot.yaml: it is).
    zeta_alone: false
