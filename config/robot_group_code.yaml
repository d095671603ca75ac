# An overlay on config/robot.yaml (load it after that file; `--config robot_group_code` does so):
# the mobile robot of Sec. 5.2 with the choices of the group's robot controller and simulation of
# the same months (docs/OPEN_CHOICES.md, "The group's mobile-robot controller") wherever this
# package's world can express them; every other value is robot.yaml's. Departures from that
# controller, each named: its robot's speed is not known here (1.5 m/s chosen so that the goal's
# circle is reached within a trial); its per-step noise reduction near the goal is not modelled
# (noise_decay per goal arrival instead); ICO alone has no exploration noise of its own; its
# critic (a 3 x 3 grid over [-2, 2], or an echo-state network in the same file) is kept as the
# paper's 4 x 4; its Eq. 4 bounds are V_max 50, V_min -50 (here robot.yaml's 50 and 0). Units
# are SI (m, s, rad) unless a name says _deg.
robot_world:
  ros__parameters:
    # open §8, the world of the group's simulation: a 35 m square, the objects 10 m apart on the
    # y axis, the start 15 m away on the x axis.
    arena_size: 35.0         # the group's 35 m playground
    start: [15.0, 0.0]       # the group's start
    start_heading_deg: 180.0 # facing the objects
    heading_range_deg: 60.0  # the group's +-60 deg
    goal: [0.0, 5.0]
    blue: [0.0, -5.0]
    # open §8, D: 1 = near, linear in d; the radii are the group's (its sensor's D is (d / 10)^2).
    sense_range: 10.0        # D = 1 - d / 10 m; the group's sensor gives (d / 10)^2
    reward_d: 0.553          # reward within 4.47 m (the group's D < 0.2 on (d / 10)^2)
    reset_d: 0.827           # the goal reached within 1.73 m (its D < 0.03)
    speed: 1.5               # not known from the group's code (see above)

actor_critic:
  ros__parameters:
    tau: 0.5                 # gamma = 0.98, the group's
    noise_decay: 200.0       # the group's divisor (per goal arrival here)
    exploration_cap: 0.1     # the group's min(0.1, Eq. 4's factor): xi sigma at most 0.5
    td_terminal: none        # the group's delta = 0 at a trial's end
    td_clip: 1.0             # the group's clipping

mixer:
  ros__parameters:
    zeta_alone: false        # a learner alone is not halved (the group's)
