"""TD error of Eq. 9, discrete: delta = R + gamma V(x') - V(x), gamma = 1 - dt/tau."""
from numba import njit

from ..simd.generic import select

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
    """Floats or Lanes (terminal: a bool or a Lanes mask); clip <= 0 means no clipping."""
    d = R + gamma * V_next - V
    if terminal_rule == TERMINAL_ZERO:
        d = select(terminal, R - V, d)
    elif terminal_rule == TERMINAL_ABSORBING:
        d = select(terminal, R / (1.0 - gamma) - V, d)
    elif terminal_rule == TERMINAL_NONE:
        d = select(terminal, 0.0, d)
    if clip > 0.0:
        d = select(d > clip, clip, select(d < -clip, -clip, d))
    return d
