"""ICO learning, Eq. 1-2 in the discrete form of Table 1.

Several reflexes are supported; reflex r trains only the inputs with mask[r, k] = 1.
"""
from numba import njit

from ..simd.generic import weight, zero_like

# Update rules (docs/OPEN_CHOICES.md §2 and the authors' program).
RULE_LITERAL = 0  # only where dx0 > threshold (the paper's text read literally)
RULE_ONSET = 1    # where |x0| rises by more than threshold, signed: mu * x_k * dx0
RULE_AUTHORS = 2  # where |x0| rises by more than threshold: mu * |dx0| * |x_k| (the authors' code)
RULES = {"literal": RULE_LITERAL, "onset": RULE_ONSET, "authors": RULE_AUTHORS}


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
def ico_update(rho, x, x0, x0_next, mask, mu, rule, threshold):
    """Eq. 2 as rho_k += mu x_k (x0' - x0), gated by the named rule. Returns True if any change."""
    changed = False
    for r in range(x0.shape[0]):
        d = x0_next[r] - x0[r]
        if rule == RULE_LITERAL:
            if not d > threshold:
                continue
        else:
            if not (abs(x0_next[r]) > abs(x0[r]) and abs(d) > threshold):
                continue
        changed = True
        for k in range(x.shape[0]):
            if mask[r, k] == 0:
                continue
            if rule == RULE_AUTHORS:
                rho[k] += mu * abs(d) * abs(x[k])
            else:
                rho[k] += mu * x[k] * d
    return changed
