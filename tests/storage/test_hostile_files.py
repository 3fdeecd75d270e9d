"""World files that carry their own SQL, are replaced or linked under an open world, change while a save
runs, or have damaged metadata: nothing is lost or mixed, and each case says so with one clear error."""

import json
import os
import shutil
import sqlite3
import warnings

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.storage import (
    MetadataWarning,
    WorldDocument,
    WorldFileError,
    WorldReplacedError,
    open_document,
    open_world,
    read_file_ids,
    save_world,
    stored_keys,
)
from voxedit.storage.stored_chunks import deny_file_sql
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

STONE, SAND, GLOW = block_id("stone"), block_id("sand"), block_id("glowstone")
#: one voxel in each of four chunks
FOUR = ((1, 1, 1), (40, 1, 1), (1, 40, 1), (1, 1, 40))
LO, HI = (0, 0, 0), (64, 64, 64)


def four_chunk_file(path, block=STONE, cells=FOUR):
    world = World()
    for cell in cells:
        world.set_voxel(*cell, block)
    document = WorldDocument()
    document.follow(world)
    save_world(world, path, document=document)
    return path


def opened(path):
    world, document = open_document(path)
    document.follow(world)
    return world, document


def sql_file(path, sql: str):
    """A four-chunk world file with `sql` run in it, as a stranger could."""
    four_chunk_file(path)
    connection = sqlite3.connect(path)
    connection.executescript(sql)
    connection.close()
    return path


# ------------------------------------------------------------ 1. a file's own SQL
HOSTILE_SCHEMA = {
    "trigger": ("CREATE TRIGGER wipe AFTER INSERT ON meta BEGIN DELETE FROM chunks; END;", "trigger 'wipe'"),
    "view": ("CREATE VIEW peek AS SELECT * FROM chunks;", "view 'peek'"),
    "extra-table": ("CREATE TABLE notes (x);", "table 'notes'"),
    "index": ("CREATE INDEX by_y ON chunks (cy);", "index 'by_y'"),
    "extra-column": ("ALTER TABLE chunks ADD COLUMN note TEXT;", "chunks table has other columns"),
    "check": (
        "ALTER TABLE meta RENAME TO old; CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL"
        " CHECK (abs(random()) > 0)); INSERT INTO meta SELECT * FROM old; DROP TABLE old;",
        "meta table has other columns",
    ),
}


@pytest.mark.parametrize("kind", HOSTILE_SCHEMA)
def test_a_file_with_sql_or_tables_of_its_own_is_refused_by_name_and_left_as_it_was(tmp_path, kind):
    sql, named = HOSTILE_SCHEMA[kind]
    path = sql_file(tmp_path / "w.voxw", sql)
    before = path.read_bytes()
    with pytest.raises(WorldFileError, match=named):
        open_world(path)
    assert path.read_bytes() == before


def test_a_trigger_slipped_in_after_the_open_never_runs_in_a_save(tmp_path):
    """The issue's case: a trigger on meta that deletes every chunk. Added while the world is open, the save
    refuses the file and writes nothing; its four chunks stay."""
    path = four_chunk_file(tmp_path / "w.voxw")
    world, document = opened(path)
    world.set_voxel(2, 1, 1, SAND)
    connection = sqlite3.connect(path)
    connection.execute("CREATE TRIGGER wipe AFTER INSERT ON meta BEGIN DELETE FROM chunks; END")
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="trigger 'wipe'"):
        save_world(world, path, document=document)
    assert document.modified
    connection = sqlite3.connect(path)
    assert connection.execute("SELECT count(*) FROM chunks").fetchone()[0] == 4
    connection.close()


def test_the_connections_deny_whatever_a_trigger_or_view_would_do(tmp_path):
    connection = sqlite3.connect(tmp_path / "t.db")
    connection.executescript(
        "CREATE TABLE a (x); CREATE TABLE b (x); CREATE VIEW v AS SELECT x FROM b;"
        "CREATE TRIGGER t AFTER INSERT ON a BEGIN DELETE FROM b; END; INSERT INTO b VALUES (1);"
    )
    deny_file_sql(connection)
    with pytest.raises(sqlite3.DatabaseError, match="not authorized"):
        connection.execute("INSERT INTO a VALUES (1)")
    with pytest.raises(sqlite3.DatabaseError, match="prohibited"):
        connection.execute("SELECT * FROM v").fetchall()
    assert connection.execute("SELECT count(*) FROM b").fetchone()[0] == 1


# ------------------------------------------------------------ 2. a file replaced under an open world
def replace_by_rename(path, other):
    """What a sync client or `git checkout` does: a new file renamed over the path."""
    part = path.with_name("incoming.part")
    shutil.copyfile(other, part)
    os.replace(part, path)


def copy_in_place(path, other):
    """What `cp other path` does: the same inode, another file's bytes."""
    with open(path, "r+b") as target:
        target.write(other.read_bytes())
        target.truncate()


def test_a_save_into_a_file_replaced_by_another_world_writes_nothing_and_loses_nothing(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    original, keys = open_world(path).get_region(LO, HI), stored_keys(path)
    assert len(keys) == 4
    other = four_chunk_file(tmp_path / "other.voxw", SAND, [(70, 70, 70)])
    world, document = opened(path)
    world.set_voxel(2, 1, 1, GLOW)  # one chunk read and edited, three never read
    replace_by_rename(path, other)
    replacing = path.read_bytes()
    with pytest.raises(WorldReplacedError, match="replaced"):
        save_world(world, path, document=document)
    assert path.read_bytes() == replacing and document.modified  # nothing written, nothing marked saved
    edited = original.copy()
    edited[2, 1, 1] = GLOW
    np.testing.assert_array_equal(world.get_region(LO, HI), edited)  # the unread chunks: the world's own file
    assert world.get_voxel(70, 70, 70) == 0  # never the replacing file's
    save_world(world, path, document=document, overwrite=True)
    back = open_world(path)
    np.testing.assert_array_equal(back.get_region(LO, HI), edited)
    assert back.get_voxel(70, 70, 70) == 0 and keys <= stored_keys(path) and (2, 2, 2) not in stored_keys(path)
    assert open_world(other).get_voxel(70, 70, 70) == SAND  # and the other world's own file is whole
    world.set_voxel(3, 1, 1, GLOW)  # after the overwrite the world goes on in the new file, incrementally
    save_world(world, path, document=document)
    assert open_world(path).get_voxel(3, 1, 1) == GLOW and open_world(path).get_voxel(1, 40, 1) == STONE


def test_a_file_copied_over_in_place_is_found_at_the_save_and_at_the_next_read(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    other = four_chunk_file(tmp_path / "other.voxw", SAND)  # the same four chunks, of sand
    for _ in range(3):  # saved more often than ours, so SQLite sees its header change and drops its cache
        world, document = opened(other)
        world.set_voxel(5, 5, 5, SAND)
        save_world(world, other, document=document)
    world, document = opened(path)
    lenient = open_world(path, skip_damaged=True)
    world.set_voxel(2, 1, 1, GLOW)
    copy_in_place(path, other)
    with pytest.raises(WorldReplacedError):
        save_world(world, path, document=document)
    with pytest.raises(WorldReplacedError):
        world.get_voxel(40, 1, 1)  # a chunk not read yet: another world's row is never taken for ours
    assert lenient.get_voxel(40, 1, 1) == 0 and (1, 0, 0) in lenient.damaged_chunks  # missing, and said so


def test_a_replaced_file_gets_new_ids_and_the_file_it_replaced_keeps_its_own(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    world_id, save_id = read_file_ids(path)
    world, document = opened(path)
    assert (document.world_id, document.save_id) == (world_id, save_id)
    world.set_voxel(2, 1, 1, GLOW)
    save_world(world, path, document=document)
    assert read_file_ids(path) == (world_id, document.save_id) and document.save_id != save_id
    assert read_file_ids(tmp_path / "missing.voxw") is None


def test_a_save_to_a_deleted_file_writes_it_whole_from_the_open_world(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    original = open_world(path).get_region(LO, HI)
    world, document = opened(path)
    path.unlink()  # the world's own file stays open: its unread chunks are still there
    save_world(world, path, document=document)
    np.testing.assert_array_equal(open_world(path).get_region(LO, HI), original)


# ------------------------------------------------------------ 3. symbolic links
def test_a_complete_save_through_a_symlink_writes_the_target_and_keeps_the_link(tmp_path):
    (tmp_path / "real").mkdir()
    target = four_chunk_file(tmp_path / "real" / "w.voxw")
    link = tmp_path / "w.voxw"
    link.symlink_to(target)
    world, document = opened(link)
    world.set_voxel(2, 1, 1, GLOW)
    fresh = World()
    fresh.set_voxel(9, 9, 9, SAND)
    save_world(fresh, link)  # complete: a new file renamed over the target
    assert link.is_symlink() and link.resolve() == target.resolve()
    assert open_world(target).get_voxel(9, 9, 9) == SAND and not list((tmp_path / "real").glob("*.saving*"))
    save_world(world, link, document=document, overwrite=True)  # the open world's own file was replaced
    assert link.is_symlink() and open_world(target).get_voxel(2, 1, 1) == GLOW
    assert open_world(target).get_voxel(9, 9, 9) == 0
    world.set_voxel(3, 1, 1, GLOW)
    save_world(world, link, document=document)  # incremental, through the link
    assert link.is_symlink() and open_world(target).get_voxel(3, 1, 1) == GLOW


# ------------------------------------------------------------ 5. an edit while the save runs
def test_an_edit_made_while_a_save_runs_stays_unsaved_and_the_next_save_writes_it(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    world, document = opened(path)
    world.set_voxel(2, 1, 1, GLOW)
    edits = iter([lambda: world.set_voxel(100, 5, 100, SAND), lambda: world.palette.add((1, 2, 3), "ink")])

    def progress(done, total):  # where the window pumps events, and a click may land
        for edit in edits:
            edit()

    save_world(world, path, progress, document=document)
    assert document.modified and (3, 0, 3) in document.unsaved  # made after the save had listed its chunks
    assert open_world(path).get_voxel(2, 1, 1) == GLOW and open_world(path).get_voxel(100, 5, 100) == 0
    world.set_voxel(101, 5, 100, SAND)
    save_world(world, path, progress, document=document)
    back = open_world(path)
    assert back.get_voxel(101, 5, 100) == SAND and back.palette.find((1, 2, 3)) is not None
    assert not document.modified


def test_a_late_edit_in_a_chunk_the_save_already_wrote_is_written_by_the_next_save(tmp_path):
    path = four_chunk_file(tmp_path / "w.voxw")
    world, document = opened(path)
    for x in range(0, 64 * 32, 32):  # more than 64 chunks, so progress is called after the first is written
        world.set_voxel(x, 100, 0, STONE)
    calls = []

    def progress(done, total):
        if done and not calls:
            calls.append(done)
            world.set_voxel(0, 101, 0, SAND)  # chunk (0, 3, 0): the first the save wrote

    save_world(world, path, progress, document=document)
    assert calls and document.modified
    save_world(world, path, document=document)
    assert open_world(path).get_voxel(0, 101, 0) == SAND and not document.modified


# ------------------------------------------------------------ 7. metadata checksums
def meta_rows(path) -> dict:
    connection = sqlite3.connect(path)
    rows = dict(connection.execute("SELECT key, value FROM meta"))
    connection.close()
    return rows


def with_row(source, target, key, value):
    shutil.copyfile(source, target)
    connection = sqlite3.connect(target)
    if value is None:
        connection.execute("DELETE FROM meta WHERE key = ?", (key,))
    else:
        connection.execute("UPDATE meta SET value = ? WHERE key = ?", (value, key))
    connection.commit()
    connection.close()
    return target


def digit_changes(text: str, rng, count: int):
    places = [i for i, c in enumerate(text) if c.isdigit()]
    for i in rng.choice(places, min(count, len(places)), replace=False):
        yield text[:i] + str((int(text[i]) + 1 + int(rng.integers(0, 9))) % 10) + text[i + 1 :]


def test_no_one_digit_change_to_the_metadata_opens_silently_as_another_world(tmp_path):
    world = World()
    world.set_voxel(1, 1, 1, STONE)
    world.palette.add((10, 200, 30), "moss")
    path = tmp_path / "w.voxw"
    camera = {"x": 1.5, "y": 80.0, "z": -3.0, "yaw": 10.0, "pitch": -5.0}
    save_world(world, path, document=WorldDocument(metadata={"camera": camera, "render": {"daylight": 0.5}}))
    rng = np.random.default_rng(7)
    tried = 0
    for key, text in meta_rows(path).items():
        for changed in digit_changes(text, rng, 12):
            target = with_row(path, tmp_path / f"t{tried}.voxw", key, changed)
            tried += 1
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                try:
                    _, document = open_document(target)
                except WorldFileError as error:
                    assert "damaged metadata" in str(error) and (key in str(error) or key == "checksums")
                    continue
            lost = key if key != "checksums" else next(k for k in ("camera", "render") if k not in document.metadata)
            assert lost in ("camera", "render") and lost not in document.metadata  # a view lost, with a notice
            assert any(issubclass(w.category, MetadataWarning) and lost in str(w.message) for w in caught)
    assert tried >= 60


@pytest.mark.parametrize("key", ["palette", "seed", "format", "camera", "checksums"])
def test_a_metadata_row_that_is_gone_is_found(tmp_path, key):
    path = tmp_path / "w.voxw"
    camera = {"x": 0, "y": 70, "z": 0, "yaw": 0, "pitch": 0}
    save_world(World(generator=TerrainGenerator(seed=3)), path, document=WorldDocument(metadata={"camera": camera}))
    target = with_row(path, tmp_path / "t.voxw", key, None)
    if key == "camera":
        with pytest.warns(MetadataWarning, match="camera"):
            assert "camera" not in open_document(target)[1].metadata
    else:
        with pytest.raises(WorldFileError, match=key):
            open_world(target)


def test_the_metadata_stays_one_row_of_json_per_key(tmp_path):
    world = World()
    path = tmp_path / "w.voxw"
    save_world(world, path, document=WorldDocument(metadata={"render": {"ao": True}}))
    rows = meta_rows(path)
    assert json.loads(rows["render"]) == {"ao": True} and json.loads(rows["app"]) == "voxedit"
    assert set(json.loads(rows["checksums"])) == set(rows) - {"checksums"}
