"""Hostile .vox scenes: an import and a clip cost what the file holds, never the box around it.

The files are built here with the chunk builders of test_vox.py; a voxel's cell is worked out by a
reference of our own (MagicaVoxel's rule, cell v at floor(R (v + 0.5 - size // 2)) + t), not by the reader.
"""

import time
import tracemalloc

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.storage.test_vox import group, model, shape, transform, vox_file
from voxedit.storage import import_vox, read_vox_clip
from voxedit.storage.vox import MAX_INSTANCES, MAX_VOXELS, VoxFormatError, default_palette, read_vox, read_vox_scene
from voxedit.storage.vox_import import MAX_CHUNKS
from voxedit.world import CHUNK_SIZE, World

MIB = 2**20
ONE = model((1, 1, 1), [(0, 0, 0, 1)])


def placed(models: list[bytes], instances: list[tuple[int, tuple, int]]) -> bytes:
    """A file of `models` and a root group with one transform (translation, rotation byte) and shape per
    instance (model, translation, rotation)."""
    children = [2 + 2 * k for k in range(len(instances))]
    nodes = transform(0, 1) + group(1, children)
    for node, (index, translation, rotation) in zip(children, instances):
        frame = {"_t": " ".join(map(str, translation)), "_r": str(rotation)}
        nodes += transform(node, node + 1, frame) + shape(node + 1, index)
    return vox_file(*models, nodes)


def two_voxels(offset) -> bytes:
    """Two 1-voxel models in colours 1 and 2, the second `offset` (file axes, z up) from the first."""
    return placed([ONE, model((1, 1, 1), [(0, 0, 0, 2)])], [(0, (0, 0, 0), 4), (1, offset, 4)])


def repeated(count: int, voxel=ONE) -> bytes:
    """One model listed `count` times by one group, all at the same place."""
    return vox_file(voxel, transform(0, 1), group(1, [2] * count), transform(2, 3), shape(3))


def write(tmp_path, data: bytes, name="scene.vox"):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def peak_of(call):
    """(result, peak bytes numpy and Python allocated) of `call()`."""
    tracemalloc.start()
    try:
        result = call()
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def columns_state(world: World, cells) -> list:
    """Blocks, sun and block light of the chunk columns of `cells`, with the margin light reaches."""
    state = []
    for cx, cz in sorted({(x // CHUNK_SIZE, z // CHUNK_SIZE) for x, _, z in cells}):
        lo = (cx * CHUNK_SIZE - 16, 0, cz * CHUNK_SIZE - 16)
        hi = ((cx + 1) * CHUNK_SIZE + 16, 256, (cz + 1) * CHUNK_SIZE + 16)
        state.append((world.get_region(lo, hi), *world.get_light_region(lo, hi)))
    return state


def assert_same(a: list, b: list) -> None:
    assert len(a) == len(b)
    for one, other in zip(a, b):
        for x, y in zip(one, other):
            np.testing.assert_array_equal(x, y)


def solid_count(world: World) -> int:
    """Non-air cells of every chunk the world holds."""
    return sum(
        int(np.count_nonzero(world.get_region(np.multiply(key, CHUNK_SIZE), np.multiply(key, CHUNK_SIZE) + CHUNK_SIZE)))
        for key in world.chunk_keys()
    )


def test_two_voxels_8191_apart_import_as_two_voxels_that_undo_and_redo_exactly(tmp_path):
    """The box around them is 8192 x 1 x 8192 cells (64 MiB of indices, GBs of world): it was allocated,
    filled and committed (43 s, 4 GB); now the two voxels are written, each in its own chunk."""
    path = write(tmp_path, two_voxels((8191, 8191, 0)))
    world = World()
    cells = {(0, 64, 8191): 1, (8191, 64, 0): 2}  # file y 8191 is our z -8192: the union's corner lands at `at`
    before = columns_state(world, cells)
    result, peak = peak_of(lambda: import_vox(world, path, (0, 64, 0)))
    assert peak < 48 * MIB  # the world's own chunks and light: some 20 MiB; the box alone was 64 MiB
    assert result.edit.changed == 2 and solid_count(world) == 2
    palette = default_palette()
    for cell, index in cells.items():
        assert world.palette[world.get_voxel(*cell)].rgba == tuple(palette[index])
    after = columns_state(world, cells)
    result.edit.undo(world)
    assert_same(columns_state(world, cells), before)  # blocks and light, exactly
    assert solid_count(world) == 0
    result.edit.redo(world)
    assert_same(columns_state(world, cells), after)


def test_voxels_2_to_the_28_apart_are_placed_along_the_ground_and_refused_past_the_top(tmp_path):
    """At 2^28 - 2 apart the import took 162 s and raised a plain ValueError; the world has no bound in x
    and z, so the two voxels go in; 2^28 - 2 apart in height leaves the world, a VoxFormatError."""
    far = 2**28 - 2
    world = World()
    result = import_vox(world, write(tmp_path, two_voxels((far, 0, 0))), (0, 64, 0))
    assert result.edit.changed == 2 and world.get_voxel(0, 64, 0) and world.get_voxel(far, 64, 0)
    palette, chunks = len(world.palette), world.chunk_keys()
    with pytest.raises(VoxFormatError, match="past the top of the world"):
        import_vox(world, write(tmp_path, two_voxels((0, 0, far)), "tall.vox"), (0, 64, 0))
    assert len(world.palette) == palette and world.chunk_keys() == chunks and solid_count(world) == 2
    assert len(read_vox(tmp_path / "tall.vox")) == 2  # read as it is: two small models


def test_a_scene_taller_than_the_world_is_refused_not_cut(tmp_path):
    """It used to lose the voxels above the top without a word."""
    path = write(tmp_path, two_voxels((0, 0, 300)))
    world = World()
    with pytest.raises(VoxFormatError, match="301 cells high"):
        import_vox(world, path, (0, 0, 0))
    with pytest.raises(VoxFormatError, match="256 high"):
        read_vox_clip(path)
    assert solid_count(world) == 0 and len(world.palette) == 16


def test_a_scene_is_moved_down_to_stay_under_the_top(tmp_path):
    path = write(tmp_path, two_voxels((0, 0, 9)))  # 10 high
    world = World()
    import_vox(world, path, (5, 250, 5))
    assert world.get_voxel(5, 246, 5) and world.get_voxel(5, 255, 5) and solid_count(world) == 2


def test_the_paste_preview_of_a_sparse_scene_is_refused_before_its_box_is_made(tmp_path):
    """A clip is a box of cells: 8192 x 1 x 8192 of them for two voxels (and 2^28 for the far pair)."""
    for offset in ((8191, 8191, 0), (2**28 - 2, 0, 0)):
        path = write(tmp_path, two_voxels(offset))
        tracemalloc.start()
        try:
            with pytest.raises(VoxFormatError, match="cannot be shown for pasting"):
                read_vox_clip(path)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak < MIB
    clip = read_vox_clip(write(tmp_path, two_voxels((3, 0, 0))))  # a small one still is
    assert clip.shape == (4, 1, 1) and np.count_nonzero(clip.voxels) == 2


def test_100000_instances_are_refused_before_they_are_walked(tmp_path):
    """The file listing one model 100,000 times took 13.6 s to read; now its scene graph is counted,
    node by node, and refused long before a second passes."""
    path = write(tmp_path, repeated(100_000))
    started = time.perf_counter()
    with pytest.raises(VoxFormatError, match=f"more than {MAX_INSTANCES:,} models"):
        import_vox(World(), path, (0, 64, 0))
    assert time.perf_counter() - started < 2  # it takes some 0.1 s


def test_instances_up_to_the_bound_are_placed_and_one_more_is_refused(tmp_path):
    world = World()
    result = import_vox(world, write(tmp_path, repeated(MAX_INSTANCES)), (0, 64, 0))
    assert result.edit.changed == 1 and solid_count(world) == 1
    with pytest.raises(VoxFormatError, match="models"):
        read_vox_scene(write(tmp_path, repeated(MAX_INSTANCES + 1), "more.vox"))


def test_each_model_and_rotation_is_turned_once_and_shared_by_its_instances(tmp_path):
    three = model((3, 2, 1), [(0, 0, 0, 1), (2, 1, 0, 2), (1, 0, 0, 3)])
    rotations = [4, 20, 1 | 1 << 4, 2 | 1 << 2 | 1 << 6]  # as is; x flipped; two turns
    instances = [(0, (5 * k, 0, 0), rotations[k % 4]) for k in range(400)]
    path = write(tmp_path, placed([three], instances))
    scene = read_vox_scene(path)
    assert len(scene.parts) == 4 and len(scene.instances) == 400
    assert all(len(part.values) == 3 for part in scene.parts)
    models = read_vox(path)
    assert len({id(m.voxels) for m in models}) == 4 and not models[0].voxels.flags.writeable


def test_more_chunks_than_an_import_writes_are_refused_and_leave_the_world_alone(tmp_path):
    side = int(np.ceil(np.sqrt(MAX_CHUNKS + 1)))
    spots = [(64 * (k % side), 64 * (k // side), 0) for k in range(MAX_CHUNKS + 1)]
    path = write(tmp_path, placed([ONE], [(0, spot, 4) for spot in spots]))
    world = World()
    with pytest.raises(VoxFormatError, match=f"more than {MAX_CHUNKS:,} chunks"):
        import_vox(world, path, (0, 64, 0))
    assert solid_count(world) == 0 and len(world.palette) == 16


def test_more_voxels_placed_than_the_bound_are_refused(tmp_path):
    side = 32
    solid = model((side,) * 3, [(x, y, z, 1) for x in range(side) for y in range(side) for z in range(side)])
    count = MAX_VOXELS // side**3 + 1
    with pytest.raises(VoxFormatError, match="voxels, past"):
        import_vox(World(), write(tmp_path, repeated(count, solid)), (0, 64, 0))
    result = import_vox(World(), write(tmp_path, repeated(count - 1, solid), "fits.vox"), (0, 64, 0))
    assert result.edit.changed == side**3


def test_chunks_a_solid_fills_are_written_as_one_box_and_far_ones_apart_undoing_exactly(tmp_path):
    solid = model((40, 40, 8), [(x, y, z, 1 + x % 3) for x in range(40) for y in range(40) for z in range(8)])
    world = World()
    cells = [(x, y, z) for x in (30, 69) for y in (64, 71) for z in (30, 69)]  # its corners, in 3 x 1 x 3 chunks
    before = columns_state(world, cells)
    result = import_vox(world, write(tmp_path, vox_file(solid)), (30, 64, 30))
    assert len(result.edit.edits) == 1 and result.edit.changed == solid_count(world) == 40 * 8 * 40
    after = columns_state(world, cells)
    result.edit.undo(world)
    assert_same(columns_state(world, cells), before)
    result.edit.redo(world)
    assert_same(columns_state(world, cells), after)
    apart = import_vox(World(), write(tmp_path, two_voxels((0, 0, 200)), "apart.vox"), (0, 0, 0))
    assert len(apart.edit.edits) == 2  # one column, but a box of 201 cells for two voxels is not written


# ------------------------------------------------------------------- random scenes against a reference
def rotation_matrix(bits: int) -> np.ndarray:
    first, second = bits & 3, (bits >> 2) & 3
    matrix = np.zeros((3, 3), int)
    for row, (column, sign_bit) in enumerate(((first, 4), (second, 5), (3 - first - second, 6))):
        matrix[row, column] = -1 if bits >> sign_bit & 1 else 1
    return matrix


ROTATIONS = [b for b in range(128) if (b & 3) != 3 and (b >> 2 & 3) != 3 and (b & 3) != (b >> 2 & 3)]


def reference(models, instances) -> tuple[dict, np.ndarray]:
    """(our cell -> palette index, the lowest corner of the union of the placed boxes) by MagicaVoxel's rule
    applied to each cell: a file cell (x, y, z) is our (x, z, -y - 1)."""
    cells, corners = {}, []
    for index, translation, bits in instances:
        size, voxels = models[index]
        turn, half = rotation_matrix(bits), np.array(size) // 2

        def ours(v):
            x, y, z = np.floor(turn @ (np.array(v) + 0.5 - half)).astype(int) + translation  # noqa: B023
            return int(x), int(z), int(-y - 1)

        corners += [ours(v) for v in np.ndindex(*size)]
        held = {}
        for x, y, z, i in voxels:
            if x < size[0] and y < size[1] and z < size[2]:
                held[x, y, z] = i  # the last record of a cell is the one that counts
        cells.update({ours(v): i for v, i in held.items() if i})  # its empty cells leave earlier voxels be
    return cells, np.min(corners, axis=0)


small_model = st.tuples(
    st.tuples(st.integers(1, 4), st.integers(1, 4), st.integers(1, 3)),
    st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4), st.integers(0, 3), st.integers(0, 40)), max_size=8),
)
near = st.tuples(st.integers(-40, 40), st.integers(-40, 40), st.integers(0, 40))  # chunks written together
spot = near | st.tuples(st.integers(-3000, 3000), st.integers(-3000, 3000), st.integers(0, 40))  # or apart


@given(st.data())
def test_random_sparse_scenes_import_exactly_what_the_reference_places_and_undo_exactly(tmp_path_factory, data):
    models = data.draw(st.lists(small_model, min_size=1, max_size=3))
    instance = st.tuples(st.integers(0, len(models) - 1), spot, st.sampled_from(ROTATIONS))
    instances = data.draw(st.lists(instance, min_size=1, max_size=8))
    raw = [model(size, voxels) for size, voxels in models]
    path = write(tmp_path_factory.mktemp("scene"), placed(raw, [(m, t, r) for m, t, r in instances]))
    expected, corner = reference(models, [(m, np.array(t), r) for m, t, r in instances])
    world = World()
    cells = [tuple(np.add(np.subtract(c, corner), (0, 64, 0))) for c in expected]
    before = columns_state(world, cells)
    result = import_vox(world, path, (0, 64, 0))
    palette = default_palette()
    for cell, index in zip(cells, expected.values()):
        assert world.palette[world.get_voxel(*cell)].rgba == tuple(palette[index])
    assert solid_count(world) == len(expected) == result.edit.changed
    after = columns_state(world, cells)
    result.edit.undo(world)
    assert_same(columns_state(world, cells), before)
    result.edit.redo(world)
    assert_same(columns_state(world, cells), after)
