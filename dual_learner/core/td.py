"""TD error of Eq. 9, discrete: delta = R + gamma V(x') - V(x), gamma = 1 - dt/tau."""
from numba import njit

TERMINAL_ZERO = 0       # at failure delta = R - V(x): the failed state has no future
TERMINAL_BOOTSTRAP = 1  # at failure delta = R + gamma V(x') - V(x), as Eq. 9 is printed
TERMINAL_ABSORBING = 2  # the terminal state keeps its reward forever: delta = R / (1 - gamma) - V(x)
TERMINAL_NONE = 3       # delta = 0 at a trial's last step (the group's robot controller)
TERMINALS = {"terminal": TERMINAL_ZERO, "bootstrap": TERMINAL_BOOTSTRAP, "absorbing": TERMINAL_ABSORBING,
             "none": TERMINAL_NONE}

# When the learners update (core.learners.ac_learn): the paper's reading (the critic learns at x,
# V(x') re-read after the update) or the authors' program's (it learns at x', the actor with the
# inputs of x'; the pre-update V(x') is the next step's V(x), and V(x) = 0 at a trial's start).
TIMING_PAPER = 0
TIMING_PROGRAM = 1
TIMINGS = {"paper": TIMING_PAPER, "program": TIMING_PROGRAM}


def gamma_of(dt, tau):
    return 1.0 - dt / tau


@njit(cache=True, inline="always")
def td_error(R, V, V_next, gamma, terminal, terminal_rule, clip):
    """clip <= 0 means no clipping."""
    if terminal and terminal_rule == TERMINAL_ZERO:
        d = R - V
    elif terminal and terminal_rule == TERMINAL_ABSORBING:
        d = R / (1.0 - gamma) - V
    elif terminal and terminal_rule == TERMINAL_NONE:
        d = 0.0
    else:
        d = R + gamma * V_next - V
    if clip > 0.0:
        if d > clip:
            d = clip
        elif d < -clip:
            d = -clip
    return d
