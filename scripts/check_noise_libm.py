"""Every argument the exploration noise can give log and cos, checked: the inline glibc log and cos
(simd.libm, scalar and four-lane) against libm's own, bit for bit, for all 2^32 values of each
uniform of core.noise.uniform_pair. Prints the mismatches (0 expected) and the time taken."""
import argparse
import math
import os
import sys
import time

import numpy as np
from numba import njit, prange

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner.simd import lanes  # noqa: E402
from dual_learner.simd.libm import LOG_INLINE, cos_wide, log  # noqa: E402

W = lanes.WIDTH
SCALE = 2.3283064365386963e-10  # 2^-32, as uniform_pair
BLOCK = 1 << 20


@njit(cache=True, parallel=True)
def _block(first, n_blocks, bad):
    """bad[b] = (log mismatches, cos mismatches) of block b of BLOCK consecutive 32-bit values."""
    for b in prange(n_blocks):
        start = (first + b) * BLOCK
        nl = nc = 0
        for j in range(0, BLOCK, W):
            u1 = lanes.splat(0.0)
            a2 = lanes.splat(0.0)
            for q in range(W):
                k = float(start + j + q)
                u1 = lanes.with_lane(u1, q, (k + 1.0) * SCALE)
                a2 = lanes.with_lane(a2, q, 6.283185307179586 * ((k + 0.5) * SCALE))
            vl, vc = log(u1), cos_wide(a2)
            for q in range(W):
                x, y = lanes.lane(u1, q), lanes.lane(a2, q)
                want_l, want_c = math.log(x), math.cos(y)
                if log(x) != want_l or lanes.lane(vl, q) != want_l:
                    nl += 1
                if cos_wide(y) != want_c or lanes.lane(vc, q) != want_c:
                    nc += 1
        bad[b, 0] = nl
        bad[b, 1] = nc


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--fraction", type=float, default=1.0, help="check this leading fraction of the 2^32 values")
    args = ap.parse_args()
    if not LOG_INLINE:
        print("glibc's __log_data was not found in the installed libm: log goes to libm itself")
    total = int((1 << 32) // BLOCK * args.fraction)
    t0 = time.monotonic()
    bad = np.zeros((total, 2), np.int64)
    step = 64
    for first in range(0, total, step):
        n = min(step, total - first)
        _block(first, n, bad[first:first + n])
        done = first + n
        el = time.monotonic() - t0
        print(f"\r{done * BLOCK:>13,d} of {total * BLOCK:,d} values  log mismatches {bad[:, 0].sum()}  "
              f"cos mismatches {bad[:, 1].sum()}  {el:5.0f} s, {el / done * (total - done):5.0f} s left",
              end="", flush=True)
    print()
    print(f"log: {bad[:, 0].sum()} mismatches, cos: {bad[:, 1].sum()} mismatches, in {time.monotonic() - t0:.0f} s")
    return 0 if not bad.any() else 1


if __name__ == "__main__":
    sys.exit(main())
