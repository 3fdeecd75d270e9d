"""The world file: round trips, incremental saves, kills mid-save, and damaged input."""

import errno
import os
import re
import resource
import signal
import sqlite3
import struct
import subprocess
import sys
import time

import numpy as np
import pytest
import zstandard

from tests.storage.sealing import reseal
from voxedit.blocks import block_id
from voxedit.storage import (
    FORMAT_VERSION,
    WorldDocument,
    WorldFileError,
    open_document,
    open_world,
    save_world,
    world_file,
)
from voxedit.world import World
from voxedit.world.chunk import SKY_LIGHT

STONE, TORCH = block_id("stone"), block_id("torch")
LO, HI = (-40, 0, -40), (70, 256, 70)
META = {"camera": {"x": 1.5, "y": 80.0, "z": -3.0, "yaw": 10.0, "pitch": -5.0}, "render": {"ao": True}}


def sample_world() -> World:
    world = World()
    world.set_region((-20, 30, -20), np.random.default_rng(1).choice([0, STONE, STONE], (60, 20, 60)).astype(np.uint8))
    world.set_voxel(5, 55, 5, "torch")
    world.set_voxel(-30, 200, 40, "glowstone")
    return world


def followed(world: World) -> WorldDocument:
    """A document that follows the world's edits, as the session's does."""
    document = WorldDocument(metadata=dict(META))
    document.follow(world)
    return document


def read_all(world: World) -> World:
    """Read every stored chunk of a lazily opened world (a damaged one is found when it is read)."""
    for key in world.chunk_keys():
        world.chunk(key)
    return world


def assert_same_world(a: World, b: World):
    np.testing.assert_array_equal(a.get_region(LO, HI), b.get_region(LO, HI))
    for x, y in zip(a.get_light_region(LO, HI), b.get_light_region(LO, HI)):
        np.testing.assert_array_equal(x, y)


def test_round_trip_keeps_voxels_light_torches_and_metadata(tmp_path):
    world = sample_world()
    path = tmp_path / "w.voxw"
    save_world(world, path, document=followed(world))
    back, document = open_document(path)
    assert_same_world(world, back)
    assert back.blocklight(5, 55, 5) == 14
    assert document.metadata == META
    assert not document.modified and document.path == str(path)
    assert document.edited == set(back.chunk_keys())


def test_opened_world_keeps_lighting_correctly_after_edits(tmp_path):
    world = sample_world()
    save_world(world, tmp_path / "w.voxw")
    back = open_world(tmp_path / "w.voxw")
    for w in (world, back):
        w.set_region((0, 45, 0), np.zeros((4, 10, 4), np.uint8))  # a skylight through the roof
        w.set_voxel(5, 55, 5, "air")
    assert_same_world(world, back)


def test_saving_writes_only_changed_chunks(tmp_path, monkeypatch):
    world = sample_world()
    path = tmp_path / "w.voxw"
    document = followed(world)
    save_world(world, path, document=document)
    assert not document.modified
    world.set_voxel(60, 10, 60, "stone")
    assert document.unsaved == {(1, 0, 1)}
    written = []
    write_chunk = world_file._write_chunk
    monkeypatch.setattr(
        world_file, "_write_chunk", lambda c, z, w, key, chunk: written.append(key) or write_chunk(c, z, w, key, chunk)
    )
    inode = path.stat().st_ino
    save_world(world, path, document=document)
    assert written == [(1, 0, 1)] and path.stat().st_ino == inode  # into the file, that chunk alone
    assert open_world(path).get_voxel(60, 10, 60) == STONE


def test_save_as_writes_everything_to_a_new_file(tmp_path):
    world = sample_world()
    document = followed(world)
    save_world(world, tmp_path / "a.voxw", document=document)
    world.set_voxel(1, 1, 1, "stone")
    save_world(world, tmp_path / "b.voxw", document=document)
    assert_same_world(world, open_world(tmp_path / "b.voxw"))
    assert open_world(tmp_path / "a.voxw").get_voxel(1, 1, 1) == 0
    assert document.path == str(tmp_path / "b.voxw") and not document.modified


KILL_SCRIPT = """
import sys, numpy as np
from voxedit.storage import WorldDocument, save_world
from voxedit.world import World
from voxedit.world.chunk import SKY_LIGHT
path = sys.argv[1]
world = World()
document = WorldDocument()
document.follow(world)
for n in range(1, 1000):
    # save n writes the value n % 5 + 1 into every cell of 6 x 6 chunks and records n
    world.set_region((0, 0, 0), np.full((192, 32, 192), 1 + n % 5, np.uint8))
    document.metadata["save"] = n
    save_world(world, path, document=document)
    print(n, flush=True)
"""


def test_a_save_killed_at_any_moment_leaves_the_last_completed_save(tmp_path):
    path = tmp_path / "k.voxw"
    rng = np.random.default_rng(4)
    for trial in range(6):
        process = subprocess.Popen([sys.executable, "-c", KILL_SCRIPT, str(path)], stdout=subprocess.PIPE, text=True)
        first = process.stdout.readline()  # at least one save completed
        assert first.strip()
        time.sleep(float(rng.uniform(0.0, 0.6)))
        os.kill(process.pid, signal.SIGKILL)
        process.wait()
        world, document = open_document(path)
        n = document.metadata["save"]
        blocks = world.get_region((0, 0, 0), (192, 32, 192))
        assert (blocks == 1 + n % 5).all(), f"trial {trial}: a mix of saves (meta says save {n})"


# a save killed after SQLite's page cache spilled (as a save over 2 MiB does; a small cache makes it
# happen at once), or a WAL left by another program: either leaves the old file's pages beside it
STALE_SIDECAR_SCRIPT = """
import os, signal, sqlite3, sys
path, kind = sys.argv[1:]
connection = sqlite3.connect(path, isolation_level=None)
connection.execute("PRAGMA journal_mode = WAL" if kind == "wal" else "PRAGMA cache_size = 16")
connection.execute("BEGIN IMMEDIATE")
connection.execute("UPDATE chunks SET blocks = randomblob(length(blocks) + 3000)")
if kind == "wal":
    connection.execute("COMMIT")
os.kill(os.getpid(), signal.SIGKILL)
"""


@pytest.mark.parametrize("kind", ["journal", "wal"])
def test_save_as_over_a_file_never_inherits_its_old_journal_or_wal(tmp_path, kind):
    path = tmp_path / "w.voxw"
    save_world(sample_world(), path)
    subprocess.run([sys.executable, "-c", STALE_SIDECAR_SCRIPT, str(path), kind])
    assert (tmp_path / f"w.voxw-{kind}").exists()
    other = World()
    other.set_region((0, 0, 0), np.full((40, 10, 40), STONE, np.uint8))
    save_world(other, path)  # Save As: a new file renamed into place
    assert_same_world(open_world(path), other)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.voxw"]


def test_a_file_system_that_cannot_sync_folders_still_saves(tmp_path, monkeypatch):
    def refuse(descriptor):
        raise OSError(errno.EINVAL, "Invalid argument")

    monkeypatch.setattr(os, "fsync", refuse)  # SQLite syncs its files itself; only folder syncs come here
    world = sample_world()
    save_world(world, tmp_path / "w.voxw")
    assert_same_world(open_world(tmp_path / "w.voxw"), world)


def write_bytes(path, data):
    path.write_bytes(data)
    return path


def test_missing_file_and_non_sqlite_file_are_rejected(tmp_path):
    with pytest.raises(WorldFileError, match="does not exist"):
        open_world(tmp_path / "nothing.voxw")
    junk = write_bytes(tmp_path / "junk.voxw", b"this is not a database" * 100)
    with pytest.raises(WorldFileError, match="not"):
        open_world(junk)
    assert junk.read_bytes() == b"this is not a database" * 100


def test_truncated_file_is_rejected_without_changing_it(tmp_path):
    save_world(sample_world(), tmp_path / "w.voxw")
    data = (tmp_path / "w.voxw").read_bytes()
    for cut in (100, len(data) // 3, len(data) - 1000):
        truncated = write_bytes(tmp_path / f"t{cut}.voxw", data[:cut])
        with pytest.raises(WorldFileError):
            world = open_world(truncated)
            assert_same_world(world, sample_world())  # a cut that loses nothing would still have to be right
        assert truncated.read_bytes() == data[:cut]


def test_newer_format_and_other_databases_are_rejected(tmp_path):
    path = tmp_path / "w.voxw"
    save_world(sample_world(), path)
    connection = sqlite3.connect(path)
    connection.execute("UPDATE meta SET value = ? WHERE key = 'format'", (str(FORMAT_VERSION + 1),))
    reseal(connection)
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="newer voxedit"):
        open_world(path)
    other = tmp_path / "other.db"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    with pytest.raises(WorldFileError, match="not a voxedit world"):
        open_world(other)


def test_corrupt_chunk_blob_is_rejected(tmp_path):
    path = tmp_path / "w.voxw"
    save_world(sample_world(), path)
    connection = sqlite3.connect(path)
    blob = connection.execute("SELECT blocks FROM chunks WHERE length(blocks) > 1 LIMIT 1").fetchone()[0]
    connection.execute("UPDATE chunks SET blocks = ? WHERE blocks = ?", (blob[:10] + b"\xff" * 40 + blob[50:], blob))
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="damaged"):
        read_all(open_world(path))


def v1_world_file(path, chunks: dict):
    """A world file as format 1 wrote it (no checksums); `chunks` maps keys to their (blocks, light) blobs."""
    connection = sqlite3.connect(path)
    connection.executescript(
        "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "CREATE TABLE chunks (cx INTEGER NOT NULL, cy INTEGER NOT NULL, cz INTEGER NOT NULL,"
        " blocks BLOB NOT NULL, light BLOB NOT NULL, PRIMARY KEY (cx, cy, cz));"
    )
    connection.executemany("INSERT INTO meta VALUES (?, ?)", [("format", "1"), ("app", '"voxedit"')])
    connection.executemany("INSERT INTO chunks VALUES (?, ?, ?, ?, ?)", [(*k, *v) for k, v in chunks.items()])
    connection.commit()
    connection.close()
    return path


def zstd_frame(declared: int | None, blocks: int) -> bytes:
    """A hand-made zstandard frame of `blocks` RLE blocks, each 4 bytes in the file and 128 KiB inflated,
    whose header declares `declared` bytes of content (or no size at all, with a 128 KiB window)."""
    header = bytes([0x00, 7 << 3]) if declared is None else bytes([0xE0]) + struct.pack("<Q", declared)
    rle = [(last | 1 << 1 | 1 << 20).to_bytes(3, "little") + b"\x01" for last in (0, 1)]
    return struct.pack("<I", 0xFD2FB528) + header + rle[0] * (blocks - 1) + rle[1]


@pytest.mark.parametrize(
    "frame",
    [
        zstd_frame(2**40, 1),  # 17 bytes that declare a terabyte
        zstd_frame(2**32, 32768),  # 131 KB that declare 4 GiB and inflate to it
        zstd_frame(None, 32768),  # 131 KB that declare nothing and inflate to 4 GiB
        zstd_frame(32768, 4),  # declares a layer, inflates to 512 KiB
    ],
    ids=["declares-1TiB", "declares-4GiB", "undeclared-4GiB", "inflates-past-its-size"],
)
def test_a_blob_that_declares_or_inflates_past_a_layer_is_refused_cheaply(tmp_path, frame):
    path = v1_world_file(tmp_path / "h.voxw", {(0, 0, 0): (b"\x01", b"\x0f"), (3, 1, -2): (frame, b"\x0f")})
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    started = time.perf_counter()
    with pytest.raises(WorldFileError, match=re.escape("chunk (3, 1, -2) is damaged")):
        read_all(open_world(path))
    assert time.perf_counter() - started < 2
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 64 * 1024  # KiB: under 64 MiB more


def chunk_box(key):
    lo = tuple(32 * k for k in key)
    return lo, tuple(a + 32 for a in lo)


def test_every_single_byte_flip_in_a_chunk_is_caught_and_named(tmp_path):
    world = sample_world()
    path = tmp_path / "w.voxw"
    save_world(world, path)
    expected = world.get_region(LO, HI)
    connection = sqlite3.connect(path)
    rows = connection.execute("SELECT cx, cy, cz, blocks, light FROM chunks").fetchall()
    rng = np.random.default_rng(14)
    for _ in range(200):
        cx, cy, cz, *blobs = rows[int(rng.integers(len(rows)))]
        layer = int(rng.integers(2))
        flipped = bytearray(blobs[layer])
        flipped[int(rng.integers(len(flipped)))] ^= int(rng.integers(1, 256))
        column = ("blocks", "light")[layer]
        update = f"UPDATE chunks SET {column} = ? WHERE cx = ? AND cy = ? AND cz = ?"
        connection.execute(update, (bytes(flipped), cx, cy, cz))
        connection.commit()
        key = (cx, cy, cz)
        with pytest.raises(WorldFileError, match=re.escape(f"chunk {key} is damaged")):
            read_all(open_world(path))
        damaged = open_world(path, skip_damaged=True)
        assert damaged.damaged_chunks == []  # none found yet: chunks are read when needed
        lo, hi = chunk_box(key)
        missing = expected.copy()
        missing[tuple(slice(max(a, low) - low, min(b, high) - low) for a, b, low, high in zip(lo, hi, LO, HI))] = 0
        np.testing.assert_array_equal(damaged.get_region(LO, HI), missing)  # read as air; the rest intact
        assert damaged.damaged_chunks == [key]
        connection.execute(update, (blobs[layer], cx, cy, cz))
        connection.commit()
    connection.close()
    assert read_all(open_world(path)).damaged_chunks == []


@pytest.mark.parametrize(
    "change",
    ["UPDATE chunks SET cx = cx + 5", "UPDATE chunks SET blocks = light, light = blocks"],
    ids=["moved", "layers-swapped"],
)
def test_a_chunk_moved_or_with_its_layers_swapped_is_caught(tmp_path, change):
    world = World()
    world.set_region((0, 40, 0), np.full((4, 4, 4), STONE, np.uint8))
    path = tmp_path / "w.voxw"
    save_world(world, path)
    connection = sqlite3.connect(path)
    connection.execute(change)
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="damaged"):
        read_all(open_world(path))


def test_version_1_files_still_open_and_a_save_rewrites_them_as_the_current_format(tmp_path):
    blocks = np.random.default_rng(2).choice([0, STONE], (32, 32, 32)).astype(np.uint8)
    frame = zstandard.ZstdCompressor(level=3).compress(blocks.tobytes())
    path = v1_world_file(tmp_path / "old.voxw", {(0, 1, 0): (frame, bytes([SKY_LIGHT])), (2, 0, 0): (b"\x00", b"\x00")})
    world = open_world(path)
    np.testing.assert_array_equal(world.get_region((0, 32, 0), (32, 64, 32)), blocks)
    world.set_voxel(70, 5, 5, "stone")
    save_world(world, path)  # into its own file: written whole in the current format, not mixed into the old one
    assert sqlite3.connect(path).execute("SELECT value FROM meta WHERE key = 'format'").fetchone()[0] == str(
        FORMAT_VERSION
    )
    back = open_world(path)
    np.testing.assert_array_equal(back.get_region((0, 32, 0), (32, 64, 32)), blocks)
    assert back.get_voxel(70, 5, 5) == STONE


def hostile_file(path, chunks_sql: str, meta: dict | None = None):
    """A file with the metadata of a format-1 world (and `meta` over it) whose chunks come from `chunks_sql`."""
    connection = sqlite3.connect(path)
    connection.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    rows = {"format": "1", "app": '"voxedit"', **(meta or {})}
    connection.executemany("INSERT INTO meta VALUES (?, ?)", rows.items())
    connection.executescript(chunks_sql)
    connection.commit()
    connection.close()
    return path


HOSTILE_SQL = {
    "an-endless-view": "CREATE VIEW chunks AS WITH RECURSIVE r(i) AS (SELECT 0 UNION ALL SELECT i + 1 FROM r) "
    "SELECT i AS cx, 0 AS cy, 0 AS cz, x'01' AS blocks, x'f0' AS light FROM r;",
    "a-500MB-generated-blob": "CREATE TABLE chunks (cx, cy, cz, light, blocks AS (zeroblob(500000000)));"
    "INSERT INTO chunks VALUES (0, 0, 0, x'f0');",
    "a-virtual-table": "CREATE VIRTUAL TABLE chunks USING rtree(cx, cy, cz);",
}


@pytest.mark.parametrize("kind", HOSTILE_SQL)
def test_a_file_whose_tables_run_sql_or_make_giant_values_is_refused_quickly(tmp_path, kind):
    path = hostile_file(tmp_path / "h.voxw", HOSTILE_SQL[kind])
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    started = time.perf_counter()
    with pytest.raises(WorldFileError):
        open_world(path)
    assert time.perf_counter() - started < 2
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 64 * 1024  # KiB


def test_text_that_is_not_utf8_is_damage_like_any_other(tmp_path):
    table = (
        "CREATE TABLE chunks (cx INTEGER NOT NULL, cy INTEGER NOT NULL, cz INTEGER NOT NULL,"
        " blocks BLOB NOT NULL, light BLOB NOT NULL, PRIMARY KEY (cx, cy, cz));"
    )
    bad_meta = hostile_file(tmp_path / "m.voxw", table, {"camera": "{}"})
    connection = sqlite3.connect(bad_meta)
    connection.execute("UPDATE meta SET value = CAST(x'7b2278223a2022ff227d' AS TEXT) WHERE key = 'camera'")
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="damaged metadata"):
        open_world(bad_meta)
    bad_schema = hostile_file(tmp_path / "s.voxw", table + "CREATE TABLE extra (x);")
    connection = sqlite3.connect(bad_schema)
    connection.execute("PRAGMA writable_schema = ON")  # a damaged schema row, which SQLite's message quotes
    damage = "name = CAST(x'78ff' AS TEXT), sql = 'CREATE TABLE x' || CAST(x'ff' AS TEXT)"
    connection.execute(f"UPDATE sqlite_master SET {damage} WHERE name = 'extra'")
    connection.commit()
    connection.close()
    with pytest.raises(WorldFileError, match="not a readable voxedit world"):
        open_world(bad_schema)
    key_row = "INSERT INTO chunks VALUES (CAST(x'ff' AS TEXT), 0, 0, x'01', x'f0');"
    bad_key = hostile_file(tmp_path / "k.voxw", table + key_row)
    with pytest.raises(WorldFileError, match="lies outside the world"):
        open_world(bad_key)
    assert open_world(bad_key, skip_damaged=True).damaged_chunks == [(b"\xff", 0, 0)]


@pytest.mark.filterwarnings("ignore::voxedit.storage.MetadataWarning")
def test_fuzzed_files_never_crash(tmp_path):
    path = tmp_path / "w.voxw"
    save_world(sample_world(), path)
    data = bytearray(path.read_bytes())
    rng = np.random.default_rng(11)
    for trial in range(200):
        fuzzed = bytearray(data)
        for at in rng.integers(0, len(data), int(rng.integers(1, 10))):
            fuzzed[at] = int(rng.integers(0, 256))
        target = write_bytes(tmp_path / f"f{trial}.voxw", bytes(fuzzed))
        try:
            read_all(open_world(target)).get_region(LO, HI)
        except WorldFileError:
            pass
        assert target.read_bytes() == bytes(fuzzed)


def test_read_only_folder_and_full_disk_raise_and_keep_the_last_save(tmp_path):
    world = sample_world()
    path = tmp_path / "w.voxw"
    document = followed(world)
    save_world(world, path, document=document)
    saved = path.read_bytes()
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        if os.access(folder, os.W_OK):  # root ignores permissions: make the target a directory instead
            (folder / "x.voxw.saving").mkdir()
        with pytest.raises(WorldFileError, match="could not save"):
            save_world(world, folder / "x.voxw")
    finally:
        folder.chmod(0o700)
    # a full disk, as SQLite sees it: no page may be added
    world.set_region((100, 0, 100), np.random.default_rng(3).integers(0, 3, (64, 64, 64)).astype(np.uint8))
    connection = sqlite3.connect(path)
    pages = connection.execute("PRAGMA page_count").fetchone()[0]
    connection.close()
    original_connect = sqlite3.connect

    def connect_full(*args, **kwargs):
        c = original_connect(*args, **kwargs)
        c.execute(f"PRAGMA max_page_count = {pages}")
        return c

    sqlite3.connect = connect_full
    try:
        with pytest.raises(WorldFileError, match="full"):
            save_world(world, path, document=document)
    finally:
        sqlite3.connect = original_connect
    assert path.read_bytes() == saved
    assert document.modified  # nothing was marked saved


def test_a_chunk_of_a_generated_world_cleared_to_air_under_open_sky_is_kept(tmp_path):
    """The save deleted it as it deletes a plain world's air, and the seed made its land again on opening."""
    from voxedit.terrain import TerrainGenerator

    world = World(generator=TerrainGenerator(seed=1))
    document = followed(world)
    ground = int(np.nonzero(world.get_region((16, 0, 16), (17, 256, 17))[0, :, 0])[0].max())
    lo = (0, ground // 32 * 32, 0)
    world.set_region(lo, np.zeros((32, 32, 32), np.uint8))
    cleared = world.chunk((0, ground // 32, 0))
    assert cleared.light.uniform and cleared.light.value == SKY_LIGHT
    save_world(world, tmp_path / "g.voxw", document=document)
    assert not open_world(tmp_path / "g.voxw").get_region(lo, (32, lo[1] + 32, 32)).any()


def test_a_format_2_file_is_saved_into_incrementally_and_marked_the_current_format(tmp_path):
    """Formats 3 and 4 only let a palette have free ids and checksum the metadata: the chunk rows are format
    2's and stay as they are."""
    world = sample_world()
    path = tmp_path / "w.voxw"
    save_world(world, path, document=followed(world))
    connection = sqlite3.connect(path)
    connection.execute("UPDATE meta SET value = '2' WHERE key = 'format'")
    connection.execute("DELETE FROM meta WHERE key IN ('checksums', 'world_id', 'save_id')")  # as format 2 wrote it
    connection.commit()
    rows = dict(((r[0], r[1], r[2]), r[3:]) for r in connection.execute("SELECT * FROM chunks"))
    connection.close()
    back, document = open_document(path)
    document.follow(back)
    back.set_voxel(5, 56, 5, "glowstone")
    inode = path.stat().st_ino
    save_world(back, path, document=document)
    assert path.stat().st_ino == inode  # saved into, not written whole beside it and renamed
    connection = sqlite3.connect(path)
    assert connection.execute("SELECT value FROM meta WHERE key = 'format'").fetchone()[0] == str(FORMAT_VERSION) == "4"
    after = dict(((r[0], r[1], r[2]), r[3:]) for r in connection.execute("SELECT * FROM chunks"))
    connection.close()
    changed = {k for k in rows if rows[k] != after[k]}
    assert changed and changed <= {(0, 1, 0), (-1, 1, -1), (-1, 1, 0), (0, 1, -1)} | {
        (x, y, z) for x in (-1, 0, 1) for y in (1, 2) for z in (-1, 0, 1)
    }  # only the chunks the relight reached were rewritten
    assert_same_world(read_all(open_world(path)), back)
