"""ICO learning, Eq. 1-2 in the discrete form of Table 1.

Several reflexes are supported; reflex r trains only the inputs with mask[r, k] = 1.
"""
from collections import namedtuple

from numba import njit

from ..simd.generic import absolute, any_of, both, put_weight, select, weight, zero_like

# The reflexes as the kernels take them: their weights rho0 and which inputs each trains (mask[r, k]).
Reflexes = namedtuple("Reflexes", "rho0 mask")

# Update rules (docs/OPEN_CHOICES.md §2 and the authors' program).
RULE_LITERAL = 0  # only where dx0 > threshold (the paper's text read literally)
RULE_ONSET = 1    # where |x0| rises by more than threshold, signed: mu * x_k * dx0
RULE_AUTHORS = 2  # where |x0| rises by more than threshold: mu * |dx0| * |x_k| (the authors' code)
RULES = {"literal": RULE_LITERAL, "onset": RULE_ONSET, "authors": RULE_AUTHORS}
# When Eq. 2 sees the reflex (ico_learner.reflex_timing): from each step's transition, or at each
# state before its step against the reflex seen before (the authors' program).
AFTER_STEP, BEFORE_STEP = 0, 1
REFLEX_TIMINGS = {"after_step": AFTER_STEP, "before_step": BEFORE_STEP}


@njit(cache=True, inline="always")
def ico_output(rho0, x0, rho, x):
    """O_ICO = sum_r rho0_r x0_r + sum_k rho_k x_k (Eq. 1). x0, x: arrays of floats, or tuples of
    Lanes with rho an (n, WIDTH) array."""
    o = zero_like(x0[0])
    for r in range(len(x0)):
        o = o + rho0[r] * x0[r]
    for k in range(len(x)):
        o = o + weight(rho, k) * x[k]
    return o


@njit(cache=True, inline="always")
def ico_gate(x0, x0_next, rule, threshold):
    """Whether Eq. 2 learns at a step where the reflex goes from x0 to x0_next, by the named rule."""
    d = x0_next - x0
    if rule == RULE_LITERAL:
        return d > threshold
    return both(absolute(x0_next) > absolute(x0), absolute(d) > threshold)


@njit(cache=True, inline="always")
def ico_update(rho, x, x0, x0_next, mask, mu, rule, threshold, on):
    """Eq. 2 as rho_k += mu x_k (x0' - x0) where `ico_gate` and `on` hold (the authors' rule:
    mu |x0' - x0| |x_k|). Arrays of floats, or tuples of Lanes with rho an (n, WIDTH) array and
    `on` a lane mask."""
    for r in range(len(x0)):
        d = x0_next[r] - x0[r]
        learn = both(ico_gate(x0[r], x0_next[r], rule, threshold), on)
        if not any_of(learn):
            continue
        for k in range(len(x)):
            if mask[r, k] == 0:
                continue
            rk = weight(rho, k)
            if rule == RULE_AUTHORS:
                up = rk + mu * absolute(d) * absolute(x[k])
            else:
                up = rk + mu * x[k] * d
            put_weight(rho, k, select(learn, up, rk))
