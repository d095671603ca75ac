"""The core's equations on floats and on `lanes` Lanes alike: where a float takes a branch, Lanes
take the lane-by-lane select, with the same operations in each lane. A function written with these
helpers compiles for either type, so one function serves the one-run kernel, the graph's roles and
the four-lane kernel. (Not inlined at numba's IR level, whose inliner warns on their branches; LLVM
inlines them.)"""
import math

from numba import types, uint64
from numba.extending import overload, register_jitable

from .lanes import WIDTH, LanesType, any_set, fabs, finite, load, splat, sqrt, store, where


def select(c, a, b):
    """a where c holds, else b."""
    return a if c else b


def either(a, b):
    """a or b (for Lanes: masks of 1.0 / 0.0)."""
    return a or b


def both(a, b):
    """a and b (for Lanes: masks of 1.0 / 0.0)."""
    return a and b


def any_of(c):
    """Whether c holds (for Lanes: in any lane); a shortcut past work that would change nothing."""
    return c


def absolute(x):
    return abs(x)


def square_root(x):
    return math.sqrt(x)


def zero_like(x):
    """0.0 of x's type."""
    return 0.0


def is_finite(x):
    """Whether x is finite (for Lanes: masks of 1.0 / 0.0)."""
    return math.isfinite(x)


def weight(w, k):
    """Weight k: w[k] of an (n,) array, or the Lanes of row k of a C-contiguous (n, WIDTH) array
    (one value per lane)."""
    return w[k]


@register_jitable(inline="always")
def _row_signed(k):
    return WIDTH * k


@register_jitable(inline="always")
def _row_unsigned(k):
    return uint64(WIDTH) * k


def _row(k):
    """The offset of row k in a C-contiguous (n, WIDTH) array: a constant stride, in k's
    signedness (int64 times uint64 would be a float)."""
    return _row_unsigned if isinstance(k, types.Integer) and not k.signed else _row_signed


@overload(weight)
def _ov_weight(w, k):
    if isinstance(w, types.Array) and w.ndim == 2:
        row = _row(k)
        return lambda w, k: load(w, row(k))
    return lambda w, k: w[k]


def put_weight(w, k, value):
    """The inverse of `weight`: w[k] = value, or the lanes of row k."""
    w[k] = value


@overload(put_weight)
def _ov_put_weight(w, k, value):
    if isinstance(w, types.Array) and w.ndim == 2:
        row = _row(k)
        if isinstance(value, LanesType):
            return lambda w, k, value: store(w, row(k), value)
        return lambda w, k, value: store(w, row(k), splat(value))

    def put(w, k, value):
        w[k] = value
    return put


@overload(select)
def _ov_select(c, a, b):
    if isinstance(c, LanesType):
        return lambda c, a, b: where(c, a, b)
    return lambda c, a, b: a if c else b


@overload(either)
def _ov_either(a, b):
    if isinstance(a, LanesType):
        return lambda a, b: where(a, 1.0, b)
    return lambda a, b: a or b


@overload(both)
def _ov_both(a, b):
    if isinstance(a, LanesType):
        return lambda a, b: where(a, b, 0.0)
    return lambda a, b: a and b


@overload(any_of)
def _ov_any_of(c):
    if isinstance(c, LanesType):
        return lambda c: any_set(c)
    return lambda c: c


@overload(absolute)
def _ov_absolute(x):
    if isinstance(x, LanesType):
        return lambda x: fabs(x)
    return lambda x: abs(x)


@overload(square_root)
def _ov_square_root(x):
    if isinstance(x, LanesType):
        return lambda x: sqrt(x)
    return lambda x: math.sqrt(x)


@overload(is_finite)
def _ov_is_finite(x):
    if isinstance(x, LanesType):
        return lambda x: finite(x)
    return lambda x: math.isfinite(x)


@overload(zero_like)
def _ov_zero_like(x):
    if isinstance(x, LanesType):
        return lambda x: splat(0.0)
    return lambda x: 0.0
