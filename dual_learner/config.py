"""Experiment files: ROS 2 parameter YAML (`node: ros__parameters: {...}`), read by the nodes and
by the batch engine alike. One schema names every parameter, its type, range and meaning; the
nodes declare their ROS parameters from it, and `load` refuses a bad file before any work starts.
"""
import math
import os
import re
from dataclasses import dataclass, field

import yaml

WILDCARD = "/**"

# Centres on the boxes of Barto, Sutton & Anderson (1983) in SI units: box midpoints for x
# (split at +-0.8 m) and theta (split at 0, +-1, +-6 deg); the open-ended outer boxes of x_dot and
# theta_dot have their centres at +-2.333 m/s and +-1.333 rad/s (config/paper.yaml says why).
BOXES_CENTRES = [-1.6, 0.0, 1.6,
                 -2.333333333, 0.0, 2.333333333,
                 -0.157079632679, -0.06108652382, -0.00872664626, 0.00872664626, 0.06108652382, 0.157079632679,
                 -1.333333333, 0.0, 1.333333333]


class ConfigError(ValueError):
    """A bad experiment file; the message names the file and the key."""


@dataclass(frozen=True)
class Param:
    name: str
    kind: str  # float, int, bool, str, float_array, int_array
    default: object
    description: str
    lo: float = None
    hi: float = None
    lo_open: bool = False
    choices: tuple = ()
    length: int = None  # exact length for arrays, if fixed
    # Its slot (or, for an array, slots) in the kernels' packed vectors (params.py): P, or the
    # robot's world vector W for names that begin with W_. None: not packed as it is.
    slot: object = None


def _p(*a, **k):
    return Param(*a, **k)


COMMON = [
    _p("use_sim_time", "bool", True, "Nodes take their time from /clock (the simulator's)."),
    _p("seed", "int", 1, "Seed of the counter-based noise (exploration and initial state).", lo=0),
    _p("run", "int", 0, "Index of the learning run; with seed it selects the noise streams.", lo=0),
    # Which learners run: every node must agree, so these belong in the /** section.
    _p("use_ico", "bool", True, "The ICO learner runs and O_ICO enters the mix."),
    _p("use_rl", "bool", True, "The actor-critic learner runs and O_RL enters the mix."),
    _p("task", "str", "cartpole", "The plant: cartpole (Sec. 5.1, section cartpole_sim) or robot (Sec. 5.2, "
       "section robot_sim).", choices=("cartpole", "robot")),
    # How the two learners combine; the learners act on it too, so every node must agree.
    _p("combination", "str", "parallel", "parallel: O_COM = zeta (O_ICO + O_RL) (Eq. 10); sequential: ICO alone "
       "until switch_trial, then the actor-critic alone from ICO's weights (Sec. 4, Fig. 3); adaptive: "
       "O_COM = zeta_ICO O_ICO + zeta_RL O_RL with weights learned from a signal (Sec. 6; mixer.adapt_*).",
       choices=("parallel", "sequential", "adaptive")),
    _p("switch_trial", "int", 50, "sequential: the trial (0-based, counted as start_trial counts) from which the "
       "actor-critic takes over, its actor weights mapped from ICO's (docs/DESIGN.md); ICO stops there.", lo=1),
]
SHARED = ("use_ico", "use_rl", "seed", "run", "task", "combination", "switch_trial")
SIM_SECTIONS = {"cartpole": "cartpole_sim", "robot": "robot_sim"}

# The simulator-node protocol, the same for both plants.
SIM_PROTOCOL = [
        _p("mode", "str", "lockstep", "lockstep: step when the command of the current step arrives; "
           "free: step on a timer with the latest command.", choices=("lockstep", "free")),
        _p("real_time_factor", "float", 1.0, "Free-running speed relative to real time.", lo=0.0, hi=1e4, lo_open=True),
        _p("command_timeout", "float", 1.0, "Lockstep: re-send the observation after this long without a "
           "command [s].", lo=0.0, hi=3600.0, lo_open=True),
        _p("shutdown_on_done", "bool", True, "The graph shuts down when the run has ended: the simulator, "
           "and the learners and the mixer on its run summary (false: all stay up)."),
        _p("shutdown_delay", "float", 2.0, "Seconds the node stays up after the run, so that late subscribers "
           "still get the kept summaries.", lo=0.0, hi=3600.0),
        _p("trace_file", "str", "", "At the end of the run, the last trial's states and commands (per step) are "
           "written here (npz, atomically); empty: not kept."),
        _p("state_every", "int", 1, "Publish the plant's state (joint_states; odom and ir for the robot) every this many "
           "steps (and at every trial's last "
           "step).", lo=1, hi=100000),
        _p("wait_subscribers", "int", 0, "Before its first step the simulator waits until trial_summary has this many "
           "matched subscribers (a recorder, the test harness): nothing of the run is missed.", lo=0, hi=1000),
        _p("run_summary_file", "str", "", "The run summary is also written here (JSON, atomically) when the run ends; "
           "empty: not written."),
        _p("clock_every", "int", 10, "Publish /clock every this many steps (every node with use_sim_time "
           "receives each one; per-step messages carry their own stamps).", lo=1, hi=100000),
]

SCHEMA = {
    "cartpole_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.01, "Integration step [s] (RK4).", lo=0.0, hi=1.0, lo_open=True),
        _p("gravity", "float", 9.8, "g [m/s^2].", lo=0.0, hi=100.0, lo_open=True, slot="G"),
        _p("cart_mass", "float", 1.0, "M [kg].", lo=0.0, hi=1e3, lo_open=True, slot="M_CART"),
        _p("pole_mass", "float", 0.1, "m [kg].", lo=0.0, hi=1e3, lo_open=True, slot="M_POLE"),
        _p("half_length", "float", 0.5, "l, half the pole length [m].", lo=0.0, hi=100.0, lo_open=True, slot="L_HALF"),
        _p("mu_c", "float", 5e-4, "Cart friction coefficient.", lo=0.0, hi=10.0, slot="MU_C"),
        _p("mu_p", "float", 2e-6, "Pole friction coefficient.", lo=0.0, hi=10.0, slot="MU_P"),
        _p("friction", "bool", True, "Use the friction terms of Eq. 11-12."),
        _p("force_gain", "float", 10.0, "F = force_gain * O_COM [N].", lo=0.0, hi=1e4, lo_open=True, slot="GAIN"),
        _p("x_limit", "float", 2.4, "Failure at |x| > x_limit [m].", lo=0.0, hi=100.0, lo_open=True, slot="X_LIM"),
        _p("theta_limit_deg", "float", 12.0, "Failure at |theta| > theta_limit [deg].", lo=0.0, hi=90.0, lo_open=True, slot="TH_LIM"),
        _p("reflex_x", "float", 2.35, "Reflex x0 = +-1 beyond |x| > reflex_x [m].", lo=0.0, hi=100.0, lo_open=True, slot="REF_X"),
        _p("reflex_theta_deg", "float", 11.5, "Reflex x0 = +-1 beyond |theta| > reflex_theta [deg].", lo=0.0, hi=90.0, lo_open=True, slot="REF_TH"),
        _p("input_range", "float_array", [2.4, 3.5, 0.20943951023931956, 2.0],
           "Half ranges (x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]) mapped onto [-1, 1].",
           lo=0.0, lo_open=True, length=4, slot=("R_X", "R_XD", "R_TH", "R_THD")),
        _p("input_clip", "bool", True, "Clip the scaled inputs to [-1, 1].", slot="CLIP"),
        _p("init_x", "float", 2.1, "Initial cart position [m].", lo=-100.0, hi=100.0, slot="INIT_X"),
        _p("init_theta_deg", "float", 11.0, "Initial pole angle [deg].", lo=-90.0, hi=90.0, slot="INIT_TH"),
        _p("init_noise", "str", "gaussian", "Distribution of the initial x_dot and theta_dot.",
           choices=("gaussian", "uniform"), slot="INIT_UNIFORM"),
        _p("init_noise_xdot", "float", 0.007, "Std (gaussian) or half width (uniform) of the initial x_dot [m/s].",
           lo=0.0, hi=10.0, slot="INIT_SD_XD"),
        _p("init_noise_thetadot", "float", 0.004, "Std or half width of the initial theta_dot [rad/s].", lo=0.0, hi=10.0, slot="INIT_SD_THD"),
        _p("init_noise_per_trial", "bool", False, "Draw the initial velocities anew every trial "
           "(false: once per run, so every trial restarts from the same state).", slot="INIT_PER_TRIAL"),
        _p("max_trial_steps", "int", 50000, "A trial that lasts this many steps is a success.", lo=1, slot="MAX_STEPS"),
        _p("max_trials", "int", 1000, "Trials per learning run at most.", lo=1, slot="MAX_TRIALS"),
        _p("success_rule", "str", "single", "single: one trial of max_trial_steps; two_trial: then at once a "
           "second one with exploration and ICO learning off (if it fails, learning resumes as before); "
           "second_success: after the first such trial exploration and ICO learning are off for good, and "
           "the run succeeds at the next one (the authors' program).",
           choices=("single", "two_trial", "second_success"), slot="TWO_TRIAL"),
    ],
    "robot_sim": SIM_PROTOCOL + [
        _p("dt", "float", 0.01, "Simulator step [s] (pymunk).", lo=0.0, hi=1.0, lo_open=True),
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
        _p("ir_range", "float", 1.0, "IR sensors see this far beyond the body [m]: reading -1 (nothing) to "
           "+1 (touching).", lo=0.0, hi=100.0, lo_open=True),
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
        _p("interface", "str", "protocol", "protocol: the simulator of the learners' step protocol (observation, "
           "command, trials); base: a differential-drive base only, as a Gazebo diff-drive robot is (cmd_vel in; odom, "
           "scan and /clock out on a timer at real_time_factor; a reset service), which base_bridge drives.",
           choices=("protocol", "base")),
    ],
    # base_bridge: the learners on a base's standard topics (odom, scan, cmd_vel); the world (goal,
    # blue, start, sensing, drive) is robot_sim's section.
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
        _p("latency_file", "str", "", "The time from each odom used to the cmd_vel of its command [s] is written here "
           "(npz) on shutdown; empty: not kept."),
    ],
    "ico_learner": [
        _p("n_inputs", "int", 4, "Number of predictive inputs x_k.", lo=1, hi=64),
        _p("inputs", "str", "scaled", "Which observation the ICO learner reads.", choices=("scaled", "raw"), slot="ICO_RAW"),
        _p("rho0", "float_array", [1.0], "Fixed reflex weights, one per reflex.", lo=0.0),
        _p("mu", "float", 0.1, "Learning rate mu of Eq. 2.", lo=0.0, hi=1.0, slot="MU"),
        _p("rule", "str", "authors", "Update rule: literal (dx0 > thr), onset (|x0| rising, signed), "
           "authors (|x0| rising, mu |dx0| |x_k|).", choices=("literal", "onset", "authors"), slot="RULE"),
        _p("threshold", "float", 0.0, "The reflex change must exceed this for an update.", lo=0.0, hi=1e3, slot="THRESH"),
        _p("train_mask", "int_array", [], "Row-major n_reflexes x n_inputs 0/1 mask of the inputs each "
           "reflex trains; empty: every reflex trains every input.", lo=0, hi=1),
        _p("reflex_timing", "str", "after_step", "When Eq. 2 sees the reflex: after_step (from each step's "
           "transition, the reflex of x to that of x', with the inputs of x; a trial's failed state included) or "
           "before_step (the authors' program: at each state before its step, against the reflex seen at the state "
           "before, with this state's inputs; a trial's last state is never seen, so a failing step that jumps "
           "past the reflex band teaches nothing, and the reflex seen last carries over into the next trial).",
           choices=("after_step", "before_step"), slot="ICO_TIMING"),
        _p("start_trial", "int", 0, "The learner is switched on from this trial (0-based) on (Fig. 12).", lo=0, slot="ICO_START"),
        _p("weights_file", "str", "", "Weights saved here (atomically) at every trial end and on shutdown, "
           "and loaded at start if the file exists; empty: none."),
    ],
    "actor_critic": [
        _p("n_inputs", "int", 4, "Number of actor inputs x_k.", lo=1, hi=64),
        _p("actor_inputs", "str", "raw", "Which observation the actor reads.", choices=("scaled", "raw"), slot="ACTOR_RAW"),
        _p("critic_inputs", "str", "raw", "Which observation the critic reads.", choices=("scaled", "raw"), slot="CRITIC_RAW"),
        _p("alpha", "float", 0.5, "Actor learning rate alpha of Eq. 5.", lo=0.0, hi=1.0, slot="ALPHA"),
        _p("lam", "float", 0.5, "Critic learning rate lambda of Eq. 8.", lo=0.0, hi=1.0, slot="LAM"),
        _p("tau", "float", 0.2, "Time constant tau of Eq. 9 [s]; gamma = 1 - dt / tau.", lo=0.0, hi=1e4, lo_open=True),
        _p("xi", "float", 5.0, "Exploration scale xi of Eq. 4 (the learned sigma's maximum).", lo=0.0, hi=1e3, slot="XI"),
        _p("v_max", "float", 0.0, "V_max of Eq. 4.", lo=-1e6, hi=1e6, slot="VMAX"),
        _p("v_min", "float", -1.0, "V_min of Eq. 4.", lo=-1e6, hi=1e6, slot="VMIN"),
        _p("exploration", "str", "doya", "doya: Eq. 4; learned_sigma: the authors' Gullapalli-style sigma.",
           choices=("doya", "learned_sigma"), slot="EXPL"),
        _p("sigma_rate", "float", 0.5, "Learning rate of the learned sigma's parameter s.", lo=0.0, hi=10.0, slot="SIG_RATE"),
        _p("noise_filter", "float", 1.0, "Low-pass factor beta of e <- (1-beta) e + beta n; 1: white noise.",
           lo=0.0, hi=1.0, lo_open=True, slot="BETA"),
        _p("noise_decay", "float", 0.0, "Exploration scaled by exp(-arrivals / noise_decay); 0: no decay.",
           lo=0.0, hi=1e9, slot="DECAY"),
        _p("exploration_cap", "float", 1.0, "Eq. 4's factor min[1, max[0, .]] capped at this value (the group's "
           "robot controller: 0.1, so that xi sigma <= 0.5); 1: Eq. 4 as printed.", lo=0.0, hi=1.0, lo_open=True, slot="EXPL_CAP"),
        _p("eligibility_noise", "str", "applied", "The epsilon of Eq. 5: applied (the exploration Eq. 3 adds, after "
           "the low-pass filter) or draw (Eq. 4's epsilon from the unfiltered unit draw; the filtered one "
           "still drives the plant). The same with white noise.", choices=("applied", "draw"), slot="ELIG_DRAW"),
        _p("critic_counts", "int_array", [3, 3, 6, 3], "Bases per critic input dimension.", lo=1, hi=1000),
        _p("critic_centres", "float_array", BOXES_CENTRES,
           "Centres, dimension after dimension (sum of critic_counts values), in critic input units."),
        _p("critic_widths", "float_array", [], "Widths sigma of exp(-((u-c)/sigma)^2), like the centres; "
           "empty: twice the distance to the nearest neighbouring centre.", lo=0.0, lo_open=True),
        _p("prune", "float", 0.0, "Normalized activations below this are set to 0.", lo=0.0, hi=1.0, slot="PRUNE"),
        _p("add_bases", "bool", False, "The critic adds a Gaussian basis at the state where it learns when |delta| > "
           "add_td and no basis is active above add_activation there (the authors' NGnet.c; the cart-pole's "
           "one-run kernel, with td_timing program and prune > 0).", slot="ADD_BASES"),
        _p("add_activation", "float", 0.6, "A basis is added only where every basis's activation (not normalized, "
           "exp(-sum((u - c) / sigma)^2)) is below this.", lo=0.0, hi=1.0, slot="ADD_ACT"),
        _p("add_td", "float", 0.1, "A basis is added only where |delta| exceeds this.", lo=0.0, hi=1e6, slot="ADD_TD"),
        _p("add_width_scale", "float", 1.0, "An added basis's width in each dimension: this times the grid's width "
           "there (the program: the grid's).", lo=0.0, hi=1e3, lo_open=True, slot="ADD_WIDTH"),
        _p("max_bases", "int", 500, "The critic's bases at most, the grid's included (the program: 500).", lo=1,
           hi=100000, slot="MAX_BASES"),
        _p("td_terminal", "str", "terminal", "TD error at a terminal step: terminal (R - V), bootstrap (Eq. 9), "
           "absorbing (the state keeps its reward forever: R / (1 - gamma) - V), or none (delta = 0: nothing "
           "learns at a trial's last step, the group's robot controller).",
           choices=("terminal", "bootstrap", "absorbing", "none"), slot="TD_TERM"),
        _p("td_clip", "float", 0.0, "Clip delta to +-td_clip; 0: no clipping.", lo=0.0, hi=1e6, slot="TD_CLIP"),
        _p("td_timing", "str", "paper", "paper: the critic learns at x, the actor with the inputs of x, and V(x') is "
           "re-read after the update; program (the authors' program): both learn at x' after the plant step, "
           "the next step's V(x) is V(x') from before the update, and V(x) = 0 at a trial's start.",
           choices=("paper", "program"), slot="TD_TIMING"),
        _p("w_reset", "float", 0.0, "An actor weight is set to 0 once |w_k| >= w_reset (the authors' program: "
           "(int)|k| > 50, i.e. 51); 0: never.", lo=0.0, hi=1e9, slot="ACTOR_RESET"),
        _p("start_trial", "int", 0, "The learner is switched on from this trial (0-based) on (Fig. 12).", lo=0, slot="AC_START"),
        _p("learn_in_check", "bool", True, "The actor and critic keep learning in check trials (the cart-pole's "
           "two-trial rule in the authors' code); false: nothing learns there (the robot's success test).", slot="LEARN_CHECK"),
        _p("weights_file", "str", "", "Weights (w, v, s, goal arrivals) saved here atomically at every trial end and on "
           "shutdown, and loaded at start if the file exists; empty: none."),
    ],
    "mixer": [
        _p("zeta", "float", 0.5, "Scale factor zeta of Eq. 10.", lo=0.0, hi=1e3, lo_open=True, slot="ZETA"),
        _p("zeta_alone", "bool", True, "zeta also scales the output when only one learner runs.", slot="ZETA_ALONE"),
        _p("adapt_rate", "float", 0.01, "adaptive: the rate eta of the output weights' update "
           "zeta_j += eta c |O_j| (then zeta_j >= 0 and zeta_ICO + zeta_RL = 2 zeta).", lo=0.0, hi=1e3, slot="ADAPT_RATE"),
        _p("adapt_signal", "str", "reward", "adaptive: the signal c of that update: reward (R, as Sec. 6 proposes), "
           "reflex (minus the summed |x0|: a departure) or td (the TD error delta: a departure).",
           choices=("reward", "reflex", "td"), slot="ADAPT_SIGNAL"),
    ],
}
SECTIONS = tuple(SCHEMA)

# What a running node takes from the next step on (`ros2 param set`): rates, exploration, zeta,
# timeouts and publishing rates. Every other parameter shapes the run (the plant, the grid, the
# inputs, seeds, files, modes) and is read-only once the node runs.
LIVE = {
    "cartpole_sim": {"command_timeout", "state_every", "clock_every"},
    "robot_sim": {"command_timeout", "state_every", "clock_every"},
    "base_bridge": {"max_linear", "max_angular", "odom_timeout", "turn_gain"},
    "ico_learner": {"mu", "threshold"},
    "actor_critic": {"alpha", "lam", "tau", "xi", "v_max", "v_min", "sigma_rate", "noise_filter", "noise_decay",
                     "exploration_cap", "td_clip", "w_reset"},
    "mixer": {"zeta", "zeta_alone", "adapt_rate"},
}


def live_table():
    """docs/INTERFACE.md's table of the live parameters, made from LIVE (a test checks the doc)."""
    rows = [("`cartpole_sim`, `robot_sim`", LIVE["cartpole_sim"])] if LIVE["cartpole_sim"] == LIVE["robot_sim"] else [
        (f"`{s}`", LIVE[s]) for s in ("cartpole_sim", "robot_sim")]
    rows += [(f"`{s}`", LIVE[s]) for s in SECTIONS if s not in ("cartpole_sim", "robot_sim") and LIVE.get(s)]
    order = {s: [p.name for p in SCHEMA[s]] for s in SCHEMA}
    lines = ["| node | live parameters |", "|---|---|"]
    for label, names in rows:
        sec = label.strip("`").split("`")[0]
        lines.append(f"| {label} | " + ", ".join(f"`{n}`" for n in sorted(names, key=order[sec].index)) + " |")
    return "\n".join(lines) + "\n"


# The kernels' packed vectors (params.py): P holds these sections' slotted parameters, W the
# robot's world (slots named W_*); then the values that several parameters make.
P_SECTIONS = ("cartpole_sim", "ico_learner", "actor_critic", "mixer")
DERIVED_P = ("DT", "ICO_ON", "AC_ON", "GAMMA", "COMB", "SWITCH")
DERIVED_W = ("W_HALF", "W_MAX_STEPS")


def _slots(p):
    return () if p.slot is None else ((p.slot,) if isinstance(p.slot, str) else tuple(p.slot))


def packed_fields(world):
    """(section, Param, slot names) of every packed parameter of P (world False) or W (True)."""
    sections = ("robot_sim",) if world else P_SECTIONS
    return [(sec, p, _slots(p)) for sec in sections for p in SCHEMA[sec]
            if _slots(p) and _slots(p)[0].startswith("W_") == world]


def slot_names():
    """(P's slot names, W's slot names), in their vectors' order."""
    return (tuple(n for _, _, ns in packed_fields(False) for n in ns) + DERIVED_P,
            tuple(n for _, _, ns in packed_fields(True) for n in ns) + DERIVED_W)


def params_of(section):
    return {p.name: p for p in COMMON + SCHEMA[section]}


def _check_number(v, p, where, integral):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}: expected {'an integer' if integral else 'a number'}, got {v!r}")
    if integral and not isinstance(v, int):
        raise ConfigError(f"{where}: expected an integer, got {v!r}")
    if not math.isfinite(v):
        raise ConfigError(f"{where}: must be finite, got {v!r}")
    if p.lo is not None and (v < p.lo or (p.lo_open and v == p.lo)):
        raise ConfigError(f"{where}: {v!r} is out of range ({'>' if p.lo_open else '>='} {p.lo})")
    if p.hi is not None and v > p.hi:
        raise ConfigError(f"{where}: {v!r} is out of range (<= {p.hi})")
    return v if integral else float(v)


def check_value(p, v, where):
    """The value v of parameter p, converted, or ConfigError naming `where`."""
    if p.kind == "bool":
        if not isinstance(v, bool):
            raise ConfigError(f"{where}: expected true or false, got {v!r}")
        return v
    if p.kind == "str":
        if not isinstance(v, str):
            raise ConfigError(f"{where}: expected a string, got {v!r}")
        if p.choices and v not in p.choices:
            raise ConfigError(f"{where}: {v!r} is not one of {', '.join(p.choices)}")
        return v
    if p.kind in ("float", "int"):
        return _check_number(v, p, where, p.kind == "int")
    if not isinstance(v, (list, tuple)):
        raise ConfigError(f"{where}: expected a list, got {v!r}")
    if p.length is not None and len(v) != p.length:
        raise ConfigError(f"{where}: expected {p.length} values, got {len(v)}")
    integral = p.kind == "int_array"
    return [_check_number(x, p, f"{where}[{i}]", integral) for i, x in enumerate(v)]


@dataclass
class Config:
    """Parameters by section, every default filled in."""
    sections: dict
    source: str = "<defaults>"
    given: dict = field(default_factory=dict)

    def __getitem__(self, section):
        return self.sections[section]

    def with_overrides(self, overrides):
        """A copy with {"section.name": value} overrides, each checked like a file entry."""
        sections = {s: dict(v) for s, v in self.sections.items()}
        for key, value in overrides.items():
            section, _, name = key.rpartition(".")
            targets = list(SCHEMA) if section == WILDCARD else [section]
            if not all(t in SCHEMA and name in params_of(t) for t in targets):
                raise ConfigError(f"override {key}: unknown parameter")
            for t in targets:
                sections[t][name] = check_value(params_of(t)[name], value, f"override {key}")
        cfg = Config(sections, self.source, self.given)
        cross_check(cfg)
        return cfg


def defaults():
    cfg = Config({s: {p.name: p.default for p in COMMON + SCHEMA[s]} for s in SCHEMA})
    cross_check(cfg)
    return cfg


def _read(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from None


# -- Node names in parameter files, matched as rcl matches them ------------------------------------
# A key is a node's name (`mixer`), its fully qualified name (`/cartpole/mixer`, or `cartpole/mixer`),
# or a pattern with `*` (one name) and `**` (any number of names): `/**`, `/**/mixer`, `/cartpole/*`.
# rcl turns "/*" into "(/\w+)" (so "/**" into "(/\w+)*") and matches the whole name; a key without
# a leading slash gets one. Departure: a bare node name (no slash at all) matches that node in any
# namespace, as the presets need (rcl would read it as /mixer, in the root namespace only).
PARAMS_KEY = "ros__parameters"


def _flatten(doc, source, prefix=""):
    """(key, parameters) of a parameter document in the file's order; nested mappings are namespaces
    (`cartpole: {mixer: {ros__parameters: ...}}` is `cartpole/mixer`), as rcl reads them."""
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: expected a mapping of node names to {PARAMS_KEY}")
    out = []
    for key, body in doc.items():
        name = f"{prefix}/{key}" if prefix else str(key)
        if not isinstance(body, dict) or not body:
            raise ConfigError(f"{source}: section {name!r} must hold a mapping '{PARAMS_KEY}'")
        if PARAMS_KEY in body:
            if set(body) != {PARAMS_KEY} or not isinstance(body[PARAMS_KEY], dict):
                raise ConfigError(f"{source}: section {name!r} must hold exactly one mapping '{PARAMS_KEY}'")
            out.append((name, body[PARAMS_KEY]))
        else:
            out.extend(_flatten(body, source, name))
    return out


def _pattern(key):
    key = key if key.startswith("/") else "/" + key
    return re.compile(key.replace("/*", r"(/\w+)"))


def _last_name(key):
    return key.rstrip("/").rpartition("/")[2]


def key_targets(key, namespace=None, node=None):
    """The schema sections a parameter-file key reaches. namespace: the graph's (every node of it
    in that namespace under its section's name, this process's own node under `node` = (section,
    name)); None (the engine): any namespace."""
    own = {node[0]: node[1]} if node else {}
    if namespace is None:  # any namespace, and any of the own node's two names
        last = _last_name(key)
        return [s for s in SCHEMA if last in ("*", "**", s, own.get(s))]
    if "/" not in key and "*" not in key:  # a bare node name: in any namespace
        return [s for s in SCHEMA if key == own.get(s, s)]
    ns = namespace.rstrip("/")
    pat = _pattern(key)
    return [s for s in SCHEMA if pat.fullmatch(f"{ns}/{own.get(s, s)}")]


# Parameters every rclpy node has of its own, which `ros2 param dump` writes beside the schema's.
RCLPY_PARAMETERS = ("start_type_description_service",)


def _dotted(params, prefix=""):
    """(name, value) with nested mappings as dotted names, as rcl reads them."""
    for name, value in params.items():
        if isinstance(value, dict):
            yield from _dotted(value, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", value


def _can_match(key, node=None):
    last = _last_name(key)
    return last in ("*", "**") or last in SCHEMA or (node is not None and last == node[1])


def _check_entries(entries, source, node=None, agree=True):
    """Each key can reach a node of the package, each name is a parameter of a node it reaches, each
    value is checked; the graph-wide (SHARED) values of one file agree. Returns the checked entries."""
    checked, shared = [], {}
    for key, params in entries:
        if not _can_match(key, node):
            raise ConfigError(f"{source}: unknown section {key!r}: it names none of the package's nodes "
                              f"({', '.join(SECTIONS)}; a key may also be {WILDCARD}, /NAMESPACE/NODE or a "
                              "pattern with * and **)")
        targets = key_targets(key, None, node)
        body = {}
        for name, value in _dotted(params):
            where = f"{source}: {key}.{name}"
            if name in RCLPY_PARAMETERS or name.startswith("qos_overrides."):
                continue  # rclpy's own (`ros2 param dump` writes them); rclpy reads them itself
            known = [t for t in targets if name in params_of(t)]
            if not known:
                raise ConfigError(f"{where}: unknown parameter")
            body[name] = check_value(params_of(known[0])[name], value, where)
            if name in SHARED and agree:
                if name in shared and shared[name][1] != body[name]:
                    raise ConfigError(f"{source}: {name}: nodes disagree ({shared[name][0]}: {shared[name][1]}, "
                                      f"{key}: {body[name]}); it is the whole graph's: set it once, in the "
                                      f"{WILDCARD} section")
                shared[name] = (key, body[name])
        checked.append((key, body))
    return checked


def _merge(entries_of_files):
    """rcl's merge of several files: a key keeps the place of its first appearance, and a later
    file's values for it replace the earlier ones."""
    merged = {}
    for entries in entries_of_files:
        for key, body in entries:
            merged.setdefault(key, {}).update(body)
    return list(merged.items())


def read_merged(path, node=None):
    """The parameter document of a file, or of a list of files applied in order (as several ROS 2
    --params-file: rcl's merge), each file checked on its own; returns (doc, name)."""
    paths = [path] if isinstance(path, (str, os.PathLike)) else list(path)
    entries = [_check_entries(_flatten(_read(p), str(p)), str(p), node) for p in paths]
    doc = {key: {PARAMS_KEY: body} for key, body in _merge(entries)}
    return doc, " + ".join(str(p) for p in paths)


def load(path, namespace=None, node=None):
    """Read and check an experiment file, or a list of them applied in order (the last wins, as
    for several ROS 2 --params-file); raises ConfigError naming the file and key. namespace and
    node: as key_targets takes them (a node's process); None: the engine's reading."""
    return from_dict(*read_merged(path, node), namespace=namespace, node=node, merged=True)


def from_dict(doc, source="<dict>", cross=True, namespace=None, node=None, merged=False):
    """A Config from a parameter document. The keys apply in their order (rcl's): a later key
    that reaches a node replaces what an earlier one gave it. The graph-wide parameters (SHARED:
    which learners run, how they combine, the seed, the task) are the whole graph's wherever they
    are given: a node's section (launch_ros writes its dict parameters there, `ros2 param dump`
    every parameter) gives them for every node; within one file they must agree (merged: the
    document merges several files, each checked on its own by read_merged)."""
    entries = _check_entries(_flatten(doc, source), source, node, agree=not merged)
    sections = {s: {p.name: p.default for p in COMMON + SCHEMA[s]} for s in SCHEMA}
    given, shared = {}, {}
    for key, body in entries:
        targets = key_targets(key, namespace, node)
        if not targets:
            continue  # another graph's node (another namespace)
        for name, value in body.items():
            if name in SHARED:
                shared[name] = value
                continue
            for t in targets:
                if name in params_of(t):
                    sections[t][name] = value
                    given.setdefault(t, set()).add(name)
    for name, value in shared.items():
        for t in SCHEMA:
            sections[t][name] = value
            given.setdefault(t, set()).add(name)
    cfg = Config(sections, source, given)
    if cross:
        cross_check(cfg)
    return cfg


def to_dict(cfg):
    """Every parameter of every node as a parameter document (the graph-wide ones under /**),
    which `from_dict` reads back to the same Config: what a results folder or the harness keeps."""
    # The parameters every node has (COMMON) under /** where all agree: rcl reads use_sim_time
    # there for every node (a bare node name reaches only the root namespace in rcl's reading).
    common = {p.name for p in COMMON if len({repr(cfg[s][p.name]) for s in SCHEMA}) == 1}
    doc = {WILDCARD: {PARAMS_KEY: {p.name: cfg[SECTIONS[0]][p.name] for p in COMMON if p.name in common}}}
    for s in SCHEMA:
        doc[s] = {PARAMS_KEY: {p.name: cfg[s][p.name] for p in COMMON + SCHEMA[s] if p.name not in common}}
    return doc


def cross_check(cfg):
    """Checks that involve more than one parameter."""
    src = cfg.source
    ico, ac, sim = cfg["ico_learner"], cfg["actor_critic"], cfg["cartpole_sim"]
    n_ref = len(ico["rho0"])
    if n_ref == 0:
        raise ConfigError(f"{src}: ico_learner.rho0: at least one reflex weight is needed")
    if ico["train_mask"] and len(ico["train_mask"]) != n_ref * ico["n_inputs"]:
        raise ConfigError(f"{src}: ico_learner.train_mask: expected {n_ref} x {ico['n_inputs']} values, "
                          f"got {len(ico['train_mask'])}")
    if not ac["v_max"] > ac["v_min"]:
        raise ConfigError(f"{src}: actor_critic.v_max: must be greater than v_min")
    counts = ac["critic_counts"]
    if not counts or any(c < 1 for c in counts):
        raise ConfigError(f"{src}: actor_critic.critic_counts: the critic grid is empty")
    if len(ac["critic_centres"]) != sum(counts):
        raise ConfigError(f"{src}: actor_critic.critic_centres: expected {sum(counts)} values "
                          f"(sum of critic_counts), got {len(ac['critic_centres'])}")
    if ac["critic_widths"] and len(ac["critic_widths"]) != sum(counts):
        raise ConfigError(f"{src}: actor_critic.critic_widths: expected {sum(counts)} values, "
                          f"got {len(ac['critic_widths'])}")
    for key in SHARED:
        values = {cfg[sec][key] for sec in SCHEMA}
        if len(values) > 1:
            raise ConfigError(f"{src}: {key}: nodes disagree ({', '.join(f'{sec}: {cfg[sec][key]}' for sec in SCHEMA)}); "
                              f"set it in the {WILDCARD} section")
    if not (ico["use_ico"] or ico["use_rl"]):
        raise ConfigError(f"{src}: {WILDCARD}.use_ico / use_rl: at least one learner must run")
    if ico["combination"] != "parallel" and not (ico["use_ico"] and ico["use_rl"]):
        raise ConfigError(f"{src}: {WILDCARD}.combination: {ico['combination']} combines two learners; "
                          f"use_ico and use_rl must both be true")
    if ac["add_bases"]:
        if ac["td_timing"] != "program" or not ac["prune"] > 0.0:
            raise ConfigError(f"{src}: actor_critic.add_bases: needs td_timing program and prune > 0 (the authors' "
                              "program's critic, whose activations are formed whole)")
        if ico["task"] != "cartpole":
            raise ConfigError(f"{src}: actor_critic.add_bases: the cart-pole's kernel only")
    if ico["task"] == "robot":
        robot_check(cfg)
    if sim["reflex_x"] > sim["x_limit"] or sim["reflex_theta_deg"] > sim["theta_limit_deg"]:
        raise ConfigError(f"{src}: cartpole_sim.reflex_x / reflex_theta_deg: the reflex must fire "
                          "inside the failure limits")
    try:
        critic_grid(cfg)
    except ValueError as exc:
        raise ConfigError(f"{src}: actor_critic.critic_centres: {exc}") from None


def robot_check(cfg):
    """The arena's geometry: objects and start inside, reward circles apart, start outside both."""
    src, r = cfg.source, cfg["robot_sim"]
    half = 0.5 * r["arena_size"]
    circle = (1.0 - r["reward_d"]) * r["sense_range"]
    reach = (1.0 - r["reset_d"]) * r["sense_range"]
    if not r["reset_d"] > r["reward_d"]:
        raise ConfigError(f"{src}: robot_sim.reset_d: must be greater than reward_d (the reset lies inside the "
                          "reward circle)")
    for key in ("start", "goal", "blue"):
        x, y = r[key]
        margin = r["robot_radius"] if key == "start" else r["object_radius"]
        if abs(x) + margin > half or abs(y) + margin > half:
            raise ConfigError(f"{src}: robot_sim.{key}: ({x}, {y}) is outside the arena "
                              f"(+-{half} m, less the {'robot' if key == 'start' else 'object'}'s radius)")
    (gx, gy), (bx, by), (sx, sy) = r["goal"], r["blue"], r["start"]
    if math.hypot(gx - bx, gy - by) <= 2.0 * circle:
        raise ConfigError(f"{src}: robot_sim.goal / blue: the reward circles (radius {circle:.3g} m = "
                          f"(1 - reward_d) sense_range) overlap; the objects are {math.hypot(gx - bx, gy - by):.3g} m apart")
    for key, (ox, oy) in (("goal", r["goal"]), ("blue", r["blue"])):
        if math.hypot(ox - sx, oy - sy) <= circle:
            raise ConfigError(f"{src}: robot_sim.start: inside the {key} object's reward circle")
    if reach < 0.5 * r["robot_radius"]:
        raise ConfigError(f"{src}: robot_sim.reset_d: the reset radius {(reach):.3g} m is too small to reach")
    if not r["check_headings_deg"] and r["check_after"] != "never":
        raise ConfigError(f"{src}: robot_sim.check_headings_deg: the success test needs at least one heading")


def sim_section(cfg):
    """The section of the task's simulator."""
    return SIM_SECTIONS[cfg["mixer"]["task"]]


def critic_grid(cfg):
    from .core.critic import Grid
    ac = cfg["actor_critic"]
    counts = ac["critic_counts"]
    edges = [0] + list(_cumsum(counts))
    centres = [ac["critic_centres"][a:b] for a, b in zip(edges[:-1], edges[1:])]
    widths = None
    if ac["critic_widths"]:
        widths = [ac["critic_widths"][a:b] for a, b in zip(edges[:-1], edges[1:])]
    return Grid(centres, widths)


def _cumsum(xs):
    s = 0
    for x in xs:
        s += x
        yield s
