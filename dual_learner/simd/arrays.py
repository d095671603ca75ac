"""Four-wide multiply-add on arrays, for the critic's 162-term loops.

`axpy` on one run's (n,) arrays goes four entries at a time; on (n, WIDTH) arrays (one row per
entry, one lane per run) it goes entry by entry with the lanes of each row.

Numba leaves LLVM's SLP vectorizer off, and a short loop whose length is a compile-time constant
is unrolled before the loop vectorizer sees it, so these loops ran one double at a time. Each
lane performs the scalar loop's operations (one multiply, one add, no fusion: `lanes` Lanes), so
the results are bit for bit those of the scalar loop.
"""
from numba import njit, types, uint64
from numba.extending import overload

from . import lanes

WIDTH = lanes.WIDTH


@njit(cache=True, inline="always")
def axpy4(y, y_off, a, x, x_off):
    """y[y_off + k] += a * x[x_off + k] for k < 4. y and x are contiguous float64 arrays; no
    bounds check (the caller's loop keeps within them)."""
    lanes.store(y, y_off, lanes.load(y, y_off) + a * lanes.load(x, x_off))


def axpy(y, y_off, a, x, x_off, n):
    """y[y_off + k] += a * x[x_off + k] for k < n (unsigned offsets and n): four at a time, then
    one at a time; every entry by the same multiply and add. (n, WIDTH) arrays: row by row, a
    a float or Lanes."""
    for k in range(n):
        y[y_off + k] += a * x[x_off + k]


@overload(axpy)
def _ov_axpy(y, y_off, a, x, x_off, n):
    if isinstance(y, types.Array) and y.ndim == 2:
        def rows(y, y_off, a, x, x_off, n):
            for k in range(n):
                yk, xk = uint64(WIDTH) * (y_off + k), uint64(WIDTH) * (x_off + k)
                lanes.store(y, yk, lanes.load(y, yk) + a * lanes.load(x, xk))
        return rows

    def flat(y, y_off, a, x, x_off, n):
        k = uint64(0)
        while k + uint64(WIDTH) <= n:
            axpy4(y, y_off + k, a, x, x_off + k)
            k += uint64(WIDTH)
        while k < n:
            y[y_off + k] += a * x[x_off + k]
            k += uint64(1)
    return flat
