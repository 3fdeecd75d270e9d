"""The bit intrinsics against plain numpy and Python integers."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from numba import njit

from voxedit.kernels.bits import equal32, equal64, matches32, matches64, popcount, shift_pair
from voxedit.kernels.meshing import _transpose

words = st.integers(0, 2**64 - 1)


@njit
def _scalar_ops(word, high, low, shift):
    return popcount(word), shift_pair(high, low, shift)


@njit
def _byte_ops(data, start, value):
    return (
        matches32(data, start, value),
        matches64(data, start, value),
        equal32(data, start, start + 1),
        equal64(data, start, start + 1),
    )


@given(words, words, words, st.integers(0, 63))
def test_popcount_and_funnel_shift(word, high, low, shift):
    count, shifted = _scalar_ops(*(np.uint64(n) for n in (word, high, low, shift)))
    assert count == bin(word).count("1")
    assert shifted == ((high << 64 | low) >> shift) & (2**64 - 1)


@given(st.binary(min_size=80, max_size=80), st.integers(0, 15), st.integers(0, 3))
def test_byte_masks(data, start, value):
    cells = np.frombuffer(data, np.uint8) % 4  # few distinct values, so matches are common
    got = _byte_ops(cells, start, np.uint8(value))
    window = cells[start : start + 65]

    def bits(flags):
        return sum(1 << i for i, flag in enumerate(flags) if flag)

    assert got[0] == bits(window[:32] == value)
    assert got[1] == bits(window[:64] == value)
    assert got[2] == bits(window[:32] == window[1:33])
    assert got[3] == bits(window[:64] == window[1:65])


@given(st.sampled_from([32, 64]), st.data())
def test_transpose_matches_numpy(size, data):
    rows = data.draw(st.lists(st.integers(0, 2**size - 1), min_size=size, max_size=size))
    square = np.array(rows + [0] * (64 - size), np.uint64)
    matrix = (square[:size, None] >> np.arange(size, dtype=np.uint64)) & np.uint64(1)
    _transpose(square, size)
    expected = (matrix.T.astype(np.uint64) << np.arange(size, dtype=np.uint64)).sum(axis=1)
    np.testing.assert_array_equal(square[:size], expected)
