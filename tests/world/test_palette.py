"""A palette per world: worlds with different palettes side by side, and what a palette change does."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from voxedit.blocks import Palette, block_id
from voxedit.kernels.gather import present_ids, slots_holding
from voxedit.kernels.light_reference import blocklight_reference, sunlight_reference
from voxedit.kernels.mesh_reference import visible_faces
from voxedit.meshing import Snapshot, mesh, mesh_voxels
from voxedit.world import World
from voxedit.world.chunk import chunk_keys_in

STONE = block_id("stone")
LO, HI = (-36, 0, -36), (36, 256, 36)


def assert_light_matches_reference(world):
    blocks = world.get_region(LO, HI)
    sun, block = world.get_light_region(LO, HI)
    np.testing.assert_array_equal(sun, sunlight_reference(blocks, world.palette.opaque))
    np.testing.assert_array_equal(block, blocklight_reference(blocks, world.palette.opaque, world.palette.emission))


def scene(world, special):
    """A roof over a room with `special` voxels in three chunks, and some on open ground."""
    world.set_region((-20, 40, -20), np.full((40, 1, 40), STONE, np.uint8))
    world.set_region((-20, 10, -20), np.full((40, 1, 40), STONE, np.uint8))
    for x, y, z in ((-10, 20, -10), (5, 35, 7), (12, 11, -3), (0, 60, 0)):
        world.set_voxel(x, y, z, special)


def test_two_worlds_with_different_palettes_mesh_and_light_each_by_its_own():
    red, lamp = World(), World()
    a = red.palette.add((255, 0, 0))  # opaque, dark
    b = lamp.palette.add((255, 240, 160, 90), emission=15)  # see-through light
    assert a == b == 16
    for world in (red, lamp):
        scene(world, 16)
    assert red.blocklight(-9, 20, -10) == 0 and lamp.blocklight(-9, 20, -10) == 14
    assert red.sunlight(0, 59, 0) == 14 and lamp.sunlight(0, 59, 0) == 15  # shaded, or sun straight through
    for world in (red, lamp, red):  # one after the other in one process: nothing global leaks between them
        assert_light_matches_reference(world)
        voxels = world.get_region((-12, 18, -12), (-8, 22, -8))
        faces = {k: v[0] for k, v in visible_faces(voxels, world.palette.opaque, "culled").items()}
        meshed = mesh_voxels(voxels, "culled", palette=world.palette)
        assert len(meshed) == len(faces)
    # the stone around a see-through voxel shows faces into it; around an opaque one it does not
    assert len(lamp.mesh_chunk(0, 0, 0)) > len(red.mesh_chunk(0, 0, 0))
    packed = mesh(Snapshot(*lamp.padded_chunk(-1, 0, -1)), tables=lamp.palette.tables)
    assert len(packed.translucent) == 6  # the lamp's faces go to the blended pass
    with pytest.raises(ValueError):
        World().set_voxel(0, 0, 0, 16)  # an id a fresh world's palette does not have


def test_a_colour_change_remeshes_nothing():
    world = World()
    paint = world.palette.add((10, 200, 10))
    scene(world, paint)
    heard = []
    world.add_listener(heard.append)
    versions = {k: world.chunk_version(k) for k in world.chunk_keys()}
    light = world.get_light_region(LO, HI)
    world.palette.update(paint, color=(200, 10, 10))
    world.palette.update("stone", color=(90, 90, 90))
    assert [c.palette for c in heard] == [{paint}, {STONE}]
    assert all(not c.remesh and not c.written and not c.edited for c in heard)
    assert {k: world.chunk_version(k) for k in world.chunk_keys()} == versions
    np.testing.assert_array_equal(world.get_light_region(LO, HI)[1], light[1])


def test_a_new_entry_remeshes_nothing():
    world = World()
    heard = []
    world.add_listener(heard.append)
    added = world.palette.add((1, 2, 3))
    assert len(heard) == 1 and heard[0].palette == {added} and not heard[0].remesh


def test_moving_between_passes_remeshes_only_the_chunks_holding_the_id():
    world = World()
    paint = world.palette.add((10, 200, 10))
    scene(world, paint)
    heard = []
    world.add_listener(heard.append)
    world.palette.update(paint, color=(10, 200, 10, 100), opaque=False)
    change = heard[-1]
    holding = {(-1, 0, -1), (0, 1, 0), (0, 0, -1), (0, 1, 0)}
    assert world.chunks_holding({paint}) == holding
    assert holding <= change.remesh  # and, as it turned see-through, the neighbours and the light around it
    heard.clear()
    world.palette.update(paint, opaque=True, color=(10, 200, 10, 255))
    world.palette.update(paint, opaque=False)  # see-through-ness alone: alpha 255, not opaque (like leaves)
    heard.clear()
    world.palette.update(paint, color=(10, 200, 10, 120))  # into the blended pass, opacity unchanged
    assert heard[-1].remesh == holding and not heard[-1].written


def snapshot_meshes(world, keys):
    return {k: mesh(Snapshot(*world.padded_chunk(*k)), tables=world.palette.tables) for k in keys}


def same_mesh(a, b):
    return np.array_equal(a.opaque, b.opaque) and np.array_equal(a.translucent, b.translucent)


changes = st.lists(
    st.tuples(st.sampled_from(["a", "b"]), st.booleans(), st.integers(0, 15), st.integers(40, 255)),
    min_size=1,
    max_size=4,
)
cells = st.lists(
    st.tuples(st.integers(-20, 19), st.integers(1, 60), st.integers(-20, 19), st.sampled_from(["a", "b"])),
    min_size=1,
    max_size=10,
)


@settings(max_examples=25, deadline=None)
@given(cells, changes)
def test_light_and_remesh_after_palette_changes_equal_a_fresh_world(placed, edits):
    """After any opacity, emission or alpha change the light is the from-scratch light, and every chunk
    whose mesh changed was reported for remeshing."""
    world = World()
    ids = {"a": world.palette.add((200, 30, 30), "a"), "b": world.palette.add((30, 30, 200, 150), "b")}
    world.set_region((-20, 30, -20), np.full((40, 1, 40), STONE, np.uint8))
    for x, y, z, name in placed:
        world.set_voxel(x, y, z, ids[name])
    keys = sorted(chunk_keys_in(LO, HI))
    heard = []
    world.add_listener(heard.append)
    for name, opaque, emission, alpha in edits:
        before = snapshot_meshes(world, keys)
        world.palette.update(ids[name], color=(9, 9, 9, alpha), opaque=opaque and alpha == 255, emission=emission)
        assert_light_matches_reference(world)
        after = snapshot_meshes(world, keys)
        reported = set().union(*(c.remesh for c in heard))
        assert {k for k in keys if not same_mesh(before[k], after[k])} <= reported
        heard.clear()


def test_chunks_holding_finds_exactly_the_chunks_with_an_id():
    world = World()
    rng = np.random.default_rng(4)
    blocks = rng.choice([0, STONE], size=(96, 64, 96)).astype(np.uint8)
    world.set_region((0, 0, 0), blocks)
    world.set_region((0, 64, 0), np.full((32, 32, 32), 7, np.uint8))  # a uniform chunk of wood
    for x, y, z, value in ((5, 5, 5, 9), (70, 40, 90, 9), (31, 31, 31, 12), (95, 63, 95, 12)):
        world.set_voxel(x, y, z, value)
    for ids in ({9}, {12}, {9, 12}, {7}, {STONE}, {3}):
        expected = {k for k in world.chunk_keys() if np.isin(world.chunk(k).blocks.view(), list(ids)).any()}
        assert world.chunks_holding(ids) == expected


def test_id_kernels_match_numpy():
    rng = np.random.default_rng(1)
    pool = rng.integers(0, 12, (6, 32, 32, 32)).astype(np.uint8)
    pool[2, 31, 31, 31] = 40
    pool[4, 0, 0, 0] = 41
    slots = np.array([5, 2, 4, 0], np.int64)
    for ids in ([40], [41], [40, 41], [12], [0, 11]):
        expected = [np.isin(pool[s], ids).any() for s in slots]
        assert list(slots_holding(pool, slots, np.array(ids, np.uint8))) == expected
    values = rng.integers(0, 256, (7, 9, 11)).astype(np.uint8)
    np.testing.assert_array_equal(present_ids(values), np.bincount(values.ravel(), minlength=256) > 0)


def test_a_palette_of_many_see_through_colours_meshes_as_the_reference():
    """Past a few see-through ids the mesher looks opacity up per cell; both ways give the reference."""
    palette = Palette()
    ids = [palette.add((i, 50, 50, 100 + i % 100)) for i in range(80)]
    rng = np.random.default_rng(3)
    voxels = rng.choice([0, 0, STONE, *ids[:5], ids[-1]], size=(20, 20, 20)).astype(np.uint8)
    faces = visible_faces(voxels, palette.opaque, "culled")
    quads = mesh_voxels(voxels, "culled", palette=palette)
    assert len(quads) == len(faces)
    assert {(int(q["x"]), int(q["y"]), int(q["z"]), int(q["face"])) for q in quads} == set(faces)
