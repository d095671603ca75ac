"""Mixer of Eq. 10: O_COM = zeta (O_ICO + O_RL)."""
from numba import njit

from ..simd.generic import zero_like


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
