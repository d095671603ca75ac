"""The robot's sections of the experiment schema (Sec. 5.2: the simulator, and the bridge to a
real base), their live parameters and the arena's checks."""
import math

from ...param_spec import SIM_PROTOCOL, ConfigError, _p

SECTIONS = {
    "robot_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.01, "Simulator step [s] (pymunk).", lo=0.0, hi=1.0, lo_open=True),
        _p("ir_range", "float", 1.0, "IR sensors see this far beyond the body [m]: reading -1 (nothing) to "
           "+1 (touching).", lo=0.0, hi=100.0, lo_open=True),
        _p("interface", "str", "protocol", "protocol: the simulator of the learners' step protocol (observation, "
           "command, trials); base: a differential-drive base only, as a Gazebo diff-drive robot is (cmd_vel in; odom, "
           "scan and /clock out on a timer at real_time_factor; a reset service), which base_bridge drives.",
           choices=("protocol", "base")),
        _p("cmd_vel_type", "str", "twist", "interface base: the type it takes on cmd_vel, geometry_msgs/msg/Twist "
           "(twist) or TwistStamped (twist_stamped, as ros2_control's diff_drive_controller and TurtleBot3 take "
           "since Jazzy).", choices=("twist", "twist_stamped")),
    ],
    # The task's world and its trials (arena, start, objects, sensing, drive, success test):
    # a section of its own, which robot_sim and base_bridge both hold (JOINED), so that it is
    # the same place whichever of them runs.
    "robot_world": [
        _p("arena_size", "float", 6.0, "Side of the square arena [m], centred on the origin.", lo=0.0, hi=1e3,
           lo_open=True),
        _p("start", "float_array", [0.0, -2.0], "Start and reset point (x, y) [m].", lo=-1e3, hi=1e3, length=2, slot=("W_SX", "W_SY")),
        _p("start_heading_deg", "float", 90.0, "Mean start heading, counter-clockwise from +x [deg].",
           lo=-360.0, hi=360.0, slot="W_HEAD"),
        _p("heading_range_deg", "float", 45.0, "Start heading drawn uniformly within +-this of the mean [deg].",
           lo=0.0, hi=180.0, slot="W_HRANGE"),
        _p("goal", "float_array", [-1.4, 1.2], "Green object (the goal), centre (x, y) [m].", lo=-1e3, hi=1e3,
           length=2, slot=("W_GX", "W_GY")),
        _p("blue", "float_array", [1.4, 1.2], "Blue object (undesired), centre (x, y) [m].", lo=-1e3, hi=1e3,
           length=2, slot=("W_BX", "W_BY")),
        _p("object_radius", "float", 0.15, "Radius of the objects as drawn [m] (they are sensed, not collided "
           "with).", lo=0.0, hi=100.0, lo_open=True),
        _p("sense_range", "float", 4.0, "D = 1 - distance / sense_range, clipped to [0, 1] (1 = near) [m].",
           lo=0.0, hi=1e3, lo_open=True, slot="W_SENSE"),
        _p("reward_d", "float", 0.7, "Reward and reflex inside an object's circle, D > reward_d.", lo=0.0, hi=1.0,
           lo_open=True, slot="W_REWARD_D"),
        _p("reward_mode", "str", "inside", "R = +1 (green) / -1 (blue) at every step inside a circle, or only "
           "on the step that enters it.", choices=("inside", "entry"), slot="W_REWARD_MODE"),
        _p("reset_d", "float", 0.95, "The trial ends at an object when D > reset_d.", lo=0.0, hi=1.0, lo_open=True, slot="W_RESET_D"),
        _p("speed", "float", 0.4, "Constant forward speed [m/s].", lo=0.0, hi=100.0, lo_open=True, slot="W_SPEED"),
        _p("wheel_base", "float", 0.4, "Distance between the wheels [m]; yaw rate = -4 speed u / wheel_base.",
           lo=0.0, hi=100.0, lo_open=True, slot="W_BASE"),
        _p("command_clip", "float", 1.0, "The steering command u = O_COM is clipped to +-this.", lo=0.0, hi=100.0,
           lo_open=True, slot="W_UCLIP"),
        _p("robot_radius", "float", 0.2, "Radius of the robot's body (the collision disc) [m].", lo=0.0, hi=100.0,
           lo_open=True, slot="W_RADIUS"),
        _p("reflex_gain", "float", 1.0, "Reflex x0 = reflex_gain * phi [rad] inside the object's circle.",
           lo=0.0, hi=1e3, lo_open=True, slot="W_REFLEX_GAIN"),
        _p("max_trial_time", "float", 15.0, "A trial ends after this long [s].", lo=0.0, hi=1e5, lo_open=True),
        _p("max_trials", "int", 200, "Learning trials per run at most.", lo=1, slot="W_MAX_TRIALS"),
        _p("check_headings_deg", "float_array", [-45.0, -22.5, 0.0, 22.5, 45.0], "Success test: from the start, "
           "at these headings relative to the mean, with exploration and learning off, the robot must reach the "
           "goal every time.", lo=-180.0, hi=180.0),
        _p("check_after", "str", "goal", "When the success test runs: after a learning trial that reached the "
           "goal, after every trial, or never.", choices=("goal", "every", "never"), slot="W_CHECK_AFTER"),
        _p("success_test", "str", "check_trials", "How success is judged: check_trials (from the fixed "
           "check_headings_deg with exploration and learning off, by check_after) or learning_trials "
           "(success_streak learning trials in a row, from their random headings with exploration on, reach "
           "the goal; no check trials run).", choices=("check_trials", "learning_trials"), slot="W_SUCCESS_TEST"),
        _p("success_streak", "int", 5, "learning_trials: the goal arrivals in a row that pass.", lo=1, hi=10000,
           slot="W_STREAK"),
        _p("stop_on_success", "bool", True, "The run ends when the success test passes (false: it goes on to "
           "max_trials and records the first pass).", slot="W_STOP"),
    ],
    # base_bridge: the learners on a base's standard topics (odom, scan, cmd_vel); the world (goal,
    # blue, start, sensing, drive) is robot_world's section.
    "base_bridge": [
        _p("rate", "float", 0.0, "Observations a second, each from the latest odom [Hz]; 0: 1 / robot_sim.dt.",
           lo=0.0, hi=1e4),
        _p("max_linear", "float", 1.0, "cmd_vel's linear.x is clipped to +-this [m/s].", lo=0.0, hi=100.0, lo_open=True),
        _p("max_angular", "float", 4.0, "cmd_vel's angular.z is clipped to +-this [rad/s].", lo=0.0, hi=100.0,
           lo_open=True),
        _p("odom_timeout", "float", 0.5, "No odom for this long [s, wall time]: a zero Twist, a warning, and the "
           "trial paused until odom returns.", lo=0.0, hi=3600.0, lo_open=True),
        _p("reset_service", "str", "robot_sim/reset", "The service that puts the base back at robot_sim.start after a "
           "trial (relative to the namespace; Gazebo: /reset_world).",),
        _p("reset_type", "str", "trigger", "Its type: std_srvs/srv/Trigger or std_srvs/srv/Empty.",
           choices=("trigger", "empty")),
        _p("reset_tolerance", "float", 0.05, "The base is back at the start when its odom is within this of "
           "robot_sim.start [m].", lo=0.0, hi=100.0, lo_open=True),
        _p("start_heading", "str", "reset", "A learning trial starts at the heading the reset gave (reset) or turns "
           "in place to one drawn as robot_sim draws it (draw; for a reset that always gives one heading). Check "
           "trials always turn to their fixed headings.", choices=("reset", "draw")),
        _p("heading_tolerance_deg", "float", 2.0, "A turn to the start heading ends within this [deg].", lo=0.0,
           hi=180.0, lo_open=True),
        _p("turn_gain", "float", 3.0, "The turn's angular velocity per radian of heading error [1/s].", lo=0.0,
           hi=1e3, lo_open=True),
        _p("wall_source", "str", "arena", "A trial ends at a wall: from robot_sim's arena and the odom pose (arena), "
           "from scan's nearest range (scan), or never (none).", choices=("arena", "scan", "none")),
        _p("scan_margin", "float", 0.02, "wall_source scan: a wall is touched when a range is below robot_radius + this "
           "[m].", lo=0.0, hi=100.0),
        _p("cmd_vel_type", "str", "auto", "cmd_vel's type: geometry_msgs/msg/Twist (twist), TwistStamped "
           "(twist_stamped), or the type the base's subscriber on cmd_vel takes (auto: the bridge waits for one).",
           choices=("auto", "twist", "twist_stamped")),
        _p("frame_id", "str", "base_link", "TwistStamped's header.frame_id (its stamp: the node's clock, sim time "
           "under use_sim_time)."),
        _p("latency_file", "str", "", "The time from each odom used to the cmd_vel of its command [s] is written here "
           "(npz) on shutdown; empty: not kept."),
    ],
}
# The sections a node holds beside its own: it declares their parameters, and a file's key for the
# node reaches them (config.JOINED).
JOINED = {"robot_sim": ("robot_world",), "base_bridge": ("robot_world",)}
LIVE = {
    "robot_sim": {"command_timeout", "state_every", "clock_every"},
    "base_bridge": {"max_linear", "max_angular", "odom_timeout", "turn_gain"},
}


def check(cfg):
    """The arena's geometry: objects and start inside, reward circles apart, start outside both."""
    src, r = cfg.source, cfg["robot_world"]
    half = 0.5 * r["arena_size"]
    circle = (1.0 - r["reward_d"]) * r["sense_range"]
    reach = (1.0 - r["reset_d"]) * r["sense_range"]
    if not r["reset_d"] > r["reward_d"]:
        raise ConfigError(f"{src}: robot_world.reset_d: must be greater than reward_d (the reset lies inside the "
                          "reward circle)")
    for key in ("start", "goal", "blue"):
        x, y = r[key]
        margin = r["robot_radius"] if key == "start" else r["object_radius"]
        if abs(x) + margin > half or abs(y) + margin > half:
            raise ConfigError(f"{src}: robot_world.{key}: ({x}, {y}) is outside the arena "
                              f"(+-{half} m, less the {'robot' if key == 'start' else 'object'}'s radius)")
    (gx, gy), (bx, by), (sx, sy) = r["goal"], r["blue"], r["start"]
    if math.hypot(gx - bx, gy - by) <= 2.0 * circle:
        raise ConfigError(f"{src}: robot_world.goal / blue: the reward circles (radius {circle:.3g} m = "
                          f"(1 - reward_d) sense_range) overlap; the objects are {math.hypot(gx - bx, gy - by):.3g} m apart")
    for key, (ox, oy) in (("goal", r["goal"]), ("blue", r["blue"])):
        if math.hypot(ox - sx, oy - sy) <= circle:
            raise ConfigError(f"{src}: robot_world.start: inside the {key} object's reward circle")
    if reach < 0.5 * r["robot_radius"]:
        raise ConfigError(f"{src}: robot_world.reset_d: the reset radius {(reach):.3g} m is too small to reach")
    if not r["check_headings_deg"] and r["check_after"] != "never":
        raise ConfigError(f"{src}: robot_world.check_headings_deg: the success test needs at least one heading")
