"""glibc's exp, inlined into the compiled kernels, bit for bit.

Numba calls libm's exp through a wrapper and a PLT jump, and the call keeps LLVM from scheduling
the critic's exponentials together. This is the same algorithm as glibc's (the table-driven exp
of glibc >= 2.28, e_exp.c) with the fused multiply-adds where glibc's x86-64 FMA build has them
(the variant glibc selects on a CPU with FMA and AVX2), so every result equals math.exp's; the
rare arguments (|x| < 2^-54, |x| >= 512, inf, NaN) go to libm itself. `test/test_libm.py` checks
the equality; engine and graph both call this, so they stay bitwise equal on any machine.
"""
import math
import struct
from decimal import Decimal, localcontext

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

TABLE_BITS = 7
N = 1 << TABLE_BITS


def _bits(d):
    return struct.unpack("<Q", struct.pack("<d", d))[0]


def _table():
    """glibc's __exp_data.tab: for i < N, the bits of tail_i and of s_i - (i << 45), where
    s_i = 2^(i/N) rounded to double and tail_i = 2^(i/N)/s_i - 1 rounded."""
    out = np.empty(2 * N, dtype=np.uint64)
    with localcontext() as ctx:
        ctx.prec = 60
        for i in range(N):
            p = Decimal(2) ** (Decimal(i) / Decimal(N))
            s = float(p)
            out[2 * i] = _bits(float((p - Decimal(s)) / Decimal(s)))
            out[2 * i + 1] = (_bits(s) - (i << (52 - TABLE_BITS))) % (1 << 64)
    return out


T = _table()
INVLN2N = float.fromhex("0x1.71547652b82fep0") * N
NEGLN2HIN = float.fromhex("-0x1.62e42fefa0000p-8")
NEGLN2LON = float.fromhex("-0x1.cf79abc9e3b3ap-47")
SHIFT = float.fromhex("0x1.8p52")
C2 = float.fromhex("0x1.ffffffffffdbdp-2")
C3 = float.fromhex("0x1.555555555543cp-3")
C4 = float.fromhex("0x1.55555cf172b91p-5")
C5 = float.fromhex("0x1.1111167a4d017p-7")
_TOP_TINY = np.uint64(0x3C9)   # top 12 bits of 2^-54
_SPAN = np.uint64(0x3F)        # top12(512) - top12(2^-54)
_EXP_MASK = np.uint64(0x7FF)
_S52 = np.uint64(52)
_S45 = np.uint64(52 - TABLE_BITS)
_IDX = np.uint64(N - 1)
_TWO = np.uint64(2)
_ONE = np.uint64(1)


@intrinsic
def fma(typingctx, a, b, c):
    """a * b + c with one rounding (llvm.fma: one instruction on a CPU with FMA)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(fn, [context.cast(builder, v, t, types.float64)
                                 for v, t in zip(args, signature.args)])
    return sig, codegen


@intrinsic
def as_bits(typingctx, x):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.uint64(types.float64), codegen


@intrinsic
def as_double(typingctx, b):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.uint64), codegen


@njit(cache=True, inline="always")
def exp(x):
    """exp(x), equal to glibc's (FMA build) for every x."""
    abstop = (as_bits(x) >> _S52) & _EXP_MASK
    # Unsigned: also true below 2^-54, where the subtraction wraps.
    if abstop - _TOP_TINY >= _SPAN:
        return math.exp(x)
    # x = k ln2/N + r; exp(x) = 2^(k/N) exp(r), 2^(k/N) = scale (1 + tail).
    kd = fma(x, INVLN2N, SHIFT)
    ki = as_bits(kd)
    kd -= SHIFT
    r = fma(kd, NEGLN2LON, fma(kd, NEGLN2HIN, x))
    idx = _TWO * (ki & _IDX)
    tail = as_double(T[idx])
    scale = as_double(T[idx + _ONE] + (ki << _S45))
    r2 = r * r
    tmp = fma(r2 * r2, fma(r, C5, C4), fma(fma(r, C3, C2), r2, tail + r))
    return fma(scale, tmp, scale)
