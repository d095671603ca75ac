"""Four-wide multiply-add on arrays, for the critic's 162-term loops.

Numba leaves LLVM's SLP vectorizer off, and a short loop whose length is a compile-time constant
is unrolled before the loop vectorizer sees it, so these loops ran one double at a time. Each
lane performs the scalar loop's operations (one multiply, one add, no fusion), so the results
are bit for bit those of the scalar loop.
"""
from llvmlite import ir
from numba import njit, types, uint64
from numba.extending import intrinsic

WIDTH = 4
_VEC = ir.VectorType(ir.DoubleType(), WIDTH)


def _lanes(context, builder, arrty, arr, offty, off):
    """Pointer to the 4 doubles arr[off:off + 4]."""
    data = context.make_array(arrty)(context, builder, arr).data
    i = context.cast(builder, off, offty, types.intp)
    return builder.bitcast(builder.gep(data, [i]), _VEC.as_pointer())


@intrinsic
def axpy4(typingctx, y, y_off, a, x, x_off):
    """y[y_off + k] += a * x[x_off + k] for k < 4. y and x are contiguous float64 arrays; no
    bounds check (the caller's loop keeps within them)."""
    if not (isinstance(y, types.Array) and isinstance(x, types.Array)
            and y.dtype == types.float64 and x.dtype == types.float64):
        return None
    sig = types.void(y, y_off, types.float64, x, x_off)

    def codegen(context, builder, signature, args):
        ty, tyo, ta, tx, txo = signature.args
        yp = _lanes(context, builder, ty, args[0], tyo, args[1])
        xp = _lanes(context, builder, tx, args[3], txo, args[4])
        av = builder.insert_element(ir.Constant(_VEC, ir.Undefined),
                                    context.cast(builder, args[2], ta, types.float64),
                                    ir.Constant(ir.IntType(32), 0))
        av = builder.shuffle_vector(av, ir.Constant(_VEC, ir.Undefined),
                                    ir.Constant(ir.VectorType(ir.IntType(32), WIDTH), [0] * WIDTH))
        xv = builder.load(xp, align=8)
        yv = builder.load(yp, align=8)
        builder.store(builder.fadd(yv, builder.fmul(av, xv)), yp, align=8)
        return context.get_dummy_value()
    return sig, codegen


@njit(cache=True, inline="always")
def axpy(y, y_off, a, x, x_off, n):
    """y[y_off + k] += a * x[x_off + k] for k < n (unsigned offsets and n): four at a time, then
    one at a time; every entry by the same multiply and add."""
    k = uint64(0)
    while k + uint64(WIDTH) <= n:
        axpy4(y, y_off + k, a, x, x_off + k)
        k += uint64(WIDTH)
    while k < n:
        y[y_off + k] += a * x[x_off + k]
        k += uint64(1)
