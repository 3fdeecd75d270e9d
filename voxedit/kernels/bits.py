"""Machine-level bit operations for the kernels, as numba intrinsics.

numba has no spelling for these, and the plain-Python equivalents cost ten
times more in the mesher's inner loops. Each lowers to generic LLVM IR
(ctpop, funnel shift, vector compare), which LLVM turns into POPCNT, SHRD and
PCMPEQB/PMOVMSKB (or their AVX forms) on x86 and into equivalents elsewhere,
so nothing here depends on the CPU. `tests/kernels/test_bits.py` checks each
against plain numpy.
"""

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.extending import intrinsic

_WORD = ir.IntType(64)


@intrinsic
def popcount(typingctx, word):
    """The number of set bits of a uint64."""
    if word != types.uint64:
        return None

    def codegen(context, builder, signature, args):
        return builder.ctpop(args[0])

    return types.uint64(types.uint64), codegen


@intrinsic
def shift_pair(typingctx, high, low, shift):
    """Bits shift .. shift + 63 of the 128-bit number high:low, for shift < 64."""
    if not (high == low == shift == types.uint64):
        return None

    def codegen(context, builder, signature, args):
        fshr = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_WORD, [_WORD] * 3), "llvm.fshr.i64")
        return builder.call(fshr, args)

    return types.uint64(types.uint64, types.uint64, types.uint64), codegen


def _load_bytes(context, builder, array_type, array, start, width):
    data = context.make_array(array_type)(context, builder, array).data
    vector = ir.VectorType(ir.IntType(8), width)
    return builder.load(builder.bitcast(builder.gep(data, [start]), vector.as_pointer()), align=1)


def _splat(context, builder, array_type, args, width):
    """The third argument, a byte, in every lane."""
    vector = ir.VectorType(ir.IntType(8), width)
    undefined = ir.Constant(vector, ir.Undefined)
    first = builder.insert_element(undefined, args[2], ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(first, undefined, ir.Constant(ir.VectorType(ir.IntType(32), width), [0] * width))


def _bytes_from(context, builder, array_type, args, width):
    """The bytes of the array from the third argument on."""
    return _load_bytes(context, builder, array_type, args[0], args[2], width)


def _byte_compare(width, operand_type, operand):
    """An intrinsic f(data, start, x) -> uint64: bit i set where data[start + i]
    equals lane i of `operand` (built from the arguments)."""

    @intrinsic
    def compare(typingctx, data, start, x):
        if not (isinstance(data, types.Array) and data.dtype == types.uint8):
            return None

        def codegen(context, builder, signature, args):
            block = _load_bytes(context, builder, signature.args[0], args[0], args[1], width)
            other = operand(context, builder, signature.args[0], args, width)
            flags = builder.icmp_unsigned("==", block, other)
            return builder.zext(builder.bitcast(flags, ir.IntType(width)), _WORD)

        return types.uint64(data, types.intp, operand_type), codegen

    return compare


# matches(data, start, value): bit i set where data[start + i] == value, for i < 32 (or 64);
# equal(data, a, b): bit i set where data[a + i] == data[b + i]. data is a flat uint8 array,
# and the caller keeps every byte read inside it.
matches32, equal32 = _byte_compare(32, types.uint8, _splat), _byte_compare(32, types.intp, _bytes_from)
matches64, equal64 = _byte_compare(64, types.uint8, _splat), _byte_compare(64, types.intp, _bytes_from)
