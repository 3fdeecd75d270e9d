"""The flood-fill kernel against the plain-Python walk."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from voxedit.kernels.fill import flood_fill
from voxedit.kernels.fill_reference import flood_fill_reference


@st.composite
def boxes_with_a_start(draw):
    shape = draw(st.tuples(*(st.integers(1, 7),) * 3))
    blocks = draw(arrays(np.uint8, shape, elements=st.sampled_from([0, 1, 1, 2])))
    start = tuple(draw(st.integers(0, n - 1)) for n in shape)
    return blocks, start


@given(boxes_with_a_start(), st.integers(1, 400))
def test_fill_matches_reference(box, limit):
    blocks, start = box
    mask, count, cut_short = flood_fill(blocks, np.array(start), limit)
    taken, reference_cut = flood_fill_reference(blocks, start, limit)
    assert {tuple(int(c) for c in p) for p in np.argwhere(mask)} == taken
    assert count == len(taken) and cut_short == reference_cut


def test_fill_follows_faces_not_edges():
    blocks = np.zeros((3, 3, 1), np.uint8)
    blocks[0, 0, 0] = blocks[1, 1, 0] = blocks[1, 0, 0] = 5  # an L: (0,0) and (1,1) meet through (1,0)
    blocks[2, 2, 0] = 5  # touches the L only at a corner
    mask, count, cut_short = flood_fill(blocks, np.array([0, 0, 0]), 100)
    assert count == 3 and not mask[2, 2, 0] and not cut_short
