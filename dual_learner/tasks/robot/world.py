"""The mobile robot task of Sec. 5.2 as plain compiled functions: the differential drive's
kinematics, the object sensors (phi, D), reward, reflexes, the trial-end rules and the run's
success test rules. The pymunk
simulator (tasks/robot/sim.py) moves the same body and reads the same sensors; the batch engine
calls these directly.

Conventions: world frame x right, y up; heading a counter-clockwise from +x. phi is the object's
bearing relative to the heading, positive to the right, in (-pi, pi]. D = 1 - d / sense_range,
clipped to [0, 1]: 1 is at the object, 0 at sense_range or farther (the paper's thresholds,
reward at D > 0.7 and reset at D > 0.95, only make sense with 1 = near).
"""
import math

from numba import njit

from ..common import RUNNING, SUCCESS, TRIAL_LIMIT

# When the success test runs (robot_sim.check_after).
CHECK_GOAL, CHECK_EVERY, CHECK_NEVER = 0, 1, 2
CHECK_AFTER = {"goal": CHECK_GOAL, "every": CHECK_EVERY, "never": CHECK_NEVER}
# Trial ends.
END_NONE, END_GOAL, END_BLUE, END_WALL, END_TIME, END_INVALID = range(6)
END_NAMES = {END_GOAL: "goal", END_BLUE: "blue", END_WALL: "wall", END_TIME: "time",
             END_INVALID: "invalid command"}


@njit(cache=True, inline="always")
def wrap(a):
    """Angle onto (-pi, pi]."""
    # Loops, not fmod: the heading stays within a few turns of the start in a 15 s trial.
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


@njit(cache=True, inline="always")
def bearing(x, y, a, ox, oy):
    """phi: the object's direction relative to the heading, positive to the right."""
    return wrap(a - math.atan2(oy - y, ox - x))


@njit(cache=True, inline="always")
def proximity(x, y, ox, oy, sense_range):
    d = math.sqrt((ox - x) * (ox - x) + (oy - y) * (oy - y))
    D = 1.0 - d / sense_range
    return D if D > 0.0 else 0.0


@njit(cache=True, inline="always")
def drive(u, speed, wheel_base, u_clip):
    """Differential drive: left wheel speed(1 + 2u), right speed(1 - 2u) with u clipped to
    +-u_clip (the group's 0.5 +- u, scaled so that the forward speed is `speed`); returns
    (forward speed, yaw rate), yaw rate < 0 (clockwise) for u > 0 (turn right)."""
    if u > u_clip:
        u = u_clip
    elif u < -u_clip:
        u = -u_clip
    v_l = speed * (1.0 + 2.0 * u)
    v_r = speed * (1.0 - 2.0 * u)
    return 0.5 * (v_l + v_r), (v_r - v_l) / wheel_base


@njit(cache=True, inline="always")
def advance(x, y, a, v, omega, dt):
    """The pose after one step at constant velocity, integrated as pymunk integrates a kinematic
    body (position += velocity dt, angle += angular velocity dt, velocity from the heading at the
    step's start), so the engine and the pymunk simulator agree to the last bit."""
    vx = v * math.cos(a)
    vy = v * math.sin(a)
    return x + vx * dt, y + vy * dt, a + omega * dt


@njit(cache=True, inline="always")
def touches_wall(x, y, half, radius):
    """The body (a disc) overlaps a wall of the square arena [-half, half]^2."""
    return abs(x) + radius > half or abs(y) + radius > half


# When the reward comes (open in the paper): every step inside a circle, or once, on the step
# that enters it.
REWARD_INSIDE, REWARD_ENTRY = 0, 1
REWARD_MODES = {"inside": REWARD_INSIDE, "entry": REWARD_ENTRY}


@njit(cache=True, inline="always")
def reward_of(D_G, D_B, reward_d):
    """+1 inside the green circle, -1 inside the blue one (Sec. 5.2)."""
    if D_G > reward_d:
        return 1.0
    if D_B > reward_d:
        return -1.0
    return 0.0


@njit(cache=True, inline="always")
def reward_step(D_G, D_B, D_G_prev, D_B_prev, reward_d, mode):
    """The reward of a step that moved from (D_G_prev, D_B_prev) to (D_G, D_B)."""
    R = reward_of(D_G, D_B, reward_d)
    if mode == REWARD_ENTRY and reward_of(D_G_prev, D_B_prev, reward_d) == R:
        return 0.0
    return R


@njit(cache=True, inline="always")
def reflex_of(phi, D, reward_d, gain):
    """A reflex turns towards its object inside the object's circle, proportional to phi."""
    return gain * phi if D > reward_d else 0.0


@njit(cache=True, inline="always")
def trial_end(D_G, D_B, wall, steps, max_steps, reset_d):
    if D_G > reset_d:
        return END_GOAL
    if D_B > reset_d:
        return END_BLUE
    if wall:
        return END_WALL
    if steps >= max_steps:
        return END_TIME
    return END_NONE


@njit(cache=True, inline="always")
def terminal_end(end):
    """Whether a trial's end is terminal for the TD error (Eq. 9): the goal, the blue object or a
    wall ends the episode; the time limit and a refused command do not."""
    return end == END_GOAL or end == END_BLUE or end == END_WALL


@njit(cache=True, inline="always")
def starts_success_test(end, first_pass, check_after):
    """Whether the success test (check trials from the fixed headings) follows a learning trial
    that ended with `end`: until it has passed once, after every trial or after goal arrivals."""
    return first_pass == 0 and end != END_INVALID and (
        check_after == CHECK_EVERY or (check_after == CHECK_GOAL and end == END_GOAL))


# How the run's success is judged (robot_sim.success_test): check trials from fixed headings with
# exploration and learning off, or a streak of learning trials (exploration on) that reach the goal.
SUCCESS_CHECK_TRIALS, SUCCESS_LEARNING_TRIALS = 0, 1
SUCCESS_TESTS = {"check_trials": SUCCESS_CHECK_TRIALS, "learning_trials": SUCCESS_LEARNING_TRIALS}


@njit(cache=True, inline="always")
def learning_trial_done(end, first_pass, streak, learning_trials, check_after, test, need):
    """After a learning trial that ended with `end` (learning_trials: those run so far, this one
    included): (whether the check trials follow, the streak of goal arrivals, first_pass). With the
    learning-trial test the run has passed at the end of `need` learning trials in a row that reach
    the goal; first_pass is then the learning trials run."""
    if test == SUCCESS_LEARNING_TRIALS:
        streak = streak + 1 if end == END_GOAL else 0
        if first_pass == 0 and streak >= need:
            first_pass = learning_trials
        return False, streak, first_pass
    return starts_success_test(end, first_pass, check_after), streak, first_pass


@njit(cache=True, inline="always")
def run_status(first_pass, stop_on_success, learning_trials, max_trials):
    """The run's status once no check trial is pending (RUNNING while it goes on); first_pass:
    the learning trials at the first passed success test, 0 for none."""
    if first_pass > 0 and stop_on_success:
        return SUCCESS
    if learning_trials >= max_trials:
        return SUCCESS if first_pass > 0 else TRIAL_LIMIT
    return RUNNING
