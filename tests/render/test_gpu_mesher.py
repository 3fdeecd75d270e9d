"""The compute-shader mesher against the CPU one (software adapter): the same culled quads, AO included."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from voxedit.blocks import ALPHA, BUILTIN, OPAQUE, block_id
from voxedit.demo import SEA_LEVEL, hills_column, hills_world
from voxedit.kernels.mesh_reference import visible_faces
from voxedit.kernels.meshing import padded_shape
from voxedit.meshing import LIT_QUAD_DTYPE, QUAD_DTYPE, mesh_voxels
from voxedit.packing import pack_quads
from voxedit.render.gpu_mesher import FULL_SUN, mesh_voxels_gpu, shared_mesher, unpack_culled
from voxedit.terrain import TerrainGenerator

STONE, WATER, GLASS, LEAVES = (block_id(n) for n in ("stone", "water", "glass", "leaves"))
SEE_THROUGH = [WATER, GLASS, LEAVES, block_id("torch")]
OPAQUES = [STONE, block_id("dirt"), block_id("grass"), block_id("glowstone")]


def records(quads: np.ndarray) -> np.ndarray:
    """Quads as a sorted array of plain rows, so meshes compare whatever their order."""
    rows = np.column_stack([quads[name] for name in QUAD_DTYPE.names[:-1]] + [quads["ao"]]).astype(np.int16)
    return rows[np.lexsort(rows.T[::-1])]


def assert_same_mesh(voxels: np.ndarray) -> None:
    np.testing.assert_array_equal(records(mesh_voxels_gpu(voxels)), records(mesh_voxels(voxels, "culled")))


def random_box(shape, seed: int, density: float, see_through: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    palette = np.where(rng.random(shape) < see_through, rng.choice(SEE_THROUGH, shape), rng.choice(OPAQUES, shape))
    return np.where(rng.random(shape) < density, palette, 0).astype(np.uint8)


def padded_from(big: np.ndarray, lo, shape) -> np.ndarray:
    """The box of `shape` at `lo` inside `big`, with its real neighbours as the border, laid out by `padded_shape`."""
    padded = np.zeros(padded_shape(shape), np.uint8)
    source = np.pad(big, 1)[tuple(slice(a, a + n + 2) for a, n in zip(lo, shape))]
    padded[:, :, : shape[2] + 2] = source
    return padded


# ------------------------------------------------------------- hand-made cases
def test_one_voxel_has_six_open_faces():
    quads = mesh_voxels_gpu(np.full((1, 1, 1), STONE, np.uint8))
    assert sorted(quads["face"]) == [0, 1, 2, 3, 4, 5]
    assert (quads["ao"] == 3).all() and (quads["du"] == 1).all() and (quads["dv"] == 1).all()


@pytest.mark.parametrize(
    "pair, faces",
    [
        ((STONE, STONE), 10),  # the shared faces are hidden
        ((WATER, WATER), 10),  # no faces inside a body of water
        ((WATER, GLASS), 12),  # different see-through blocks show each other
        ((LEAVES, STONE), 11),  # the stone shows through the leaves, not the other way
    ],
)
def test_neighbours_cull_by_opacity_and_sameness(pair, faces):
    voxels = np.array(pair, np.uint8).reshape(2, 1, 1)
    assert len(mesh_voxels_gpu(voxels)) == faces
    assert_same_mesh(voxels)


def test_ao_corner_order():
    """The +Y face of a cell with an opaque cell above its -X edge darkens corners 0 and 3, (u0, v0) and (u0, v0+1)."""
    voxels = np.zeros((2, 2, 1), np.uint8)
    voxels[1, 0, 0] = STONE
    voxels[0, 1, 0] = STONE
    quads = mesh_voxels_gpu(voxels)
    top = quads[(quads["x"] == 1) & (quads["y"] == 0) & (quads["face"] == 2)]
    assert top["ao"].tolist() == [[2, 3, 3, 2]]


@pytest.mark.parametrize("seed", range(4))
def test_small_boxes_match_the_python_reference(seed):
    voxels = random_box((4, 3, 5), seed, 0.6, 0.4)
    expected = visible_faces(voxels, OPAQUE)
    quads = mesh_voxels_gpu(voxels)
    got = {(int(q["x"]), int(q["y"]), int(q["z"]), int(q["face"])): (int(q["block"]), tuple(q["ao"])) for q in quads}
    assert len(got) == len(quads) and got == expected


def test_a_block_at_the_border_meshes_like_one_in_the_middle():
    middle, border = np.zeros((5, 5, 5), np.uint8), np.zeros((5, 5, 5), np.uint8)
    middle[2, 2, 2], border[0, 4, 2] = STONE, STONE
    a, b = mesh_voxels_gpu(middle), mesh_voxels_gpu(border)
    b["x"] += 2
    b["y"] -= 2
    np.testing.assert_array_equal(records(a), records(b))


def test_coordinates_past_31_in_a_64_box():
    voxels = np.zeros((64, 64, 64), np.uint8)
    voxels[63, 40, 33] = STONE
    voxels[0, 63, 0] = WATER
    quads = mesh_voxels_gpu(voxels)
    assert {(int(q["x"]), int(q["y"]), int(q["z"])) for q in quads} == {(63, 40, 33), (0, 63, 0)}
    assert_same_mesh(voxels)


@pytest.mark.parametrize("shape", [(0, 4, 4), (3, 3, 3), (1, 1, 64)])
def test_air_and_empty_boxes_have_no_quads(shape):
    quads = mesh_voxels_gpu(np.zeros(shape, np.uint8))
    assert quads.dtype == QUAD_DTYPE and len(quads) == 0


def test_a_solid_box_shows_only_its_outside():
    voxels = np.full((32, 32, 32), STONE, np.uint8)
    assert len(mesh_voxels_gpu(voxels)) == 6 * 32 * 32
    assert_same_mesh(voxels)


# ------------------------------------------------------------- property tests
sides = st.one_of(st.integers(1, 9), st.sampled_from([1, 16, 31, 32, 33, 63, 64]))


@settings(max_examples=12)
@given(
    shape=st.tuples(sides, sides, sides).filter(lambda s: s[0] * s[1] * s[2] <= 64 * 64 * 16),
    seed=st.integers(0, 2**32 - 1),
    density=st.sampled_from([0.05, 0.3, 0.5, 0.8, 1.0]),
    see_through=st.sampled_from([0.0, 0.3, 1.0]),
)
def test_random_boxes_match_the_cpu_mesher(shape, seed, density, see_through):
    assert_same_mesh(random_box(shape, seed, density, see_through))


@pytest.mark.parametrize(
    "density, see_through", [(0.02, 0.5), (0.5, 0.0), (0.5, 0.5), (0.97, 0.2), (1.0, 1.0)], ids=str
)
def test_random_chunks_match_the_cpu_mesher(density, see_through):
    assert_same_mesh(random_box((32, 32, 32), 7, density, see_through))


@pytest.mark.parametrize("y0", [0, 32, SEA_LEVEL - 16])
def test_hill_chunks_match_the_cpu_mesher(y0):
    column = hills_column(32, -64)  # stone, dirt, grass, sea water and caves
    assert_same_mesh(np.ascontiguousarray(column[:, y0 : y0 + 32, :]))


def test_generated_land_matches_the_cpu_mesher():
    column = TerrainGenerator(seed=1).column(-4, -4)  # land at 70..82 with trees (wood, leaves)
    assert_same_mesh(np.ascontiguousarray(column[:, 64:96, :]))
    assert_same_mesh(np.ascontiguousarray(column[:, 60:124, :]))  # a 32 x 64 x 32 box


@settings(max_examples=8)
@given(
    shape=st.tuples(st.integers(1, 20), st.integers(1, 20), st.integers(1, 40)),
    corner=st.tuples(st.integers(0, 8), st.integers(0, 8), st.integers(0, 8)),
    seed=st.integers(0, 2**32 - 1),
)
def test_a_padded_box_reads_its_real_neighbours(shape, corner, seed):
    """Meshing a box bordered by its real neighbours gives the quads the whole meshes there."""
    big_shape = tuple(c + n + 2 for c, n in zip(corner, shape))
    big = random_box(big_shape, seed, 0.5, 0.4)
    lo = tuple(c + 1 for c in corner)
    quads = shared_mesher().mesh_box(padded_from(big, lo, shape), shape[2])
    whole = mesh_voxels(big, "culled")
    inside = np.ones(len(whole), bool)
    for axis, a, n in zip("xyz", lo, shape):
        inside &= (whole[axis] >= a) & (whole[axis] < a + n)
        whole[axis] -= a
    np.testing.assert_array_equal(records(quads), records(whole[inside]))


def test_world_padded_chunk_matches_mesh_chunk():
    world = hills_world(radius=1)
    for key in [(0, 1, 0), (1, 0, -1)]:  # the sea surface, and a chunk under the hills with caves
        blocks, _ = world.padded_chunk(*key)
        expected = world.mesh_chunk(*key, method="culled")
        np.testing.assert_array_equal(records(shared_mesher().mesh_box(blocks, 32)), records(expected))


# ------------------------------------------------------------- the GPU output
def test_packed_output_is_the_renderers_quad_format_split_by_pass():
    voxels = np.ascontiguousarray(hills_column(0, 0)[:, 32:64, :])
    mesher = shared_mesher()
    padded = np.zeros(padded_shape(voxels.shape), np.uint8)
    padded[1:-1, 1:-1, 1:33] = voxels
    mesh = mesher.mesh_padded(padded, 32)
    packed = mesher.read_quads(mesh)
    opaque, blended = packed[: mesh.opaque_count], packed[mesh.opaque_count :]
    assert len(blended) > 0 and (ALPHA[opaque[:, 1] & 255] == 1).all() and (ALPHA[blended[:, 1] & 255] < 1).all()
    cpu = mesh_voxels(voxels, "culled")
    lit = np.zeros(len(cpu), LIT_QUAD_DTYPE)
    for name in QUAD_DTYPE.names:
        lit[name] = cpu[name]
    lit["sun"] = 15
    expected = pack_quads(lit)  # flip bit included
    assert (packed[:, 2] == FULL_SUN).all()
    np.testing.assert_array_equal(np.unique(packed, axis=0), np.unique(expected, axis=0))
    args = np.frombuffer(mesher.device.queue.read_buffer(mesh.args), np.uint32)
    assert args.tolist() == [6, mesh.opaque_count, 0, 0, 6, mesh.blended_count, 0, 0]


def test_buffers_are_made_once_and_reused():
    mesher = shared_mesher()
    padded = np.zeros(padded_shape((32, 32, 32)), np.uint8)
    padded[5, 5, 5] = STONE
    first = mesher.mesh_padded(padded, 32)
    padded[5, 6, 5] = WATER
    second = mesher.mesh_padded(padded, 32)
    assert (first.opaque, first.blended, first.args) == (second.opaque, second.blended, second.args)
    assert (second.opaque_count, second.blended_count) == (6, 5)  # the stone shows through the water
    assert len(unpack_culled(mesher.read_quads(second))) == 11


# ------------------------------------------------------------- input checks
@pytest.mark.parametrize(
    "voxels",
    [
        [[[1]]],
        np.zeros((4, 4), np.uint8),
        np.zeros((2, 2, 2), np.float32),
        np.zeros((65, 1, 1), np.uint8),
        np.full((2, 2, 2), -1, np.int64),
        np.full((2, 2, 2), len(BUILTIN), np.int32),
        np.full((2, 2, 2), len(BUILTIN), np.uint8),
    ],
    ids=["list", "2-D", "float", "too wide", "negative", "unknown id", "unknown uint8 id"],
)
def test_bad_input_raises_what_mesh_voxels_raises(voxels):
    with pytest.raises(ValueError) as cpu:
        mesh_voxels(voxels, "culled")
    with pytest.raises(ValueError) as gpu:
        mesh_voxels_gpu(voxels)
    assert str(gpu.value) == str(cpu.value)


def test_bool_voxels_are_block_ids_as_on_the_cpu():
    assert_same_mesh(np.random.default_rng(3).random((6, 7, 8)) < 0.5)


def test_methods():
    voxels = np.ones((2, 2, 2), np.uint8)
    with pytest.raises(ValueError) as cpu:
        mesh_voxels(voxels, "bogus")
    with pytest.raises(ValueError) as gpu:
        mesh_voxels_gpu(voxels, "bogus")
    assert str(gpu.value) == str(cpu.value)
    for method in ("naive", "greedy"):
        with pytest.raises(ValueError, match="only 'culled'"):
            mesh_voxels_gpu(voxels, method)


def test_bench_rows():
    from voxedit.bench import gpu_mesher_rows

    rows = gpu_mesher_rows(repeat=1, radius=0)
    assert rows[0].name.startswith("GPU culled mesher: ")
    assert all(r.value > 0 for r in rows[1:] if r.value is not None) and any("full reload" in r.name for r in rows)


# ------------------------------------------------------------------- light
def lit_records(packed: np.ndarray) -> np.ndarray:
    """Packed quads (opaque and see-through together) as sorted rows of their three words."""
    return packed[np.lexsort(packed.T[::-1])]


@pytest.mark.parametrize("key", [(0, 1, 0), (1, 0, -1), (-1, 1, 1)])
def test_light_matches_the_cpu_mesher_on_world_chunks(key):
    """Each corner's smooth light from the chunk's padded light, as `mesh` gives it (torches included)."""
    from voxedit.meshing import Snapshot, mesh

    world = hills_world(radius=1)
    world.set_voxel(5, 45, 5, "torch")
    world.set_region((-20, 30, 20), np.full((2, 2, 2), block_id("glowstone"), np.uint8))
    blocks, light = world.padded_chunk(*key)
    mesher = shared_mesher()
    packed = mesher.read_quads(mesher.mesh_padded(blocks, 32, light))
    cpu = mesh(Snapshot(blocks, light), "culled")
    np.testing.assert_array_equal(lit_records(packed), lit_records(np.concatenate([cpu.opaque, cpu.translucent])))


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), density=st.sampled_from([0.2, 0.5, 0.8]))
def test_light_matches_the_cpu_mesher_on_random_light(seed, density):
    from voxedit.meshing import mesh_snapshot

    rng = np.random.default_rng(seed)
    voxels = random_box((32, 32, 32), seed, density, 0.3)
    padded = np.zeros(padded_shape(voxels.shape), np.uint8)
    padded[:, :, :34] = np.pad(voxels, 1)
    light = rng.integers(0, 256, padded.shape).astype(np.uint8)
    mesher = shared_mesher()
    packed = mesher.read_quads(mesher.mesh_padded(padded, 32, light))
    cpu = pack_quads(mesh_snapshot(padded, light, "culled").quads)
    np.testing.assert_array_equal(lit_records(packed), lit_records(cpu))


def test_blended_quads_come_out_in_cell_order_every_time():
    """See-through quads blend in the order they are drawn: theirs is the same every run (cells by x, y, z)."""
    voxels = random_box((32, 32, 32), 3, 0.5, 0.6)
    padded = np.zeros(padded_shape(voxels.shape), np.uint8)
    padded[:, :, :34] = np.pad(voxels, 1)
    mesher = shared_mesher()
    runs = []
    for _ in range(3):
        mesh = mesher.mesh_padded(padded, 32)
        runs.append(mesher.read_quads(mesh)[mesh.opaque_count :])
    assert len(runs[0]) > 1000
    for other in runs[1:]:
        np.testing.assert_array_equal(other, runs[0])
    quads = unpack_culled(runs[0])
    order = ((quads["x"].astype(int) * 64 + quads["y"]) * 64 + quads["z"]) * 8 + quads["face"]
    assert (np.diff(order) > 0).all()
