"""Palette edits as undo steps: adding, changing and removing a world's colours, voxels and light included."""

import json
import sqlite3

import numpy as np
import pytest

from tests.storage.sealing import reseal
from voxedit.blocks import block_id
from voxedit.edit import History, add_colour, remove_colour, update_colour
from voxedit.storage import DamagedChunkError, WorldDocument, open_world, save_world
from voxedit.terrain import TerrainGenerator
from voxedit.world import World
from voxedit.world.palette_effects import chunks_using

from ..world.test_palette import assert_light_matches_reference, scene

STONE = block_id("stone")
LO, HI = (-36, 0, -36), (36, 256, 36)


def snapshot(world):
    return (world.palette.blocks(), world.get_region(LO, HI), *world.get_light_region(LO, HI))


def assert_same(a, b):
    assert a[0] == b[0]
    for x, y in zip(a[1:], b[1:]):
        np.testing.assert_array_equal(x, y)


def test_adding_and_changing_a_colour_undo_and_redo_exactly():
    world = World()
    history = History(world)
    start = snapshot(world)
    lamp, added = add_colour(world, (250, 230, 160), "lamp")
    history.push(added, "Add colour")
    scene(world, lamp)
    history.push(update_colour(world, "lamp", emission=12, color=(255, 200, 100)), "Edit colour")
    assert world.blocklight(-9, 20, -10) == 11 and world.palette["lamp"].color == (255, 200, 100)
    assert_light_matches_reference(world)
    lit = snapshot(world)
    history.undo()
    assert world.blocklight(-9, 20, -10) == 0 and world.palette["lamp"].color == (250, 230, 160)
    assert_light_matches_reference(world)
    history.redo()
    assert_same(snapshot(world), lit)
    history.undo()
    history.undo()  # the colour goes again (its voxels were placed outside the history: they stay)
    assert "lamp" not in world.palette and len(world.palette) == len(start[0])


def test_removing_a_used_colour_needs_a_replacement_that_takes_its_voxels_and_light():
    world = World()
    lamp = world.palette.add((250, 230, 160), "lamp", emission=13)
    scene(world, lamp)
    before = snapshot(world)
    with pytest.raises(ValueError, match="used in 3 chunks"):
        remove_colour(world, "lamp")
    assert_same(snapshot(world), before)  # refused: nothing changed
    history = History(world)
    history.push(remove_colour(world, "lamp", "brick"), "Delete colour")
    assert "lamp" not in world.palette and world.get_voxel(-10, 20, -10) == block_id("brick")
    assert not (world.get_region(LO, HI) == lamp).any() and world.blocklight(-9, 20, -10) == 0
    assert_light_matches_reference(world)
    replaced = snapshot(world)
    history.undo()
    assert_same(snapshot(world), before)
    history.redo()
    assert_same(snapshot(world), replaced)


def test_built_in_blocks_and_self_replacement_are_refused():
    world = World()
    red = world.palette.add((200, 0, 0))
    with pytest.raises(ValueError, match="built-in"):
        remove_colour(world, "stone", "dirt")
    with pytest.raises(ValueError, match="itself"):
        remove_colour(world, red, red)


def test_chunks_using_finds_a_colour_in_chunks_still_in_the_file(tmp_path):
    world = World()
    red = world.palette.add((200, 0, 0))
    world.set_voxel(70, 40, -70, red)
    world.set_voxel(0, 40, 0, STONE)
    document = WorldDocument()
    document.follow(world)
    save_world(world, tmp_path / "w.voxw", document=document)
    lazy = open_world(tmp_path / "w.voxw")
    assert lazy.memory_stats()["chunks"] == 0
    assert chunks_using(lazy, {red}) == {(2, 1, -3)} and lazy.memory_stats()["chunks"] == 0  # read, not kept
    history = History(lazy)
    history.push(remove_colour(lazy, red, "dirt"), "Delete colour")
    assert lazy.get_voxel(70, 40, -70) == block_id("dirt")


def test_chunks_using_finds_a_colour_in_a_generated_world_s_columns_not_made_yet(tmp_path):
    world = World(generator=TerrainGenerator(seed=3))
    document = WorldDocument()
    document.follow(world)
    red = world.palette.add((200, 0, 0))
    world.set_voxel(5, 200, 5, red)
    save_world(world, tmp_path / "g.voxw", document=document)
    back = open_world(tmp_path / "g.voxw")
    back.columns.maker = Maker(back)  # as while a streamer brings the columns in
    assert not back.columns.is_generated(0, 0)
    assert chunks_using(back, {red}) == {(0, 6, 0)}
    remove_colour(back, red, "snow")
    assert back.get_voxel(5, 200, 5) == block_id("snow") and red not in back.palette
    back.columns.maker = None
    back.columns.ensure((0, 0, 0), (64, 1, 64))
    assert not back.palette.holds_unknown(back.get_region((0, 0, 0), (64, 256, 64)))


class Maker:
    """A column maker that makes a column only when an edit asks for it now."""

    def __init__(self, world):
        self.world = world

    def make_now(self, cx, cz):
        self.world.columns.install(cx, cz, self.world.generator.column(cx, cz))


def test_a_damaged_chunk_found_while_searching_is_skipped(tmp_path):
    world = World()
    red = world.palette.add((200, 0, 0))
    world.set_voxel(5, 40, 5, red)
    world.set_voxel(70, 40, 5, red)
    save_world(world, tmp_path / "w.voxw")
    connection = sqlite3.connect(tmp_path / "w.voxw")
    connection.execute("UPDATE chunks SET blocks = x'00112233' WHERE cx = 2 AND cy = 1 AND cz = 0")
    connection.commit()
    connection.close()
    back = open_world(tmp_path / "w.voxw", skip_damaged=True)
    assert chunks_using(back, {red}) == {(0, 1, 0)} and back.damaged_chunks == [(2, 1, 0)]


def test_searching_a_big_file_reads_it_in_one_pass_and_skips_damage(tmp_path):
    """Past a few hundred unread chunks the search reads the block layers in one pass over the file."""
    world = World()
    red = world.palette.add((200, 0, 0))
    keys = [(cx, 1, cz) for cx in range(20) for cz in range(15)]
    for cx, _, cz in keys:
        world.set_voxel(32 * cx, 32, 32 * cz, STONE)
    holding = {(3, 1, 4), (19, 1, 0), (7, 1, 14)}
    for cx, _, cz in holding | {(8, 1, 8)}:
        world.set_voxel(32 * cx + 5, 33, 32 * cz + 5, red)
    save_world(world, tmp_path / "w.voxw")
    connection = sqlite3.connect(tmp_path / "w.voxw")
    connection.execute("UPDATE chunks SET blocks = x'00112233' WHERE cx = 8 AND cy = 1 AND cz = 8")
    connection.execute("UPDATE chunks SET light = x'00112233' WHERE cx = 3 AND cy = 1 AND cz = 4")
    connection.commit()
    connection.close()
    back = open_world(tmp_path / "w.voxw", skip_damaged=True)
    assert len(back.chunk_keys()) > 256
    # the damaged blocks are found; the damaged light is not looked at here, and is found when read
    assert chunks_using(back, {red}) == holding and back.damaged_chunks == [(8, 1, 8)]
    assert back.memory_stats()["chunks"] == 0
    assert back.get_voxel(32 * 3 + 5, 33, 32 * 4 + 5) == 0 and back.damaged_chunks == [(8, 1, 8), (3, 1, 4)]


def test_a_freed_id_is_no_block_until_it_is_given_again(tmp_path):
    world = World()
    red, blue = world.palette.add((200, 0, 0)), world.palette.add((0, 0, 200))
    world.set_voxel(0, 40, 0, blue)
    red_block = world.palette[red]
    remove_colour(world, red)
    with pytest.raises(ValueError, match="unknown block id 16"):
        world.set_voxel(1, 40, 0, red)
    with pytest.raises(ValueError, match="unknown block ids"):
        world.set_region((1, 40, 0), np.full((2, 2, 2), red, np.uint8))
    world.palette.restore({red: red_block})  # back, to store voxels of it
    world.set_voxel(0, 41, 0, red)
    save_world(world, tmp_path / "w.voxw")
    connection = sqlite3.connect(tmp_path / "w.voxw")  # a forged file: the palette frees red, its voxels stay
    records = json.loads(connection.execute("SELECT value FROM meta WHERE key = 'palette'").fetchone()[0])
    records[red] = None
    connection.execute("UPDATE meta SET value = ? WHERE key = 'palette'", (json.dumps(records),))
    reseal(connection)  # forged whole, checksums and all: the chunks must still be caught
    connection.commit()
    connection.close()
    with pytest.raises(DamagedChunkError, match="unknown block ids"):
        open_world(tmp_path / "w.voxw").get_voxel(0, 40, 0)
