"""Four doubles as one value, for running four learning runs side by side in SIMD lanes.

`Lanes` is a numba type held in one LLVM <4 x double>. Its arithmetic operators work lane by
lane with the scalar operations (a separate multiply and add, no fusion, no reassociation), so
each lane computes exactly what the scalar code computes: the core's equations (e.g.
`cartpole.rk4`) run unchanged on Lanes. Comparisons give 1.0 or 0.0 in each lane (like numpy's
booleans in arithmetic), enough for `cartpole.sgn`; `where` selects lane by lane. `libm.sin` and
`libm.cos` take Lanes too.
"""
import operator

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic, models, overload, register_model

# Four doubles (one ymm register). Eight (one zmm register, AVX-512) compile and give the same
# results, but measured slower on a whole sweep (docs/PERFORMANCE.md).
WIDTH = 4
_VEC = ir.VectorType(ir.DoubleType(), WIDTH)


class LanesType(types.Type):
    def __init__(self):
        super().__init__(name="Lanes4")


lanes_t = LanesType()


@register_model(LanesType)
class _LanesModel(models.PrimitiveModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, _VEC)


def _is_num(t):
    return isinstance(t, (types.Float, types.Integer, types.Boolean))


def _as_vec(context, builder, ty, val):
    """A Lanes value, or a scalar splatted to all lanes."""
    if ty == lanes_t:
        return val
    x = context.cast(builder, val, ty, types.float64)
    v = builder.insert_element(ir.Constant(_VEC, ir.Undefined), x, ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(v, ir.Constant(_VEC, ir.Undefined),
                                  ir.Constant(ir.VectorType(ir.IntType(32), WIDTH), [0] * WIDTH))


def _operands(a, b):
    return (a == lanes_t or b == lanes_t) and (a == lanes_t or _is_num(a)) and (b == lanes_t or _is_num(b))


def _lanewise(ir_of):
    """An intrinsic f(a, b) of Lanes and numbers (splatted): ir_of(builder, x, y) on the vectors."""
    @intrinsic
    def _op(typingctx, a, b):
        if not _operands(a, b):
            return None

        def codegen(context, builder, sig, args):
            x = _as_vec(context, builder, sig.args[0], args[0])
            y = _as_vec(context, builder, sig.args[1], args[1])
            return ir_of(builder, x, y)
        return lanes_t(a, b), codegen
    return _op


def _binary(op):
    return _lanewise(lambda builder, x, y: getattr(builder, op)(x, y))


def _compare(cmp, ordered=True):
    def ir_of(builder, x, y):
        fcmp = builder.fcmp_ordered if ordered else builder.fcmp_unordered
        return builder.uitofp(fcmp(cmp, x, y), _VEC)
    return _lanewise(ir_of)


_add, _sub, _mul, _div = (_binary(op) for op in ("fadd", "fsub", "fmul", "fdiv"))
_gt, _lt, _ge, _le = (_compare(c) for c in (">", "<", ">=", "<="))
_ne = _compare("!=", ordered=False)  # as for floats, NaN != x holds


def _register(pyop, impl):
    @overload(pyop, inline="always")
    def _ov(a, b):
        if _operands(a, b):
            return lambda a, b: impl(a, b)


for _pyop, _impl in ((operator.add, _add), (operator.sub, _sub), (operator.mul, _mul),
                     (operator.truediv, _div), (operator.gt, _gt), (operator.lt, _lt),
                     (operator.ge, _ge), (operator.le, _le), (operator.ne, _ne)):
    _register(_pyop, _impl)


def _unary(ir_of, result=lanes_t):
    """An intrinsic f(v) of one Lanes value: ir_of(builder, vector) -> the result's IR."""
    @intrinsic
    def _f(typingctx, v):
        if v != lanes_t:
            return None

        def codegen(context, builder, sig, args):
            return ir_of(builder, args[0])
        return result(v), codegen
    return _f


_neg = _unary(lambda builder, v: builder.fneg(v))


@overload(operator.neg, inline="always")
def _ov_neg(a):
    if a == lanes_t:
        return lambda a: _neg(a)


@intrinsic
def splat(typingctx, x):
    """x in every lane."""
    if not _is_num(x):
        return None

    def codegen(context, builder, sig, args):
        return _as_vec(context, builder, sig.args[0], args[0])
    return lanes_t(x), codegen


@intrinsic
def lane(typingctx, v, k):
    """Lane k of v (k < 4, not checked)."""
    if v != lanes_t or not isinstance(k, types.Integer):
        return None

    def codegen(context, builder, sig, args):
        return builder.extract_element(args[0], context.cast(builder, args[1], sig.args[1], types.int32))
    return types.float64(v, k), codegen


@intrinsic
def with_lane(typingctx, v, k, x):
    """v with lane k replaced by x."""
    if v != lanes_t or not isinstance(k, types.Integer) or not _is_num(x):
        return None

    def codegen(context, builder, sig, args):
        val = context.cast(builder, args[2], sig.args[2], types.float64)
        return builder.insert_element(args[0], val, context.cast(builder, args[1], sig.args[1], types.int32))
    return lanes_t(v, k, x), codegen


def _pointer(context, builder, arrty, arr, offty, off):
    data = context.make_array(arrty)(context, builder, arr).data
    i = context.cast(builder, off, offty, types.intp)
    return builder.bitcast(builder.gep(data, [i]), _VEC.as_pointer())


def _f64_array(a):
    return isinstance(a, types.Array) and a.dtype == types.float64


@intrinsic
def load(typingctx, arr, off):
    """arr[off:off + 4] as Lanes (contiguous float64 array; no bounds check)."""
    if not _f64_array(arr) or not isinstance(off, types.Integer):
        return None

    def codegen(context, builder, sig, args):
        return builder.load(_pointer(context, builder, sig.args[0], args[0], sig.args[1], args[1]), align=8)
    return lanes_t(arr, off), codegen


@intrinsic
def store(typingctx, arr, off, v):
    """arr[off:off + 4] = v (no bounds check)."""
    if not _f64_array(arr) or not isinstance(off, types.Integer) or v != lanes_t:
        return None

    def codegen(context, builder, sig, args):
        builder.store(args[2], _pointer(context, builder, sig.args[0], args[0], sig.args[1], args[1]), align=8)
        return context.get_dummy_value()
    return types.void(arr, off, v), codegen


@intrinsic
def where(typingctx, cond, a, b):
    """Lane by lane: a where cond is non-zero, else b (cond: Lanes of 1.0 / 0.0)."""
    if cond != lanes_t or not (a == lanes_t or _is_num(a)) or not (b == lanes_t or _is_num(b)):
        return None

    def codegen(context, builder, sig, args):
        m = builder.fcmp_unordered("!=", args[0], ir.Constant(_VEC, [0.0] * WIDTH))
        return builder.select(m, _as_vec(context, builder, sig.args[1], args[1]),
                              _as_vec(context, builder, sig.args[2], args[2]))
    return lanes_t(cond, a, b), codegen


def _fabs_ir(builder, v):
    fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC]), f"llvm.fabs.v{WIDTH}f64")
    return builder.call(fn, [v])


def any_ir(builder, bits):
    """i1: whether any lane of a vector of i1 is set."""
    n = bits.type.count
    packed = builder.bitcast(builder.zext(bits, ir.VectorType(ir.IntType(8), n)), ir.IntType(8 * n))
    return builder.icmp_unsigned("!=", packed, ir.Constant(ir.IntType(8 * n), 0))


def _sqrt_ir(builder, v):
    fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC]), f"llvm.sqrt.v{WIDTH}f64")
    return builder.call(fn, [v])


_INF = ir.Constant(_VEC, [float("inf")] * WIDTH)
_ZERO = ir.Constant(_VEC, [0.0] * WIDTH)
# |v| and its square root lane by lane; 1.0 where a lane is finite, else 0.0; whether any lane is non-zero.
fabs = _unary(_fabs_ir)
sqrt = _unary(_sqrt_ir)  # IEEE's correctly rounded square root, as math.sqrt
finite = _unary(lambda builder, v: builder.uitofp(builder.fcmp_ordered("<", _fabs_ir(builder, v), _INF), _VEC))
any_set = _unary(lambda builder, m: any_ir(builder, builder.fcmp_unordered("!=", m, _ZERO)), types.boolean)
