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
from numba.core import cgutils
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


def _vconst(vt, v):
    return ir.Constant(vt, [v] * vt.count)


@intrinsic
def _exp4(typingctx, y, off, table):
    """y[off:off + 4] = exp(y[off:off + 4]): `exp` on four lanes at once (the same operations in
    each lane, so the same bits); lanes outside the fast range are redone by libm."""
    if not (isinstance(y, types.Array) and y.dtype == types.float64):
        return None
    sig = types.void(y, off, table)

    def codegen(context, builder, signature, args):
        ty, toff, tt = signature.args
        d, i64 = ir.DoubleType(), ir.IntType(64)
        vd, vi = ir.VectorType(d, 4), ir.VectorType(i64, 4)
        data = context.make_array(ty)(context, builder, args[0]).data
        p = builder.gep(data, [context.cast(builder, args[1], toff, types.intp)])
        vp = builder.bitcast(p, vd.as_pointer())
        tab = context.make_array(tt)(context, builder, args[2]).data
        fma4 = cgutils.get_or_insert_function(builder.module, ir.FunctionType(vd, [vd, vd, vd]),
                                              "llvm.fma.v4f64")

        def f(a, b, c):
            return builder.call(fma4, [a, b, c])

        def c(v):
            return _vconst(vd, v)

        x = builder.load(vp, align=8)
        xi = builder.bitcast(x, vi)
        abstop = builder.and_(builder.lshr(xi, _vconst(vi, 52)), _vconst(vi, 0x7FF))
        special = builder.icmp_unsigned(">=", builder.sub(abstop, _vconst(vi, 0x3C9)),
                                        _vconst(vi, 0x3F))
        kd = f(x, c(INVLN2N), c(SHIFT))
        ki = builder.bitcast(kd, vi)
        kd = builder.fsub(kd, c(SHIFT))
        r = f(kd, c(NEGLN2LON), f(kd, c(NEGLN2HIN), x))
        idx = builder.shl(builder.and_(ki, _vconst(vi, N - 1)), _vconst(vi, 1))
        tail = ir.Constant(vd, ir.Undefined)
        sb = ir.Constant(vi, ir.Undefined)
        for k in range(4):
            lane = ir.Constant(ir.IntType(32), k)
            ik = builder.extract_element(idx, lane)
            tk = builder.load(builder.gep(tab, [ik]))
            sk = builder.load(builder.gep(tab, [builder.add(ik, ir.Constant(i64, 1))]))
            tail = builder.insert_element(tail, builder.bitcast(tk, d), lane)
            sb = builder.insert_element(sb, sk, lane)
        scale = builder.bitcast(builder.add(sb, builder.shl(ki, _vconst(vi, 52 - TABLE_BITS))), vd)
        r2 = builder.fmul(r, r)
        tmp = f(builder.fmul(r2, r2), f(r, c(C5), c(C4)),
                f(f(r, c(C3), c(C2)), r2, builder.fadd(tail, r)))
        builder.store(f(scale, tmp, scale), vp, align=8)
        # Rare lanes (|x| < 2^-54, |x| >= 512, inf, NaN): libm, as the scalar exp does.
        any_special = builder.icmp_unsigned("!=", builder.bitcast(
            builder.zext(special, ir.VectorType(ir.IntType(8), 4)), ir.IntType(32)),
            ir.Constant(ir.IntType(32), 0))
        with cgutils.if_unlikely(builder, any_special):
            exp1 = builder.module.declare_intrinsic("llvm.exp", [d], ir.FunctionType(d, [d]))
            for k in range(4):
                lane = ir.Constant(ir.IntType(32), k)
                with builder.if_then(builder.extract_element(special, lane)):
                    builder.store(builder.call(exp1, [builder.extract_element(x, lane)]),
                                  builder.gep(p, [ir.Constant(i64, k)]))
        return context.get_dummy_value()
    return sig, codegen


@njit(cache=True, inline="always")
def exp4(y, off):
    """y[off:off + 4] = exp(y[off:off + 4]), each value equal to `exp`'s."""
    _exp4(y, off, T)
