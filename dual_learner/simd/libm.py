"""glibc's exp, log, sin and cos, inlined into the compiled kernels, bit for bit, on floats and on
`lanes` Lanes.

Numba calls libm's exp through a wrapper and a PLT jump, and the call keeps LLVM from scheduling
the critic's exponentials together. This is the same algorithm as glibc's (the table-driven exp
of glibc >= 2.28, e_exp.c) with the fused multiply-adds where glibc's x86-64 FMA build has them
(the variant glibc selects on a CPU with FMA and AVX2), so every result equals math.exp's; the
rare arguments (|x| < 2^-54, |x| >= 512, inf, NaN) go to libm itself. `test/test_libm.py` checks
the equality; engine and graph both call this, so they stay bitwise equal on any machine.
"""
import struct
from decimal import Decimal, localcontext

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from . import lanes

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
def _const(ty, v):
    """A constant of type ty (double, i64, or a vector of them, splatted)."""
    if isinstance(ty, ir.VectorType):
        return ir.Constant(ty, [v] * ty.count)
    return ir.Constant(ty, v)


class _Ops:
    """IR helpers for a double or a vector of doubles x (one lane each): the types, constants,
    LLVM's fma, fabs and copysign of that shape, and table loads."""

    def __init__(self, builder, x):
        self.b = builder
        self.lanes = x.type.count if isinstance(x.type, ir.VectorType) else 0
        d, i64 = ir.DoubleType(), ir.IntType(64)
        self.fd = ir.VectorType(d, self.lanes) if self.lanes else d
        self.fi = ir.VectorType(i64, self.lanes) if self.lanes else i64
        self.suffix = f"{'v%d' % self.lanes if self.lanes else ''}f64"

    def call(self, name, *args):
        fn = cgutils.get_or_insert_function(self.b.module, ir.FunctionType(self.fd, [self.fd] * len(args)),
                                            f"llvm.{name}.{self.suffix}")
        return self.b.call(fn, list(args))

    def fma(self, a, b, c):
        return self.call("fma", a, b, c)

    def c(self, v):
        return _const(self.fd, v)

    def ci(self, v):
        return _const(self.fi, v - (1 << 64) if v >= 1 << 63 else v)

    def gather_rows(self, tab, idx, n):
        """tab[idx + j] for j < n in each lane: n values. For vectors one n-wide load per lane (the
        entries a lookup needs sit side by side), transposed into n vectors."""
        b = self.b
        if not self.lanes:
            return [b.load(b.gep(tab, [b.add(idx, self.ci(j))])) for j in range(n)]
        et = tab.type.pointee
        i32 = ir.IntType(32)
        rows = [b.load(b.bitcast(b.gep(tab, [b.extract_element(idx, ir.Constant(i32, q))]),
                                 ir.VectorType(et, n).as_pointer()), align=8)
                for q in range(self.lanes)]
        cols = []
        for j in range(n):
            if self.lanes == 4:
                lo = b.shuffle_vector(rows[0], rows[1], ir.Constant(ir.VectorType(i32, 2), [j, n + j]))
                hi = b.shuffle_vector(rows[2], rows[3], ir.Constant(ir.VectorType(i32, 2), [j, n + j]))
                cols.append(b.shuffle_vector(lo, hi, ir.Constant(ir.VectorType(i32, 4), [0, 1, 2, 3])))
                continue
            v = ir.Constant(ir.VectorType(et, self.lanes), ir.Undefined)
            for q in range(self.lanes):
                v = b.insert_element(v, b.extract_element(rows[q], ir.Constant(i32, j)), ir.Constant(i32, q))
            cols.append(v)
        return cols


def _exp_ir(builder, x, tab):
    """glibc's exp on x (a double, or a vector of doubles, one lane each): returns (result,
    special), special marking the lanes outside the fast range (|x| < 2^-54, |x| >= 512, inf,
    NaN), whose result is to be taken from libm instead."""
    o = _Ops(builder, x)
    fma, c, ci = o.fma, o.c, o.ci
    abstop = builder.and_(builder.lshr(builder.bitcast(x, o.fi), ci(52)), ci(0x7FF))
    # Unsigned: also true below 2^-54, where the subtraction wraps (0x3C9 = top12(2^-54),
    # 0x3F = top12(512) - top12(2^-54)).
    special = builder.icmp_unsigned(">=", builder.sub(abstop, ci(0x3C9)), ci(0x3F))
    # x = k ln2/N + r; exp(x) = 2^(k/N) exp(r), 2^(k/N) = scale (1 + tail).
    kd = fma(x, c(INVLN2N), c(SHIFT))
    ki = builder.bitcast(kd, o.fi)
    kd = builder.fsub(kd, c(SHIFT))
    r = fma(kd, c(NEGLN2LON), fma(kd, c(NEGLN2HIN), x))
    idx = builder.shl(builder.and_(ki, ci(N - 1)), ci(1))
    tail, sb = o.gather_rows(tab, idx, 2)
    tail = builder.bitcast(tail, o.fd)
    scale = builder.bitcast(builder.add(sb, builder.shl(ki, ci(52 - TABLE_BITS))), o.fd)
    r2 = builder.fmul(r, r)
    tmp = fma(builder.fmul(r2, r2), fma(r, c(C5), c(C4)),
              fma(fma(r, c(C3), c(C2)), r2, builder.fadd(tail, r)))
    return fma(scale, tmp, scale), special


def _libm_call(builder, name, v):
    d = ir.DoubleType()
    return builder.call(builder.module.declare_intrinsic(f"llvm.{name}", [d], ir.FunctionType(d, [d])), [v])


def _libm_function(ir_of, name):
    """An intrinsic f(x, table) for x a float or Lanes: the result of ir_of(builder, x, table
    pointer) -> (result, special), with the special lanes redone by libm's `name`."""
    @intrinsic
    def _f(typingctx, x, table):
        if x == lanes.lanes_t:
            sig = lanes.lanes_t(x, table)
        elif isinstance(x, types.Float):
            sig = types.float64(x, table)
        else:
            return None

        def codegen(context, builder, signature, args):
            v = args[0] if x == lanes.lanes_t else context.cast(builder, args[0], signature.args[0], types.float64)
            tab = context.make_array(signature.args[1])(context, builder, args[1]).data
            res, special = ir_of(builder, v, tab)
            return _redo_special(builder, name, v, res, special)
        return sig, codegen
    return _f


def _redo_special(builder, name, v, res, special):
    """res, with libm's `name` of v where special holds (for a vector, lane by lane)."""
    out = cgutils.alloca_once_value(builder, res)
    if not isinstance(v.type, ir.VectorType):
        with cgutils.if_unlikely(builder, special):
            builder.store(_libm_call(builder, name, v), out)
        return builder.load(out)
    with cgutils.if_unlikely(builder, lanes.any_ir(builder, special)):
        for q in range(v.type.count):
            lane = ir.Constant(ir.IntType(32), q)
            with builder.if_then(builder.extract_element(special, lane)):
                redo = _libm_call(builder, name, builder.extract_element(v, lane))
                builder.store(builder.insert_element(builder.load(out), redo, lane), out)
    return builder.load(out)


_exp = _libm_function(_exp_ir, "exp")


@njit(cache=True, inline="always")
def exp(x):
    """exp(x), equal to glibc's (FMA build) for every x; x a float or `lanes` Lanes."""
    return _exp(x, T)


@njit(cache=True, inline="always")
def exp4(y, off):
    """y[off:off + 4] = exp(y[off:off + 4]), each value equal to `exp`'s."""
    lanes.store(y, off, _exp(lanes.load(y, off), T))


# glibc's sin and cos for |x| < 0.855469 (s_sin.c: TAYLOR_SIN, do_sin, do_cos), with the fused
# multiply-adds of its x86-64 FMA build and its coefficients (usncs.h), both read from the
# installed libm. The table holds sin and cos of i/128, each as a double and a remainder, built
# here from the series; glibc's table (__sincostab) has the same entries except 18 remainders,
# which differ in their last bits (SC_CORRECTIONS, read by comparing with the installed libm's
# table). Lanes outside that range (tiny |x|, |x| >= 0.855469, inf, NaN) go to libm.
SC_BIG = float.fromhex("0x1.8p45")
TAYLOR_LIMIT = float.fromhex("0x1.020c49ba5e354p-3")  # 0.126
SN3, SN5 = float.fromhex("-0x1.5555555555515p-3"), float.fromhex("0x1.11110e829872fp-7")
CS2, CS4, CS6 = (float.fromhex("0x1.0p-1"), float.fromhex("-0x1.5555555555535p-5"),
                 float.fromhex("0x1.6c16bedd9e239p-10"))
S1, S2, S3, S4, S5 = (float.fromhex("-0x1.5555555555555p-3"), float.fromhex("0x1.1111111110ecep-7"),
                      float.fromhex("-0x1.a01a019db08b8p-13"), float.fromhex("0x1.71de27b9a7ed9p-19"),
                      float.fromhex("-0x1.addffc2fcdf59p-26"))
# (entry, column, difference of glibc's value from the correctly rounded one in units of the
# last place); columns: sin, sin remainder, cos, cos remainder.
SC_CORRECTIONS = ((2, 1, 1), (10, 1, 1), (23, 1, 39), (26, 3, 1), (27, 1, 1), (33, 1, 1), (34, 1, 1),
                  (36, 1, 1), (40, 1, -2), (44, 3, 1), (70, 3, 1), (75, 1, 1), (75, 3, -2), (79, 3, 1),
                  (85, 1, 1), (90, 1, -2), (94, 1, 1), (107, 1, 1))
SC_ENTRIES = 110  # |x| < 0.855469 rounds to i/128 with i <= 109
SC_STRIDE = 4


def _taylor(x, terms=40):
    """(sin x, cos x) of a Decimal x by their series (|x| < 1)."""
    s, c, t = Decimal(0), Decimal(0), Decimal(1)
    for n in range(terms):
        if n % 2 == 0:
            c += t if n % 4 == 0 else -t
        else:
            s += t if n % 4 == 1 else -t
        t = t * x / Decimal(n + 1)
    return s, c


def _sincos_table():
    out = np.zeros(SC_STRIDE * SC_ENTRIES)
    with localcontext() as ctx:
        ctx.prec = 60
        for i in range(SC_ENTRIES):
            s, c = _taylor(Decimal(i) / Decimal(128))
            sh, ch = float(s), float(c)
            out[SC_STRIDE * i: SC_STRIDE * i + 4] = sh, float(s - Decimal(sh)), ch, float(c - Decimal(ch))
    bits = out.view(np.int64)
    for i, col, ulps in SC_CORRECTIONS:
        bits[SC_STRIDE * i + col] += ulps
    return out


SC_TABLE = _sincos_table()


def _sincos_ir(builder, x, tab, want_sin):
    """glibc's sin (want_sin) or cos of x (a double or a vector of doubles): (result, special)."""
    o = _Ops(builder, x)
    hi = builder.and_(builder.lshr(builder.bitcast(x, o.fi), o.ci(32)), o.ci(0x7FFFFFFF))
    low_edge = 0x3E500000 if want_sin else 0x3E400000
    special = builder.or_(builder.icmp_unsigned("<", hi, o.ci(low_edge)),
                          builder.icmp_unsigned(">=", hi, o.ci(0x3FEB6000)))
    # do_sin(x, 0) and do_cos(x, 0).
    sin_r, cos_r = _do_sin_cos_ir(o, x, o.c(0.0), tab, builder.not_(special))
    return (sin_r if want_sin else cos_r), special


def _sincos_pair_ir(builder, x, tab):
    """(sin x, cos x, sin special, cos special) from one table lookup: the lanes where cos is
    special are among those where sin is (|x| < 2^-27 against 2^-26, or |x| >= 0.855469), and
    below 2^-26 the table index is 0 either way."""
    o = _Ops(builder, x)
    hi = builder.and_(builder.lshr(builder.bitcast(x, o.fi), o.ci(32)), o.ci(0x7FFFFFFF))
    big = builder.icmp_unsigned(">=", hi, o.ci(0x3FEB6000))
    special_sin = builder.or_(builder.icmp_unsigned("<", hi, o.ci(0x3E500000)), big)
    special_cos = builder.or_(builder.icmp_unsigned("<", hi, o.ci(0x3E400000)), big)
    sin_r, cos_r = _do_sin_cos_ir(o, x, o.c(0.0), tab, builder.not_(special_sin))
    return sin_r, cos_r, special_sin, special_cos


@intrinsic
def _sincos(typingctx, x, table):
    if x == lanes.lanes_t:
        sig = types.UniTuple(lanes.lanes_t, 2)(x, table)
    elif isinstance(x, types.Float):
        sig = types.UniTuple(types.float64, 2)(x, table)
    else:
        return None

    def codegen(context, builder, signature, args):
        v = args[0] if x == lanes.lanes_t else context.cast(builder, args[0], signature.args[0], types.float64)
        tab = context.make_array(signature.args[1])(context, builder, args[1]).data
        sin_r, cos_r, special_sin, special_cos = _sincos_pair_ir(builder, v, tab)
        res = [_redo_special(builder, "sin", v, sin_r, special_sin), _redo_special(builder, "cos", v, cos_r, special_cos)]
        return context.make_tuple(builder, signature.return_type, res)
    return sig, codegen


_sin = _libm_function(lambda builder, x, tab: _sincos_ir(builder, x, tab, True), "sin")
_cos = _libm_function(lambda builder, x, tab: _sincos_ir(builder, x, tab, False), "cos")


@njit(cache=True, inline="always")
def sin(x):
    """sin(x), equal to glibc's (FMA build) for every x; x a float or `lanes` Lanes."""
    return _sin(x, SC_TABLE)


@njit(cache=True, inline="always")
def cos(x):
    """cos(x), equal to glibc's (FMA build) for every x; x a float or `lanes` Lanes."""
    return _cos(x, SC_TABLE)


@njit(cache=True, inline="always")
def sincos(x):
    """(sin(x), cos(x)), each equal to `sin`'s and `cos`'s, sharing their table lookup; x a float
    or `lanes` Lanes."""
    return _sincos(x, SC_TABLE)


# cos beyond 0.855469 (s_sin.c's __cos: pi/2 - |x| below 2.426265, reduce_sincos below 105414350),
# as the exploration noise's cos(2 pi u) needs it: the reduced argument goes to do_sin or do_cos
# (with its remainder da), lane by lane the one glibc calls. The constants are usncs.h's (each
# found in the installed libm): pi/2 as hp0 + hp1 and as mp1 + mp2 + pp3 + pp4, 2/pi, 1.5 2^52.
HP0, HP1 = float.fromhex("0x1.921fb54442d18p+0"), float.fromhex("0x1.1a62633145c07p-54")
HPINV, TOINT = float.fromhex("0x1.45f306dc9c883p-1"), float.fromhex("0x1.8p52")
MP1, MP2 = float.fromhex("0x1.921fb58p+0"), float.fromhex("-0x1.dde973cp-27")
PP3, PP4 = float.fromhex("-0x1.cb3b398p-55"), float.fromhex("-0x1.d747f23e32ed7p-83")


def _do_sin_cos_ir(o, a, da, tab, index_ok):
    """(do_sin(a, da), do_cos(a, da)) of s_sin.c, sharing the table lookup (|a| < 0.855469 where
    index_ok; other lanes read entry 0)."""
    b, fma, c, ci = o.b, o.fma, o.c, o.ci
    aa = o.call("fabs", a)
    u = b.fadd(aa, c(SC_BIG))
    xr = b.fsub(aa, b.fsub(u, c(SC_BIG)))
    k = b.and_(b.bitcast(u, o.fi), ci(0xFFFFFFFF))
    base = b.mul(b.select(index_ok, k, ci(0)), ci(SC_STRIDE))
    sn, ssn, cs, ccs = o.gather_rows(tab, base, 4)
    neg_da = b.fneg(da)
    # do_sin: dx negated where a <= 0; below 0.126 TAYLOR_SIN(a * a, a, da).
    dx = b.select(b.fcmp_ordered("<=", a, c(0.0)), neg_da, da)
    xx = b.fmul(xr, xr)
    s = b.fadd(xr, fma(b.fmul(xr, xx), fma(xx, c(SN5), c(SN3)), dx))
    cc = fma(xr, dx, b.fmul(xx, fma(xx, fma(xx, c(CS6), c(CS4)), c(CS2))))
    cor = fma(s, cs, fma(b.fneg(cc), sn, fma(s, ccs, ssn)))
    table = o.call("copysign", b.fadd(sn, cor), a)
    a2 = b.fmul(a, a)
    p = fma(a2, fma(a2, fma(a2, fma(a2, c(S5), c(S4)), c(S3)), c(S2)), c(S1))
    taylor = b.fadd(a, fma(fma(a, p, b.fneg(b.fmul(c(0.5), da))), a2, da))
    sin_r = b.select(b.fcmp_ordered("<", aa, c(TAYLOR_LIMIT)), taylor, table)
    # do_cos: dx negated where a < 0.
    dx = b.select(b.fcmp_ordered("<", a, c(0.0)), neg_da, da)
    xc = b.fadd(xr, dx)
    xx = b.fmul(xc, xc)
    s = fma(b.fmul(xc, xx), fma(xx, c(SN5), c(SN3)), xc)
    cc = b.fmul(xx, fma(xx, fma(xx, c(CS6), c(CS4)), c(CS2)))
    ns = b.fneg(s)
    cor = fma(ns, sn, fma(b.fneg(cc), cs, fma(ns, ssn, ccs)))
    return sin_r, b.fadd(cs, cor)


def _cos_wide_ir(builder, x, tab):
    """glibc's cos for |x| < 105414350: (result, special), special marking inf, NaN and larger |x|."""
    o = _Ops(builder, x)
    b, fma, c, ci = builder, o.fma, o.c, o.ci
    hi = b.and_(b.lshr(b.bitcast(x, o.fi), ci(32)), ci(0x7FFFFFFF))
    tiny = b.icmp_unsigned("<", hi, ci(0x3E400000))
    small = b.icmp_unsigned("<", hi, ci(0x3FEB6000))
    mid = b.icmp_unsigned("<", hi, ci(0x400368FD))
    special = b.icmp_unsigned(">=", hi, ci(0x419921FB))
    # 0.855469 <= |x| < 2.426265: do_sin of pi/2 - |x| in two parts.
    y = b.fsub(c(HP0), o.call("fabs", x))
    a_mid = b.fadd(y, c(HP1))
    da_mid = b.fadd(b.fsub(y, a_mid), c(HP1))
    # reduce_sincos: x = n pi/2 + (a + da); cos x is do_sincos(a, da, n + 1).
    t = fma(x, c(HPINV), c(TOINT))
    xn = b.fsub(t, c(TOINT))
    m = b.add(b.and_(b.bitcast(t, o.fi), ci(3)), ci(1))
    nxn = b.fneg(xn)
    yr = fma(nxn, c(MP2), fma(nxn, c(MP1), x))
    t2 = fma(nxn, c(PP3), yr)
    db = fma(nxn, c(PP3), b.fsub(yr, t2))
    a_big = fma(nxn, c(PP4), t2)
    db = b.fadd(db, fma(nxn, c(PP4), b.fsub(t2, a_big)))
    zero = c(0.0)
    a = b.select(small, x, b.select(mid, a_mid, a_big))
    da = b.select(small, zero, b.select(mid, da_mid, db))
    sin_r, cos_r = _do_sin_cos_ir(o, a, da, tab, b.not_(special))
    odd = b.icmp_unsigned("!=", b.and_(m, ci(1)), ci(0))
    flip = b.icmp_unsigned("!=", b.and_(m, ci(2)), ci(0))
    big = b.not_(mid)
    use_cos = b.or_(small, b.and_(big, odd))
    r = b.select(use_cos, cos_r, sin_r)
    r = b.select(b.and_(big, flip), b.fneg(r), r)
    return b.select(tiny, c(1.0), r), special


_cos_wide = _libm_function(_cos_wide_ir, "cos")


@njit(cache=True, inline="always")
def cos_wide(x):
    """cos(x), equal to glibc's (FMA build) for every x, computed inline up to |x| < 105414350
    (`cos` covers |x| < 0.855469 with less work); x a float or `lanes` Lanes."""
    return _cos_wide(x, SC_TABLE)


# glibc's log (e_log.c of glibc >= 2.28, its FMA build): x = 2^k z, log x = k ln2 + log c +
# log1p(z/c - 1) with c from a 128-entry table, and a polynomial of its own within 2^-4 of 1. Its
# coefficients and table (__log_data) are read from the installed libm: they come from a search
# (each c chosen so that k ln2 + log c rounds exactly), not a formula. Where they are not found,
# every lane goes to libm.
LOG_OFF = 0x3FE6000000000000
LOG_LO = _bits(1.0 - 2.0 ** -4)
LOG_HI = _bits(1.0 + float.fromhex("0x1.09p-4"))
LN2HI, LN2LO = float.fromhex("0x1.62e42fefa3800p-1"), float.fromhex("0x1.ef35793c76730p-45")


def _libm_path():
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                if "/libm.so" in line or "/libm-" in line:
                    return line.split()[-1]
    except OSError:
        pass
    return None


def _log_data():
    """(A, B, table) of the installed glibc's __log_data: A the 5 coefficients of the main
    polynomial, B the 11 of the one near 1, table (invc, logc) x 128 flattened; or None."""
    path = _libm_path()
    if path is None:
        return None
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    key = struct.pack("<2d", LN2HI, LN2LO)
    at = data.find(key)
    while at >= 0:
        vals = np.frombuffer(data, np.float64, 18 + 2 * N, at) if at + 8 * (18 + 2 * N) <= len(data) else None
        if vals is not None and vals[7] == -0.5 and vals[2] != -0.5:
            A, B, tab = vals[2:7].copy(), vals[7:18].copy(), vals[18:].copy()
            invc, logc = tab[0::2], tab[1::2]
            # The table's own identity, log c = -log(1/c), and its ordering, as a check that
            # this is __log_data.
            if (np.all(np.diff(invc) < 0) and np.all((invc > 0.7) & (invc < 1.5))
                    and np.all(np.abs(logc + np.log(invc)) < 1e-15)):
                return A, B, tab
        at = data.find(key, at + 1)
    return None


_LOG = _log_data()
LOG_INLINE = _LOG is not None
LOG_A, LOG_B, LOG_TABLE = _LOG if LOG_INLINE else (np.zeros(5), np.zeros(11), np.zeros(2 * N))


def _log_ir(builder, x, tab):
    """glibc's log of x: (result, special), special marking x <= 0, subnormal, inf and NaN (and
    every lane where the table was not found)."""
    o = _Ops(builder, x)
    b, fma, c, ci = builder, o.fma, o.c, o.ci
    A, B = [float(v) for v in LOG_A], [float(v) for v in LOG_B]
    ix = b.bitcast(x, o.fi)
    top = b.lshr(ix, ci(48))
    special = b.icmp_unsigned(">=", b.sub(top, ci(0x0010)), ci(0x7FF0 - 0x0010))
    if not LOG_INLINE:
        special = b.icmp_unsigned(">=", top, ci(0))
    near = b.icmp_unsigned("<", b.sub(ix, ci(LOG_LO)), ci(LOG_HI - LOG_LO))
    # Near 1.
    r = b.fsub(x, c(1.0))
    r2 = b.fmul(r, r)
    r3 = b.fmul(r, r2)
    p = fma(r3, fma(r3, fma(r3, c(B[10]), fma(r2, c(B[9]), fma(r, c(B[8]), c(B[7])))),
                    fma(r2, c(B[6]), fma(r, c(B[5]), c(B[4])))),
            fma(r2, c(B[3]), fma(r, c(B[2]), c(B[1]))))
    w = b.fmul(r, c(2.0 ** 27))
    rhi = b.fsub(b.fadd(r, w), w)
    rlo = b.fsub(r, rhi)
    w = b.fmul(b.fmul(rhi, rhi), c(B[0]))
    hi = b.fadd(r, w)
    lo = b.fadd(b.fsub(r, hi), w)
    lo = fma(b.fmul(c(B[0]), rlo), b.fadd(rhi, r), lo)
    y_near = b.fadd(fma(r3, p, lo), hi)
    # x = 2^k z, z in [OFF, 2 OFF), r = z/c - 1 by one fma.
    tmp = b.sub(ix, ci(LOG_OFF))
    i = b.and_(b.lshr(tmp, ci(52 - TABLE_BITS)), ci(N - 1))
    kd = b.sitofp(b.ashr(tmp, ci(52)), o.fd)
    z = b.bitcast(b.sub(ix, b.and_(tmp, ci(0xFFF << 52))), o.fd)
    invc, logc = o.gather_rows(tab, b.shl(i, ci(1)), 2)
    r = fma(z, invc, c(-1.0))
    w = fma(kd, c(LN2HI), logc)
    hi = b.fadd(w, r)
    lo = fma(kd, c(LN2LO), b.fadd(b.fsub(w, hi), r))
    r2 = b.fmul(r, r)
    q = fma(r2, fma(r, c(A[4]), c(A[3])), fma(r, c(A[2]), c(A[1])))
    y = b.fadd(fma(b.fmul(r, r2), q, fma(r2, c(A[0]), lo)), hi)
    return b.select(near, y_near, y), special


_log = _libm_function(_log_ir, "log")


@njit(cache=True, inline="always")
def log(x):
    """log(x), equal to glibc's (FMA build) for every x; x a float or `lanes` Lanes."""
    return _log(x, LOG_TABLE)
