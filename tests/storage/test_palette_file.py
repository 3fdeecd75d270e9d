"""A world file keeps the world's palette; files saved before palettes open with the built-in one."""

import json
import sqlite3

import numpy as np
import pytest
import zstandard

from tests.storage.sealing import reseal
from tests.storage.test_world_file import HI, LO, assert_same_world, v1_world_file
from voxedit.blocks import Palette, block_id
from voxedit.storage import DamagedChunkError, WorldDocument, WorldFileError, open_document, open_world, save_world
from voxedit.world import World
from voxedit.world.chunk import SKY_LIGHT

STONE = block_id("stone")


def painted_world() -> World:
    world = World()
    ids = [
        world.palette.add((200, 10, 10), "red"),
        world.palette.add((10, 10, 200, 120)),
        world.palette.add((255, 230, 150), "lamp", emission=11),
        world.palette.add((30, 100, 30), "hedge", opaque=False),
    ]
    world.palette.update("stone", color=(90, 80, 70))
    world.palette.update("water", color=(20, 60, 220))
    rng = np.random.default_rng(3)
    world.set_region((-20, 30, -20), rng.choice([0, 0, STONE, *ids], (40, 12, 40)).astype(np.uint8))
    return world


def test_a_custom_palette_round_trips(tmp_path):
    world = painted_world()
    path = tmp_path / "painted.voxw"
    save_world(world, path)
    back = open_world(path)
    assert back.palette.blocks() == world.palette.blocks()
    assert back.palette["water"].alpha == 0.62  # the built-in's own alpha, not the rounding of its byte
    np.testing.assert_array_equal(back.palette.packed_colors(), world.palette.packed_colors())
    assert_same_world(world, back)
    lamp = back.palette["lamp"].id
    cell = tuple(int(v) for v in np.argwhere(back.get_region(LO, HI) == lamp)[0] + LO)
    back.set_voxel(*cell, 0)
    back.set_voxel(*cell, lamp)  # the opened world lights with its own palette
    assert back.blocklight(*cell) == 11


def test_a_palette_change_alone_is_unsaved_until_the_next_save(tmp_path):
    world = painted_world()
    document = WorldDocument()
    document.follow(world)
    path = tmp_path / "w.voxw"
    save_world(world, path, document=document)
    assert not document.modified
    world.palette.update("red", color=(1, 2, 3))
    assert document.modified and not document.unsaved
    save_world(world, path, document=document)  # incremental: no chunk, the palette all the same
    assert not document.modified
    assert open_world(path).palette["red"].color == (1, 2, 3)
    world.palette.update("lamp", emission=3)  # light changes with it: those chunks are saved too
    assert document.unsaved
    save_world(world, path, document=document)
    assert_same_world(world, open_world(path))


def test_files_without_a_palette_open_with_the_built_in_one(tmp_path):
    world = World()
    world.set_region((0, 0, 0), np.full((4, 4, 4), STONE, np.uint8))
    path = tmp_path / "plain.voxw"
    save_world(world, path)
    connection = sqlite3.connect(path)
    connection.execute("DELETE FROM meta WHERE key IN ('palette', 'checksums', 'world_id', 'save_id')")
    connection.execute("UPDATE meta SET value = '2' WHERE key = 'format'")  # a format-2 file from before palettes
    connection.commit()
    connection.close()
    back, document = open_document(path)
    assert back.palette.blocks() == Palette().blocks() and "palette" not in document.metadata
    assert back.get_voxel(1, 1, 1) == STONE
    frame = zstandard.ZstdCompressor(level=3).compress(np.full((32, 32, 32), STONE, np.uint8).tobytes())
    old = v1_world_file(tmp_path / "v1.voxw", {(0, 1, 0): (frame, bytes([SKY_LIGHT]))})
    assert open_world(old).palette.blocks() == Palette().blocks()


def test_ids_past_the_file_palette_are_damage(tmp_path):
    world = painted_world()
    path = tmp_path / "w.voxw"
    save_world(world, path)
    connection = sqlite3.connect(path)
    connection.execute("DELETE FROM meta WHERE key = 'palette'")
    reseal(connection)  # forged whole, checksums and all: the chunks must still be caught
    connection.commit()
    connection.close()
    back = open_world(path)  # lazily: the damage is found when the chunk is read
    with pytest.raises(DamagedChunkError, match="unknown block ids"):
        back.get_voxel(0, 35, 0)


def records():
    return World().palette.to_records() + [{"name": "red", "color": [200, 0, 0, 255], "opaque": True, "emission": 0}]


BAD_PALETTES = {
    "not-a-list": {"name": "air"},
    "empty": [],
    "air-changed": [dict(records()[0], opaque=True)] + records()[1:],
    "a-built-in-renamed": records()[:1] + [dict(records()[1], name="rock")] + records()[2:],
    "a-name-twice": records() + [records()[-1]],
    "three-bytes": records()[:-1] + [dict(records()[-1], color=[1, 2, 3])],
    "a-byte-past-255": records()[:-1] + [dict(records()[-1], color=[1, 2, 300, 255])],
    "a-float-emission": records()[:-1] + [dict(records()[-1], emission=1.5)],
    "an-opaque-see-through-colour": records()[:-1] + [dict(records()[-1], color=[1, 2, 3, 100])],
    "300-entries": records() + [dict(records()[-1], name=f"c{i}") for i in range(300)],
    "a-missing-field": records()[:-1] + [{"name": "red", "color": [1, 2, 3, 255], "opaque": True}],
}


@pytest.mark.parametrize("kind", BAD_PALETTES)
def test_a_malformed_palette_is_refused(tmp_path, kind):
    path = tmp_path / "w.voxw"
    save_world(painted_world(), path)
    connection = sqlite3.connect(path)
    connection.execute("UPDATE meta SET value = ? WHERE key = 'palette'", (json.dumps(BAD_PALETTES[kind]),))
    reseal(connection)  # what is tested is the palette itself, not its checksum
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="palette"):
        open_world(path)
