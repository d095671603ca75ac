"""How the two partial outputs make the command: the parallel sum of Eq. 10, O_COM = zeta (O_ICO +
O_RL), and the two combinations the paper names beside it (docs/DESIGN.md, "Combinations"):
sequential (Sec. 4, Fig. 3) and adaptive (Sec. 6)."""
import math

from numba import njit

from ..simd.generic import zero_like

# /**.combination, as the kernels read it (the schema's choices, in order).
COMBINATIONS = {"parallel": 0, "sequential": 1, "adaptive": 2}
PARALLEL, SEQUENTIAL, ADAPTIVE = range(3)
# mixer.adapt_signal: what the adaptive output weights correlate with each output.
SIGNALS = {"reward": 0, "reflex": 1, "td": 2}
SIGNAL_REWARD, SIGNAL_REFLEX, SIGNAL_TD = range(3)


@njit(cache=True, inline="always")
def mix(o_ico, o_rl, use_ico, use_rl, zeta, zeta_alone):
    """A switched-off learner contributes nothing; zeta_alone says whether zeta still
    scales the output when only one learner runs (docs/OPEN_CHOICES.md §6). Floats or Lanes."""
    o = zero_like(o_ico)
    if use_ico:
        o = o + o_ico
    if use_rl:
        o = o + o_rl
    if use_ico and use_rl:
        return zeta * o
    return zeta * o if zeta_alone else o


@njit(cache=True, inline="always")
def mix_weighted(o_ico, o_rl, zeta_ico, zeta_rl):
    """The adaptive combination's O_COM = zeta_ICO O_ICO + zeta_RL O_RL."""
    return zeta_ico * o_ico + zeta_rl * o_rl


@njit(cache=True, inline="always")
def combine(o_ico, o_rl, use_ico, use_rl, mx, weighted, zeta):
    """O_COM of one step, for every kernel and the mixer role: the adaptive combination's weighted
    sum where it weights (both learners on), else Eq. 10 (`mix`, mx = (zeta, zeta_alone))."""
    if weighted:
        return mix_weighted(o_ico, o_rl, zeta[0], zeta[1])
    return mix(o_ico, o_rl, use_ico, use_rl, mx[0], mx[1])


@njit(cache=True, inline="always")
def zeta_total(zeta):
    """zeta_ICO + zeta_RL of the adaptive combination: 2 zeta, the parallel sum's gain."""
    return 2.0 * zeta


@njit(cache=True, inline="always")
def adapt_signal(signal, reward, x0, delta):
    """The signal c the adaptive weights correlate with the outputs: the reward R (Sec. 6), or,
    as departures for a sparse reward, minus the summed |x0| of the reflexes, or the TD error."""
    if signal == SIGNAL_REWARD:
        return reward
    if signal == SIGNAL_TD:
        return delta
    c = 0.0
    for k in range(x0.shape[0]):
        c -= abs(x0[k])
    return c


@njit(cache=True, inline="always")
def adapt_zeta(zeta_ico, zeta_rl, o_ico, o_rl, c, rate, total):
    """One step of the adaptive output weights: each moves with the correlation of the signal and
    its output's activity, zeta_j += rate c |O_j| (Sec. 6: "an active output will have a high
    correlation with the reward signal; thereby strengthening its weight"); then zeta_j >= 0 and
    zeta_ICO + zeta_RL = total (2 zeta, the parallel sum's gain), so only their ratio is learned.
    Returns the new (zeta_ICO, zeta_RL)."""
    zi = max(zeta_ico + rate * c * abs(o_ico), 0.0)
    zr = max(zeta_rl + rate * c * abs(o_rl), 0.0)
    s = zi + zr
    if not (s > 0.0 and math.isfinite(s)):
        return 0.5 * total, 0.5 * total
    return total * zi / s, total * zr / s


@njit(cache=True, inline="always")
def ico_to_actor(rho, ico_scale, actor_scale, w):
    """Sequential combination: the actor weights that give ICO's learned O_ICO = sum_k rho_k z_k
    (z_k = x_k / ico_scale[k]) as O_RL = sum_k w_k u_k (u_k = x_k / actor_scale[k]):
    w_k = rho_k actor_scale[k] / ico_scale[k] (a scale is 1 for raw inputs). Exact where the scaled
    inputs are not clipped; the reflex term rho_0 x_0 has no counterpart in the actor."""
    for k in range(w.shape[0]):
        w[k] = rho[k] * actor_scale[k] / ico_scale[k]
