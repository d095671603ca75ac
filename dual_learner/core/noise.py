"""Counter-based exploration noise: a pure function of (seed, run, stream, counter).

The graph and the batch engine draw the same numbers without sharing generator state,
and a grid can be split across processes without changing any result.
"""
import numpy as np
from numba import njit

from ..simd.generic import square_root
from ..simd.libm import cos_wide, log

_GAMMA = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_S32 = np.uint64(32)
_MASK32 = np.uint64(0xFFFFFFFF)

# Streams keep the exploration noise and the initial-state noise independent.
STREAM_EXPLORATION = 1
STREAM_INITIAL = 2


@njit(cache=True, inline="always")
def mix64(z):
    """SplitMix64's finaliser (uint64 -> uint64)."""
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


@njit(cache=True)
def stream_key(seed, run, stream):
    """Key of one noise stream; computed once per run, not per step."""
    k = mix64(np.uint64(seed) * _GAMMA + np.uint64(0x5851F42D4C957F2D))
    k = mix64(k ^ (np.uint64(run) * _GAMMA))
    return mix64(k ^ (np.uint64(stream) * _GAMMA + _GAMMA))


@njit(cache=True, inline="always")
def uniform_pair(key, counter):
    """Two uniforms in (0, 1] from one hash of (key, counter)."""
    h = mix64(key + (np.uint64(counter) + np.uint64(1)) * _GAMMA)
    u1 = (float(h >> _S32) + 1.0) * 2.3283064365386963e-10
    u2 = (float(h & _MASK32) + 0.5) * 2.3283064365386963e-10
    return u1, u2


@njit(cache=True, inline="always")
def box_muller(u1, u2):
    """A standard normal of two uniforms in (0, 1]; floats or Lanes (log and cos equal libm's)."""
    return square_root(-2.0 * log(u1)) * cos_wide(6.283185307179586 * u2)


@njit(cache=True, inline="always")
def normal(key, counter):
    """Standard normal draw number `counter` of the stream `key` (Box-Muller)."""
    u1, u2 = uniform_pair(key, counter)
    return box_muller(u1, u2)


# actor_critic.unit_draw, as the kernels read it (the schema's order).
DRAW_NORMAL, DRAW_SUM12 = 0, 1


@njit(cache=True, inline="always")
def sum12(key, counter):
    """The authors' program's unit draw: twelve uniforms summed, minus 6 (mean 0, variance 1,
    within +-6), from six hashes of the stream (counters 6 counter .. 6 counter + 5, so that
    draws never share a uniform)."""
    total = 0.0
    for j in range(6):
        u1, u2 = uniform_pair(key, 6 * counter + j)
        total += u1 + u2
    return total - 6.0


@njit(cache=True, inline="always")
def unit_draw(key, counter, kind):
    """Draw number `counter` of the stream `key`, normal (Box-Muller) or sum12 (kind: DRAW_*)."""
    return sum12(key, counter) if kind == DRAW_SUM12 else normal(key, counter)


@njit(cache=True)
def normals(seed, run, stream, start, count, kind=DRAW_NORMAL):
    """Array form, for tests and for nodes that want a block of draws."""
    key = stream_key(seed, run, stream)
    out = np.empty(count)
    for i in range(count):
        out[i] = unit_draw(key, start + i, kind)
    return out
