import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from voxedit.meshing import LIT_QUAD_DTYPE
from voxedit.packing import WORDS_PER_QUAD, flip_diagonal, pack_quads
from voxedit.world import World


def unpacked(packed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lit quad records and flip flags read back from packed quads by the bit layout `voxedit.meshing.packing`
    documents, as the vertex shader reads them."""
    w0, w1, w2 = (packed[:, i].astype(np.int64) for i in range(3))
    quads = np.zeros(len(packed), LIT_QUAD_DTYPE)
    quads["x"], quads["y"], quads["z"] = w0 & 31, (w0 >> 5) & 31, (w0 >> 10) & 31
    quads["face"] = (w0 >> 15) & 7
    quads["du"], quads["dv"] = ((w0 >> 18) & 31) + 1, ((w0 >> 23) & 31) + 1
    quads["block"] = w1 & 255
    for i in range(4):
        quads["ao"][:, i] = (w1 >> (8 + 2 * i)) & 3
        quads["sun"][:, i] = (w2 >> (4 * i)) & 15
        quads["blocklight"][:, i] = (w2 >> (16 + 4 * i)) & 15
    return quads, ((w0 >> 28) & 1).astype(bool)


@st.composite
def quads(draw):
    n = draw(st.integers(0, 20))
    q = np.zeros(n, LIT_QUAD_DTYPE)
    ints = lambda lo, hi: np.array(draw(st.lists(st.integers(lo, hi), min_size=n * 4, max_size=n * 4)))
    q["x"], q["y"], q["z"] = ints(0, 31)[:n], ints(0, 31)[:n], ints(0, 31)[:n]
    q["face"] = ints(0, 5)[:n]
    q["du"], q["dv"] = ints(1, 32)[:n], ints(1, 32)[:n]
    q["block"] = ints(0, 15)[:n]
    q["ao"] = ints(0, 3).reshape(n, 4)
    q["sun"] = ints(0, 15).reshape(n, 4)
    q["blocklight"] = ints(0, 15).reshape(n, 4)
    return q


@given(quads())
def test_pack_round_trip(q):
    packed = pack_quads(q)
    assert packed.shape == (len(q), WORDS_PER_QUAD) and packed.dtype == np.uint32
    back, flip = unpacked(packed)
    np.testing.assert_array_equal(back, q)
    np.testing.assert_array_equal(flip, flip_diagonal(q["ao"]))


def test_twelve_bytes_per_quad_is_three_per_vertex():
    assert WORDS_PER_QUAD * 4 / 4 == 3


def test_flip_puts_diagonal_through_the_darker_pair():
    ao = np.array([[0, 3, 3, 3], [3, 0, 3, 3], [3, 3, 3, 3]])
    # corner 0 dark: keep the 0-2 diagonal; corner 1 dark: split along 1-3
    assert flip_diagonal(ao).tolist() == [False, True, False]


def test_packs_a_real_chunk_mesh():
    world = World()
    world.set_region((0, 0, 0), np.random.default_rng(1).integers(0, 3, (32, 8, 32)).astype(np.uint8))
    mesh = world.mesh_chunk(0, 0, 0)
    back, _ = unpacked(pack_quads(mesh))
    np.testing.assert_array_equal(back, mesh)
