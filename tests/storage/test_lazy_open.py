"""Lazy open: a world file's chunks are read when the world first needs them, and the world reads, lights,
edits, forgets (evicts) and saves exactly as if every chunk had been loaded."""

import sqlite3

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.storage import (
    WorldDocument,
    WorldFileError,
    open_copy,
    open_document,
    open_world,
    save_world,
    stored_keys,
)
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

from .test_world_file import HI, LO, assert_same_world, followed, read_all, sample_world

STONE, GLOW = block_id("stone"), block_id("glowstone")


@pytest.fixture
def saved(tmp_path):
    world = sample_world()
    path = tmp_path / "w.voxw"
    save_world(world, path, document=followed(world))
    return world, path


def test_open_reads_no_chunk_and_a_read_reads_only_what_it_needs(saved):
    world, path = saved
    back = open_world(path)
    stats = back.memory_stats()
    assert stats["chunks"] == 0 and stats["bytes"] == 0 and stats["stored"] == len(stored_keys(path)) > 20
    assert sorted(back.chunk_keys()) == sorted(stored_keys(path))
    assert back.get_voxel(5, 55, 5) == block_id("torch") and back.blocklight(5, 55, 5) == 14
    assert back.memory_stats()["chunks"] == 1


def test_every_chunk_meshes_with_its_neighbours_stored_light_not_open_sky(saved):
    """A chunk meshed before its neighbours are read must see their stored blocks and light at its border."""
    world, path = saved
    for key in world.chunk_keys():
        fresh = open_world(path)  # nothing read yet
        np.testing.assert_array_equal(fresh.mesh_chunk(*key), world.mesh_chunk(*key))


def test_edits_on_a_lazily_opened_world_light_as_on_the_world_that_was_saved(saved):
    world, path = saved
    back = open_world(path)
    for w in (world, back):
        w.set_region((-20, 49, -20), np.zeros((60, 1, 60), np.uint8))  # the top layer: sun falls further
        w.set_region((30, 40, 30), np.zeros((12, 12, 12), np.uint8))  # a hole across chunk borders
        w.set_voxel(-5, 45, 33, "glowstone")
        w.set_voxel(31, 31, 31, "stone")
    assert_same_world(world, back)
    # the sky heights size every later relight window: the columns these edits reached know theirs
    np.testing.assert_array_equal(back.heights.read((-64, -64), (64, 64)), world.heights.read((-64, -64), (64, 64)))


def test_clean_chunks_are_evicted_past_the_budget_and_read_again_unsaved_ones_stay(saved):
    world, path = saved
    back, document = open_document(path)
    document.follow(back)
    read_all(back)
    back.set_voxel(0, 40, 0, "glowstone")
    edited_version = back.chunk_version((0, 1, 0))
    versions = {key: back.chunk_version(key) for key in back.chunk_keys()}
    evicted = back.cache.evict(0, keep=document.unsaved)
    assert evicted and not set(evicted) & document.unsaved
    assert back.memory_stats()["bytes"] == 32768 * sum(
        (not back.grid.chunks[k].blocks.uniform) + (not back.grid.chunks[k].light.uniform) for k in document.unsaved
    )
    assert {key: back.chunk_version(key) for key in back.chunk_keys()} == versions  # versions never go back
    world.set_voxel(0, 40, 0, "glowstone")
    assert_same_world(world, back)  # read again as stored, the edit kept
    assert back.chunk_version((0, 1, 0)) == edited_version
    save_world(back, path, document=document)
    assert set(back.cache.evict(0, keep=document.unsaved)) >= {(0, 1, 0)}  # saved: it may go now
    assert_same_world(world, back)


def test_save_as_and_autosave_of_a_world_never_read_write_every_stored_chunk(saved, tmp_path):
    world, path = saved
    back, document = open_document(path)
    document.follow(back)
    save_world(back, tmp_path / "copy.voxw", document=document, as_copy=True)  # an autosave
    assert back.memory_stats()["chunks"] == 0
    assert_same_world(open_world(tmp_path / "copy.voxw"), world)
    back.set_voxel(1, 1, 1, "stone")  # one chunk read in and changed
    save_world(back, tmp_path / "new.voxw", document=document)  # Save As
    world.set_voxel(1, 1, 1, "stone")
    assert_same_world(open_world(tmp_path / "new.voxw"), world)
    # from now on the world reads from its new file: the old one may change or go
    connection = sqlite3.connect(path)
    connection.execute("DELETE FROM chunks")
    connection.commit()
    connection.close()
    assert_same_world(back, world)


def test_an_incremental_save_writes_only_what_changed_and_the_index_follows(saved):
    world, path = saved
    back, document = open_document(path)
    document.follow(back)
    back.set_region((100, 0, 100), np.full((4, 4, 4), STONE, np.uint8))  # a new chunk
    back.set_region((-20, 30, -20), np.zeros((32, 20, 32), np.uint8))  # emptied chunks
    save_world(back, path, document=document)
    assert (3, 0, 3) in back.source.keys
    world.set_region((100, 0, 100), np.full((4, 4, 4), STONE, np.uint8))
    world.set_region((-20, 30, -20), np.zeros((32, 20, 32), np.uint8))
    back.cache.evict(0, keep=document.unsaved)
    assert_same_world(open_world(path), world)
    assert_same_world(back, world)


def damage_a_row(path, column: str, prefix: str, condition: str = "1") -> tuple:
    """Put the bytes `prefix` (hex) before `column` of one chunk row where `condition` holds, as a bad disk
    might; returns its key."""
    connection = sqlite3.connect(path)
    key = connection.execute(f"SELECT cx, cy, cz FROM chunks WHERE {condition} LIMIT 1").fetchone()
    update = f"UPDATE chunks SET {column} = x'{prefix}' || {column} WHERE cx = ? AND cy = ? AND cz = ?"
    connection.execute(update, key)
    connection.commit()
    connection.close()
    return key


def test_a_damaged_chunk_is_found_when_read_skipped_listed_left_out_of_a_save_as_and_kept_in_its_file(saved, tmp_path):
    world, path = saved
    key = damage_a_row(path, "blocks", "0102", "length(blocks) > 5")
    found = []
    back, document = open_document(path, skip_damaged=True)
    document.follow(back)
    back.source.on_damaged = lambda k, error: found.append((k, str(error)))
    assert back.damaged_chunks == []
    back.get_region(LO, HI)
    assert back.damaged_chunks == [key] and found[0][0] == key and "checksum" in found[0][1]
    back.set_voxel(60, 10, 60, "stone")
    save_world(back, path, document=document)  # into its own file: the damaged row stays as it was
    with pytest.raises(WorldFileError, match="damaged"):
        read_all(open_world(path))
    save_world(back, tmp_path / "clean.voxw", document=document)  # Save As: left out
    assert key not in read_all(open_world(tmp_path / "clean.voxw")).chunk_keys()


def test_a_never_read_damaged_chunk_is_caught_by_its_checksum_when_a_save_as_copies_it(saved, tmp_path):
    world, path = saved
    key = damage_a_row(path, "light", "00")
    with pytest.raises(WorldFileError, match=rf"chunk \({key[0]}, {key[1]}, {key[2]}\) is damaged"):
        save_world(open_world(path), tmp_path / "copy.voxw")
    assert not (tmp_path / "copy.voxw").exists() and not (tmp_path / "copy.voxw.saving").exists()
    skipping = open_world(path, skip_damaged=True)
    save_world(skipping, tmp_path / "copy.voxw")
    assert skipping.damaged_chunks == [key]
    assert stored_keys(tmp_path / "copy.voxw") == stored_keys(path) - {key}


def test_a_generated_worlds_stored_edits_are_read_when_their_columns_are_made(tmp_path):
    generator = TerrainGenerator(seed=1)
    world = World(generator=generator)
    document = followed(world)
    world.set_region((0, 100, 0), np.full((40, 4, 8), GLOW, np.uint8))  # columns (0, 0) and (1, 0)
    world.set_region((-64, 0, 200), np.zeros((8, 60, 8), np.uint8))  # column (-2, 6): a pit to the bottom
    path = tmp_path / "g.voxw"
    save_world(world, path, document=document)
    back, back_document = open_document(path)
    assert back.memory_stats()["chunks"] == 0 and back.columns.has_edits(1, 0) and not back.columns.has_edits(5, 5)
    assert sorted(back.columns.edit_keys()) == sorted(document.edited)
    box = (-96, 0, -32), (96, 256, 240)
    np.testing.assert_array_equal(back.get_region(*box), world.get_region(*box))
    for a, b in zip(back.get_light_region(*box), world.get_light_region(*box)):
        np.testing.assert_array_equal(a, b)
    fresh, fresh_document = open_document(path)
    save_world(fresh, tmp_path / "again.voxw", document=fresh_document)  # nothing made: the stored rows go across
    np.testing.assert_array_equal(open_world(tmp_path / "again.voxw").get_region(*box), world.get_region(*box))


def test_a_read_only_copy_is_a_snapshot_that_the_holders_later_saves_never_reach(saved):
    world, path = saved
    copy, document = open_copy(path)
    assert document.path is None and document.copy_of == str(path)
    holder = open_world(path)  # the other editor saves its file, chunk by chunk
    holder_document = WorldDocument(path=str(path))
    holder_document.follow(holder)
    holder.set_region((-20, 30, -20), np.zeros((60, 20, 60), np.uint8))
    save_world(holder, path, document=holder_document)
    assert_same_world(copy, world)
    assert not any(p.name.startswith("voxedit-copy") for p in path.parent.iterdir())


def test_a_palette_change_relights_the_chunks_still_in_the_file(tmp_path):
    """Chunks never read were lit under the old palette: a new emission or opacity must reach them too."""
    world = sample_world()
    crystal = world.palette.add((90, 200, 250), "crystal")
    for x in (-15, 10, 35):
        world.set_voxel(x, 52, x, crystal)  # in three different columns, above the stone
    path = tmp_path / "w.voxw"
    save_world(world, path, document=followed(world))
    back = open_world(path)
    back.get_voxel(35, 52, 35)  # one column read, the others still in the file
    for w in (world, back):
        w.palette.update(crystal, emission=13)
        w.palette.update("stone", opaque=False)
    assert back.blocklight(-15, 52, -15) == 13
    assert_same_world(world, back)
