"""A session on a lazily opened world: it meshes the stored chunks near the camera (not the whole file),
drops far meshes as the camera moves, keeps the world within its memory budget, and tells of damage."""

import sqlite3

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.edit import Brush
from voxedit.render import NullRenderer
from voxedit.session import EditorSession, Preferences
from voxedit.storage import save_world
from voxedit.world import World

STONE = block_id("stone")
SIDE = 16  # columns a side


def near(centre, distance) -> set:
    cx, cz = centre
    ring = range(-distance, distance + 1)
    return {(cx + dx, 0, cz + dz) for dx in ring for dz in ring if dx * dx + dz * dz <= distance * distance}


@pytest.fixture
def slab_file(tmp_path):
    """A floor of SIDE x SIDE chunks, each half stone (blocks and light are arrays: 64 KiB a chunk)."""
    blocks = np.zeros((32, 32, 32), np.uint8)
    blocks[:, :16] = STONE
    light = np.where(blocks == 0, 0xF0, 0).astype(np.uint8)
    world = World()
    for cx in range(SIDE):
        for cz in range(SIDE):
            world.grid.load((cx, 0, cz), blocks, light)
    path = tmp_path / "slab.voxw"
    save_world(world, path)
    return path


def camera_over(cx, cz) -> Camera:
    return Camera(x=cx * 32 + 16.0, y=60.0, z=cz * 32 + 16.0, pitch=-60.0)


def test_only_the_stored_chunks_near_the_camera_are_meshed_and_far_ones_dropped(slab_file):
    s = EditorSession.open(slab_file)
    s.view.render_distance = 3
    s.view.camera = camera_over(4, 4)
    assert s.world.memory_stats()["chunks"] == 0
    renderer = NullRenderer()
    s.feed.attach(renderer)
    assert set(renderer.meshes) == near((4, 4), 3)
    assert s.world.memory_stats()["chunks"] < SIDE * SIDE / 2  # the shown chunks and their neighbours
    s.view.camera = camera_over(11, 11)
    for _ in range(3):
        s.feed.update()
    assert set(renderer.meshes) == near((11, 11), 3)
    s.apply(Brush("cube", 0, "add", "stone"), (11 * 32 + 5, 16, 11 * 32 + 5))  # edits are meshed as always
    assert renderer.meshes[(11, 0, 11)].quads > 0
    s.close()


def test_clean_chunks_are_kept_within_the_memory_budget_and_edited_ones_until_saved(slab_file):
    s = EditorSession.open(slab_file)
    s.apply_preferences(Preferences(memory_budget_mib=64, render_distance=4))
    s.feed.memory_budget = 1 << 20  # below the preference's range, so that 16 chunks fill it
    s.view.camera = camera_over(8, 8)
    s.feed.attach(NullRenderer())
    edited = (8 * 32 + 3, 16, 8 * 32 + 3)
    s.apply(Brush("cube", 0, "add", "glowstone"), edited)
    s.feed.update()
    unsaved = s.document.unsaved
    loaded = s.world.grid.chunks
    in_memory = [k for k in s.world.chunk_keys() if k in loaded]
    held = [k for k in in_memory if k not in unsaved and loaded[k].nbytes]
    assert sum(loaded[k].nbytes for k in held) <= 1 << 20
    assert all(k in loaded for k in unsaved)  # edited: kept until saved
    assert s.world.get_voxel(*edited) == block_id("glowstone") and s.world.get_voxel(0, 3, 0) == STONE
    s.save()
    s.feed.update()
    assert s.world.memory_stats()["bytes"] <= 1 << 20
    assert s.world.get_voxel(*edited) == block_id("glowstone")
    s.close()


def test_a_damaged_chunk_is_told_of_when_it_is_read_and_reads_as_missing(slab_file):
    connection = sqlite3.connect(slab_file)
    connection.execute("UPDATE chunks SET blocks = x'00' || blocks WHERE cx = 4 AND cz = 5")
    connection.commit()
    connection.close()
    s = EditorSession.open(slab_file)
    said = []
    s.events.message.connect(said.append)
    s.view.render_distance = 2
    s.view.camera = camera_over(4, 4)
    s.feed.attach(NullRenderer())
    assert s.world.damaged_chunks == [(4, 0, 5)] and s.world.get_voxel(4 * 32, 3, 5 * 32) == 0
    assert len(said) == 1 and "chunk (4, 0, 5) is damaged" in said[0] and "reads as missing" in said[0]
    s.close()
