"""The inlined exp, sin and cos and the four-wide multiply-add reproduce what they replace, bit for
bit."""
import math
from decimal import Decimal, localcontext

import numpy as np
import pytest
from numba import njit

from dual_learner.simd import lanes
from dual_learner.simd.arrays import axpy4
from dual_learner.simd.lanes import WIDTH as W
from dual_learner.simd.libm import LOG_INLINE, SC_CORRECTIONS, SC_STRIDE, SC_TABLE, T, cos, cos_wide, exp, exp4, log, sin, sincos


def _has_fma():
    try:
        with open("/proc/cpuinfo") as f:
            flags = f.read()
    except OSError:
        return False
    return " fma" in flags and " avx2" in flags


@njit(cache=True)
def _inline_exp(xs, out):
    for i in range(xs.shape[0]):
        out[i] = exp(xs[i])


@njit(cache=True)
def _four_wide_exp(xs):
    for i in range(0, xs.shape[0] - W + 1, W):
        exp4(xs, i)


@njit(cache=True)
def _libm_exp(xs, out):
    for i in range(xs.shape[0]):
        out[i] = math.exp(xs[i])


def test_exp_table_is_two_to_the_i_over_128():
    # s_i (1 + tail_i) = 2^(i/128) to far better than double precision (checked in decimal).
    with localcontext() as ctx:
        ctx.prec = 40
        _check_table()


def _check_table():
    for i in (0, 1, 37, 64, 127):
        s = Decimal(float((T[2 * i + 1] + np.uint64(i << 45)).view(np.float64)))
        tail = Decimal(float(T[2 * i].view(np.float64)))
        exact = Decimal(2) ** (Decimal(i) / 128)
        assert abs(s * (1 + tail) / exact - 1) < Decimal("1e-30")
        assert abs(s / exact - 1) < Decimal(2) ** -53  # s_i: 2^(i/128) rounded


@pytest.mark.skipif(not _has_fma(), reason="glibc's FMA build of exp is the one reproduced")
def test_exp_equals_libm_bitwise():
    rng = np.random.default_rng(7)
    special = [0.0, -0.0, 1e-300, -1e-17, 2.0 ** -54, -2.0 ** -54, 2.0 ** -53, 511.99, -511.99,
               512.0, -512.0, -745.2, -745.13, -708.5, 709.7, 710.0, np.inf, -np.inf, np.nan,
               5e-324]
    xs = np.concatenate([
        -rng.random(1_000_000) * 30.0,           # the critic's -q^2
        -rng.random(200_000) ** 2 * 800.0,
        rng.normal(0.0, 5.0, 200_000),
        np.array(special)])
    rng.shuffle(xs)  # the rare arguments land in every lane of exp4
    xs = np.concatenate([xs, -np.ones(-len(xs) % W)])
    a, b = np.empty_like(xs), np.empty_like(xs)
    _inline_exp(xs, a)
    _libm_exp(xs, b)
    c = xs.copy()
    _four_wide_exp(c)
    for got in (a, c):
        same = (got.view(np.uint64) == b.view(np.uint64)) | (np.isnan(got) & np.isnan(b))
        assert same.all(), xs[~same][:5]


@njit(cache=True)
def _axpy_blocks(y, yo, a, x, xo, n):
    for k in range(0, n, W):
        axpy4(y, yo + k, a, x, xo + k)


def test_axpy4_equals_the_scalar_loop_bitwise():
    rng = np.random.default_rng(3)
    n = 5 * W
    x = rng.normal(size=n + 20)
    y = rng.normal(size=n + 10)
    a = rng.normal()
    want = y.copy()
    want[5:5 + n] = want[5:5 + n] + a * x[11:11 + n]
    got = y.copy()
    _axpy_blocks(got, 5, a, x, 11, n)
    assert got.view(np.uint64).tolist() == want.view(np.uint64).tolist()
    # Entries outside the n written are untouched.
    assert (got[:5] == y[:5]).all() and (got[5 + n:] == y[5 + n:]).all()


def test_sincos_table_is_sin_and_cos_of_i_over_128():
    # Each entry's double plus remainder equals sin or cos of i/128 to ~2^-100 (checked in decimal);
    # the double is the correctly rounded value; only the listed remainders are off their
    # correctly rounded value, and by a few units in their last place.
    with localcontext() as ctx:
        ctx.prec = 50
        corrected = {(i, c) for i, c, _ in SC_CORRECTIONS}
        for i in (1, 2, 23, 40, 64, 75, 109):
            x = Decimal(i) / 128
            s, c = _series(x)
            for col, exact in ((0, s), (2, c)):
                hi, lo = Decimal(float(SC_TABLE[SC_STRIDE * i + col])), Decimal(float(SC_TABLE[SC_STRIDE * i + col + 1]))
                assert abs(hi + lo - exact) < Decimal(2) ** -95
                assert float(exact) == float(hi)
                if (i, col + 1) not in corrected:
                    assert float(exact - hi) == float(lo)


def _series(x):
    s, c, t = Decimal(0), Decimal(0), Decimal(1)
    for n in range(40):
        if n % 2 == 0:
            c += t if n % 4 == 0 else -t
        else:
            s += t if n % 4 == 1 else -t
        t = t * x / (n + 1)
    return s, c


@njit(cache=True)
def _inline_sincos(xs, s, c):
    for i in range(xs.shape[0]):
        s[i] = sin(xs[i])
        c[i] = cos(xs[i])


@njit(cache=True)
def _lanes_sincos(xs, s, c):
    for i in range(0, xs.shape[0] - W + 1, W):
        v = lanes.load(xs, i)
        lanes.store(s, i, sin(v))
        lanes.store(c, i, cos(v))


@njit(cache=True)
def _inline_pair(xs, s, c):
    for i in range(xs.shape[0]):
        s[i], c[i] = sincos(xs[i])


@njit(cache=True)
def _lanes_pair(xs, s, c):
    for i in range(0, xs.shape[0] - W + 1, W):
        sv, cv = sincos(lanes.load(xs, i))
        lanes.store(s, i, sv)
        lanes.store(c, i, cv)


@njit(cache=True)
def _libm_sincos(xs, s, c):
    for i in range(xs.shape[0]):
        s[i] = math.sin(xs[i])
        c[i] = math.cos(xs[i])


@pytest.mark.skipif(not _has_fma(), reason="glibc's FMA build of sin and cos is the one reproduced")
def test_sin_cos_equal_libm_bitwise():
    rng = np.random.default_rng(11)
    edges = [0.0, -0.0, 5e-324, 1e-300, 2.0 ** -27, -2.0 ** -27, 2.0 ** -26, 0.126, -0.126,
             2.0 ** -26.5, -2.0 ** -26.5, np.nextafter(0.126, 0.0), 0.85546875, np.nextafter(0.85546875, 0.0), -0.855, 3.0, -1e10,
             np.inf, -np.inf, np.nan] + [(i + 0.5) / 128 for i in range(110)]
    xs = np.concatenate([
        rng.normal(0.0, 0.05, 400_000),           # the cart-pole's angles, RK4 stages
        rng.uniform(-0.86, 0.86, 400_000),        # every table entry, both signs
        rng.uniform(-4.0, 4.0, 50_000),           # outside the range: libm's own result
        np.array(edges)])
    rng.shuffle(xs)
    xs = np.concatenate([xs, np.zeros(-len(xs) % W)])
    want_s, want_c = np.empty_like(xs), np.empty_like(xs)
    _libm_sincos(xs, want_s, want_c)
    for fn in (_inline_sincos, _lanes_sincos, _inline_pair, _lanes_pair):
        got_s, got_c = np.empty_like(xs), np.empty_like(xs)
        fn(xs, got_s, got_c)
        for got, want in ((got_s, want_s), (got_c, want_c)):
            same = (got.view(np.uint64) == want.view(np.uint64)) | (np.isnan(got) & np.isnan(want))
            assert same.all(), (fn.__name__, xs[~same][:5])


@njit(cache=True)
def _inline_log_cos(xs, ys, out_log, out_cos):
    for i in range(xs.shape[0]):
        out_log[i] = log(xs[i])
        out_cos[i] = cos_wide(ys[i])


@njit(cache=True)
def _lanes_log_cos(xs, ys, out_log, out_cos):
    for i in range(0, xs.shape[0] - W + 1, W):
        lanes.store(out_log, i, log(lanes.load(xs, i)))
        lanes.store(out_cos, i, cos_wide(lanes.load(ys, i)))


@njit(cache=True)
def _libm_log_cos(xs, ys, out_log, out_cos):
    for i in range(xs.shape[0]):
        out_log[i] = math.log(xs[i])
        out_cos[i] = math.cos(ys[i])


def _same(a, b):
    return (a.view(np.uint64) == b.view(np.uint64)) | (np.isnan(a) & np.isnan(b))


@pytest.mark.skipif(not (_has_fma() and LOG_INLINE), reason="glibc's FMA build of log and cos is the one reproduced")
def test_log_and_wide_cos_equal_libm_bitwise():
    # The noise's arguments (u in (0, 1], 2 pi u) and beyond: near 1, tiny, huge, negative,
    # each branch's edges; scripts/check_noise_libm.py compares all 2^32 of the noise's uniforms.
    rng = np.random.default_rng(11)
    k = rng.integers(0, 2 ** 32, 400_000).astype(np.float64)
    edges_x = [1.0, 0.9375, 1.0 + float.fromhex("0x1.09p-4"), np.nextafter(0.9375, 0), 2.0 ** -32, 5e-324, 1e-310, 0.0, -0.0,
               -1.0, np.inf, -np.inf, np.nan, 1e300, 0.5, 2.0]
    edges_y = [0.0, -0.0, 1e-9, 2.0 ** -27, 0.855469, 0.8554, 0.8555, 2.426265, 2.4262, 2.4263, -2.0, -6.0,
               105414350.0, 105414349.0, 2e8, np.inf, np.nan, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi]
    xs = np.concatenate([(k + 1.0) * 2.0 ** -32, rng.uniform(0.93, 1.07, 100_000),
                         np.exp(rng.uniform(-700, 700, 100_000)), edges_x])
    ys = np.concatenate([6.283185307179586 * ((k + 0.5) * 2.0 ** -32), rng.uniform(-40, 40, 100_000),
                         rng.uniform(-1e8, 1e8, 100_000), edges_y])
    n = max(len(xs), len(ys))
    n += -n % W
    xs = np.resize(xs, n)
    ys = np.resize(ys, n)
    rng.shuffle(xs)
    rng.shuffle(ys)  # the rare arguments land in every lane
    outs = [np.empty((2, n)) for _ in range(3)]
    _inline_log_cos(xs, ys, *outs[0])
    _lanes_log_cos(xs, ys, *outs[1])
    _libm_log_cos(xs, ys, *outs[2])
    for got in outs[:2]:
        for j, arg in ((0, xs), (1, ys)):
            same = _same(got[j], outs[2][j])
            assert same.all(), arg[~same][:5]
