"""Two aids for the compiled step loops; neither changes any arithmetic.

Array views without an owner. Each array that numba's inliner binds to a parameter name is
reference counted: an atomic increment and decrement of its owner's counter per call. The
cart-pole step made about 84 of them, a third of its time. A view with no owner (meminfo NULL)
turns each into a null test. It must not outlive the array it views: take views only of arrays
that the caller keeps alive for the whole call (arguments, or arrays allocated by an enclosing
function).

The critic grid's shape as a compile-time constant (see shape_code).
"""
import numpy as np
from numba.core import types
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array


@intrinsic
def borrowed(typingctx, arr):
    """The same array (data, shape, strides) with no owner."""
    if not isinstance(arr, types.Array):
        return None
    return arr(arr), _borrow_codegen(arr)


# The critic grid's shape as a compile-time constant. The kernel is compiled once per shape
# (numba.literally on one integer that encodes it; cached like any other signature), and its
# critic loops then run over known lengths: about a fifth faster on the cart-pole's 3x3x6x3.
MAX_DIMS, MAX_COUNT = 7, 255


def shape_code(counts):
    """One integer for a grid shape (D in the low byte, then one byte per count); 0 if the shape
    does not fit, which leaves the shape to run time."""
    counts = [int(c) for c in counts]
    if not 0 < len(counts) <= MAX_DIMS or not all(0 < c <= MAX_COUNT for c in counts):
        return 0
    code = len(counts)
    for d, n in enumerate(counts):
        code |= n << (8 * (d + 1))
    return code


def shape_of(code):
    return [(code >> (8 * (d + 1))) & 255 for d in range(code & 255)]


def _borrow_codegen(arr):
    def codegen(context, builder, signature, args):
        src = make_array(arr)(context, builder, value=args[-1])
        out = make_array(arr)(context, builder)
        populate_array(out, data=src.data, shape=src.shape, strides=src.strides,
                       itemsize=src.itemsize, meminfo=None)
        return out._getvalue()
    return codegen


def _static(code, arr, values_of):
    """A constant array for a literal non-zero shape code, else a borrowed view of arr."""
    if not isinstance(code, types.IntegerLiteral) or arr != types.Array(types.int64, 1, "C"):
        return None
    if code.literal_value == 0:
        return arr(code, arr), _borrow_codegen(arr)
    values = np.asarray(values_of(shape_of(code.literal_value)), dtype=np.int64)

    def codegen(context, builder, signature, args):
        return context.make_constant_array(builder, arr, values)

    return arr(code, arr), codegen


@intrinsic
def static_counts(typingctx, code, counts):
    """Bases per dimension: constants for a literal shape code, else counts (borrowed)."""
    return _static(code, counts, lambda c: c)


@intrinsic
def static_offsets(typingctx, code, offsets):
    """Offsets of each dimension's factors: constants for a literal shape code, else offsets."""
    return _static(code, offsets, lambda c: np.concatenate([[0], np.cumsum(c)[:-1]]))
