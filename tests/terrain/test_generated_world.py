"""A World with a generator: columns appear when needed, the same in any order, and save only edits."""

import numpy as np

from voxedit.blocks import EMISSION, OPAQUE, block_id
from voxedit.kernels.light_reference import blocklight_reference, sunlight_reference
from voxedit.storage import WorldDocument, open_document, open_world, save_world
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

GEN = TerrainGenerator(seed=1, tree_density=0.3)


def test_a_column_is_generated_the_first_time_it_is_needed():
    world = World(generator=GEN)
    assert world.chunk_keys() == []
    height = int(GEN.heights(5, 5, 1, 1)[0, 0])
    assert world.get_voxel(5, height - 1, 5) != 0 and world.get_voxel(5, height + 40, 5) == 0
    assert world.columns.is_generated(0, 0) and not world.columns.is_generated(3, 3)
    assert world.sunlight(5, 250, 5) == 15


def test_generated_columns_are_neither_unsaved_nor_edited():
    world = World(generator=GEN)
    document = WorldDocument()
    document.follow(world)
    world.get_region((-32, 0, -32), (64, 256, 64))
    assert not document.modified and document.edited == set()
    world.set_voxel(3, 200, 3, "stone")
    assert document.edited == {(0, 6, 0)} and (0, 6, 0) in document.unsaved


def test_same_voxels_and_light_whatever_the_order_of_access():
    lo, hi = (-32, 0, -32), (64, 256, 64)
    a, b = World(generator=GEN), World(generator=GEN)
    for cx, cz in [(-1, -1), (0, 0), (1, 1), (1, -1), (-1, 1), (0, 1), (1, 0), (0, -1), (-1, 0)]:
        a.get_voxel(cx * 32, 0, cz * 32)
    for cx, cz in [(1, 1), (-1, 0), (0, 0), (0, -1), (-1, -1), (1, 0), (-1, 1), (0, 1), (1, -1)]:
        b.get_voxel(cx * 32, 0, cz * 32)
    np.testing.assert_array_equal(a.get_region(lo, hi), b.get_region(lo, hi))
    for x, y in zip(a.get_light_region(lo, hi), b.get_light_region(lo, hi)):
        np.testing.assert_array_equal(x, y)


def test_generated_light_is_the_full_relight_of_the_blocks():
    world = World(generator=GEN)
    world.get_region((-64, 0, -64), (96, 256, 96))  # 5 x 5 columns
    lo, hi = (-24, 0, -24), (56, 256, 56)  # well inside, so the reference's open edges do not matter
    blocks = world.get_region((-64, 0, -64), (96, 256, 96))
    sun, light = world.get_light_region((-64, 0, -64), (96, 256, 96))
    inner = tuple(slice(a + 64, b + 64) if i != 1 else slice(None) for i, (a, b) in enumerate(zip(lo, hi)))
    np.testing.assert_array_equal(sun[inner], sunlight_reference(blocks, OPAQUE)[inner])
    np.testing.assert_array_equal(light[inner], blocklight_reference(blocks, OPAQUE, EMISSION)[inner])


def test_saving_keeps_only_edits_and_the_rest_comes_back_from_the_seed(tmp_path):
    world = World(generator=GEN)
    document = WorldDocument()
    document.follow(world)
    world.get_region((-32, 0, -32), (64, 256, 64))
    world.set_region((3, 120, 3), np.full((3, 3, 3), block_id("glowstone"), np.uint8))
    save_world(world, tmp_path / "g.voxw", document=document)
    import sqlite3

    stored = sqlite3.connect(tmp_path / "g.voxw").execute("SELECT cx, cy, cz FROM chunks").fetchall()
    assert set(stored) == {(0, 3, 0)}
    back = open_world(tmp_path / "g.voxw")
    assert back.generator == GEN
    lo, hi = (-32, 0, -32), (64, 256, 64)
    np.testing.assert_array_equal(back.get_region(lo, hi), world.get_region(lo, hi))
    for x, y in zip(back.get_light_region(lo, hi), world.get_light_region(lo, hi)):
        np.testing.assert_array_equal(x, y)
    assert back.blocklight(4, 123, 4) == 14


def test_stored_chunks_of_columns_never_made_survive_a_save_as(tmp_path):
    world = World(generator=GEN)
    document = WorldDocument()
    document.follow(world)
    world.set_voxel(3, 200, 3, "glowstone")
    save_world(world, tmp_path / "a.voxw", document=document)
    back, reopened = open_document(tmp_path / "a.voxw")
    assert not back.columns.is_generated(0, 0)  # nothing read it yet: the stored chunk waits for its column
    save_world(back, tmp_path / "b.voxw", document=reopened)  # Save As, and an autosave, write complete files
    assert open_world(tmp_path / "b.voxw").get_voxel(3, 200, 3) == block_id("glowstone")
