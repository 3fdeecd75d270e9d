"""The world file: one SQLite database (".voxw") of compressed chunks and metadata.

Layout (format version 4):

- ``meta(key TEXT PRIMARY KEY, value TEXT)``: JSON values for ``format``
  (this format's version), ``app`` ("voxedit"), ``seed``, ``generator``,
  ``camera``, ``render``, ``palette`` (the world's palette, one record
  per id, null for a free one: see `voxedit.blocks.Palette.to_records`),
  ``world_id`` and ``save_id``, and ``checksums``, a CRC-32 of each other
  row; checked on opening by `voxedit.storage.world_meta.read_metadata`. A
  file without a palette (saved before worlds had their own) opens with the
  built-in one.
- ``chunks(cx, cy, cz, blocks BLOB, light BLOB, PRIMARY KEY (cx, cy, cz))``:
  each layer is one byte per cell, 32³ in [x, y, z] order, compressed with
  zstandard (level 3); a layer that holds one value throughout is stored as
  that single byte, uncompressed. Each is followed by a CRC-32 of the chunk's
  place, the layer's name and those bytes. `voxedit.storage.chunk_codec`
  encodes and decodes them, and bounds what a hostile blob can cost.

Format 3 is the same without the metadata's checksums and ids, and format 2
has at most a palette of no free ids: their chunk rows are format 4's, so a
save into them stays incremental and marks them format 4 (which an editor
that reads only up to 3 then refuses by name, rather than saving metadata
whose checksums it does not keep). Format 1 is format 2 without the chunk
checksums. It is still read, and a save into a format-1 file rewrites it
whole.

A file is a database a stranger may have written, so a world file holds
exactly the two tables (and their key indexes) the format defines, column
for column: a trigger, a view, a virtual table, another table or index, a
check or a default is SQL of the file's own that SQLite would run for us (a
trigger on meta that deletes every chunk at the next save, a recursive view
that never ends), so it is refused at open, naming it, and found again in
the save's own transaction; and every connection denies what a trigger or a
view would do all the same. Opening reads no value longer than 1 MiB, and
text only as strict UTF-8; everything else is a WorldFileError.

Light is stored with the blocks, so a world opens exactly as it was saved
without relighting. Opening is lazy: it reads the metadata and the index of
the stored chunks, and the World reads each chunk through a
`voxedit.storage.stored_chunks.StoredChunks` the first time it needs it (a
world's sky heights, which the file does not keep, are worked out per column
from its chunks when an edit first reaches it). Only a hostile table shape
(a view, a virtual table, a generated column), bad metadata or keys that are
no chunk of the world are refused at open; a damaged chunk is found when it
is read.

Saving writes only the chunks changed since the last save (or every stored
chunk, for a new file) in one transaction; the chunks of a lazily opened
world that were never read in go across as their stored rows, checksums
checked, and after the save the world reads from the file it was saved to. A path that is a symbolic link is
resolved once and its target written (a complete save renames the new file
over the target), so the link names the world just saved. Before saving
into its own file, a save checks that the file at the path is still the one
the world was opened from or last saved to (inode, world id and save id):
a file another program put there is never written into (WorldReplacedError)
unless the caller asks to overwrite it whole. SQLite's rollback journal makes a
transaction all-or-nothing, so a crash or a kill at any moment leaves the
last completed save; `synchronous = EXTRA` makes a completed save survive a
power cut too. A save to a new path builds the file beside it
("<name>.saving") and renames it into place, but only after the old file's
journal and WAL are gone: SQLite pairs a journal with a file by name alone,
so an old journal left beside the new file would be rolled into it on the
next open. Opening reads the file read-only and never changes it, beyond
rolling back an interrupted save of its own.

Neither call locks the file against another editor: `lock_world` does that
(see `voxedit.storage.world_lock`), and a save takes the lock for its own
length unless this process holds it.
"""

from __future__ import annotations

import errno
import json
import os
import sqlite3
import tempfile
import uuid
from collections.abc import Callable
from pathlib import Path

import zstandard

from voxedit.storage.chunk_codec import CHECKSUMMED_FROM, encode_blocks, encode_layer, encode_values
from voxedit.storage.document import FileIdentity, WorldDocument
from voxedit.storage.errors import WorldFileError, WorldReplacedError
from voxedit.storage.stored_chunks import (
    StoredChunks,
    connect_read_only,
    deny_file_sql,
    file_place,
    read_index,
)
from voxedit.storage.world_lock import acquire, follow_saved_file, held_here
from voxedit.storage.world_meta import (
    APP,
    FORMAT_VERSION,
    IDENTITY_KEYS,
    meta_rows,
    read_metadata,
    stored_palette,
    terrain_generator,
)
from voxedit.world import World
from voxedit.world.chunk import SKY_LIGHT

SUFFIX = ".voxw"
Progress = Callable[[int, int], None]
_SIDECARS = ("-journal", "-wal", "-shm")  # what SQLite keeps beside a database, found by name
_LAYERS = ("blocks", "light")

_TABLES = {
    "meta": "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "chunks": """CREATE TABLE chunks (
    cx INTEGER NOT NULL, cy INTEGER NOT NULL, cz INTEGER NOT NULL,
    blocks BLOB NOT NULL, light BLOB NOT NULL,
    PRIMARY KEY (cx, cy, cz)
)""",
}
#: everything a world file's schema holds: its two tables and the indexes of their primary keys
_SCHEMA = {
    (b"table", b"meta"),
    (b"index", b"sqlite_autoindex_meta_1"),
    (b"table", b"chunks"),
    (b"index", b"sqlite_autoindex_chunks_1"),
}


def save_world(
    world: World,
    path,
    progress: Progress | None = None,
    *,
    document: WorldDocument | None = None,
    as_copy: bool = False,
    overwrite: bool = False,
) -> None:
    """Save `world` to `path`: only what changed, when `path` is the file of the world's `document`.

    Without a document the file is complete: every stored chunk. With one, a
    generated world's file keeps only what a person changed (the rest comes
    back from the seed), the document's metadata goes with it, and after the
    save the document is marked saved, unless `as_copy` (autosave), which
    writes a complete copy and leaves the document alone. Unless this
    process holds the file's lock (`lock_world`), the save takes it for its
    length. Raises WorldLockedError when another editor holds it,
    WorldFileError for the rest (a read-only folder, a full disk, ...), and
    leaves the file as the last completed save.

    A save into the document's own file first checks that the file at the
    path is still the one the world was opened from or last saved to (its
    inode, and the world and save ids in it): when another program replaced
    it, the save raises WorldReplacedError and writes nothing, unless
    `overwrite`, which writes the whole world in its place. A path that is a
    symbolic link is saved through: the file it names is written, and the
    link still names it. What changes while the save runs (the window pumps
    events during it) stays unsaved for the next save.
    """
    path = Path(path)
    try:
        lock = None if held_here(path) else acquire(path)
    except OSError as error:
        raise WorldFileError(f"could not save {path}: {error}") from error
    watched = document is not None and not as_copy
    if watched:
        document.begin_save()
    try:
        _save(world, path, progress, document, as_copy, overwrite)
    except BaseException:
        if watched:
            document.abandon_save()
        raise
    finally:
        if lock is not None:
            lock.release()


def _save(world: World, path: Path, progress, document: WorldDocument | None, as_copy: bool, overwrite: bool):
    real = Path(os.path.realpath(path))  # a link's target is written and renamed over, never the link
    own_file = document is not None and document.path is not None and os.path.realpath(document.path) == str(real)
    incremental = own_file and not as_copy and not overwrite and _saves_into(real, document)
    keys = sorted(document.unsaved if incremental else _complete(world, document))
    target = real if incremental else real.with_name(real.name + ".saving")
    world_id = (document.world_id if document is not None else None) or uuid.uuid4().hex
    ids = {"world_id": world_id, "save_id": uuid.uuid4().hex}
    metadata = {} if document is None else document.metadata
    try:
        if not incremental:
            _remove_with_sidecars(target)
        written, deleted = _write(world, target, keys, {**metadata, **ids}, progress)
        if not incremental:
            _replace(target, real)
    except (sqlite3.Error, OSError) as error:
        if not incremental:
            _discard(target)
        raise WorldFileError(f"could not save {path}: {error}") from error
    except BaseException:
        if not incremental:
            _discard(target)
        raise
    if as_copy:
        return
    if not incremental:
        follow_saved_file(real)  # the editor holding the file's lock holds the new file
    if isinstance(world.source, StoredChunks):  # the file now holds everything the world stores
        world.source.follow_save(path, written, deleted, ids["save_id"])
    if document is not None:
        document.mark_saved(path, FileIdentity(world_id, ids["save_id"], *file_place(real)))


def _saves_into(path: Path, document: WorldDocument) -> bool:
    """Whether a save of the document's world goes into its own file at `path` (only what changed), after
    checking that file: WorldReplacedError when it is not the one the document was opened from or last
    saved to. No file there at all, or one of a format whose chunk rows differ, is written whole instead
    (never a mix of chunk row formats in one file). A document made by hand with a path, that never saw
    its file, is taken at its word."""
    current, version = _file_facts(path)
    if current is not None and document.file is not None and current != document.file:
        raise WorldReplacedError(path)
    return current is not None and (version or 0) >= CHECKSUMMED_FROM


def file_identity(path) -> FileIdentity | None:
    """Which file the world file at `path` is: its world and save ids (None where it has none, or cannot be
    read as a world) and its inode; None when there is no file at `path`. WorldFileError for a file that
    holds SQL or tables of its own, which is no world to read ids from."""
    return _file_facts(path)[0]


def _file_facts(path) -> tuple[FileIdentity | None, int | None]:
    """`file_identity` and the format version of the world file at `path`, read through one connection (None
    where there is no file, or no readable version)."""
    try:
        place = file_place(path)
    except FileNotFoundError:
        return None, None
    try:
        connection = connect_read_only(Path(path))
    except WorldFileError:
        return FileIdentity(None, None, *place), None
    values = {}
    try:
        _check_schema(connection, path)
        rows = connection.execute("SELECT key, value FROM meta WHERE key IN ('world_id', 'save_id', 'format')")
        values = {key: json.loads(value) for key, value in rows}
    except (sqlite3.Error, ValueError, TypeError):
        pass
    finally:
        connection.close()
    world_id, save_id, version = (values.get(key) for key in (b"world_id", b"save_id", b"format"))
    identity = FileIdentity(*(v if isinstance(v, str) else None for v in (world_id, save_id)), *place)
    return identity, version if type(version) is int else None


def read_file_ids(path) -> tuple[str | None, str | None] | None:
    """(world id, save id) of the world file at `path` (each None where it has none or it is no world);
    None without a file."""
    try:
        identity = file_identity(path)
    except WorldFileError:
        return None, None
    return None if identity is None else (identity.world_id, identity.save_id)


def _complete(world: World, document: WorldDocument | None) -> set:
    """The chunks of a complete file: a generated world's edits (its stored ones not made yet included),
    or every stored chunk."""
    if world.generator is None:
        return set(world.chunk_keys())
    waiting = set(world.columns.edit_keys())
    return (set(world.chunk_keys()) if document is None else document.edited) | waiting


def _discard(path: Path) -> None:
    """Remove a half-written file if it can be removed; the error being reported matters more."""
    try:
        _remove_with_sidecars(path)
    except OSError:
        pass


def _remove_with_sidecars(path: Path) -> None:
    for name in (path.name, *(path.name + suffix for suffix in _SIDECARS)):
        path.with_name(name).unlink(missing_ok=True)


def _replace(new: Path, path: Path) -> None:
    """Put the completed file `new` in the place of `path`, never beside `path`'s old journal or WAL.

    An interrupted save of the old file is rolled back first, so a crash
    before the rename still leaves the old file whole (a WAL needs no such
    care: without it the file is as of its last checkpoint). What is left is
    removed, and the folder synced so that the removals land before the
    rename; then the rename, synced too.
    """
    if any(path.with_name(path.name + suffix).exists() for suffix in _SIDECARS):
        try:
            _finish_interrupted_save(path)
        except WorldFileError:
            pass
        for suffix in _SIDECARS:
            path.with_name(path.name + suffix).unlink(missing_ok=True)
        _sync_folder(path.parent)
    os.replace(new, path)
    _sync_folder(path.parent)


def _sync_folder(folder: Path) -> None:
    descriptor = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    except OSError as error:
        if error.errno not in (errno.EINVAL, errno.ENOTSUP):  # a file system that cannot sync folders
            raise
    finally:
        os.close(descriptor)


def _write(world: World, target: Path, keys, metadata: dict, progress: Progress | None) -> tuple[set, set]:
    """Write `keys` (and the metadata) into the file `target` in one transaction; returns the keys stored
    there and the keys deleted from it."""
    connection = sqlite3.connect(target, isolation_level=None)
    source = world.source if isinstance(world.source, StoredChunks) else None
    same_file = source is not None and target.exists() and source.place == file_place(target)
    written, deleted, copies = set(), set(), []
    try:
        deny_file_sql(connection)  # no trigger or view of the file runs, even if one got in after the open
        connection.execute("PRAGMA synchronous = EXTRA")  # FULL, and the journal's deletion is synced too
        connection.execute("BEGIN IMMEDIATE")
        _prepare_schema(connection, target)
        compressor = zstandard.ZstdCompressor(level=3)
        for done, key in enumerate(keys):
            chunk = world.grid.chunks.get(key)
            if chunk is None and source is not None and key in source.keys:
                if not same_file:  # never read in: its stored rows go across as they are
                    copies.append(key)
            elif chunk is None and key in world.damaged_chunks:
                pass  # skipped as damaged: it stays in its file as it was
            else:
                (written if _write_chunk(connection, compressor, world, key, chunk) else deleted).add(key)
            if progress is not None and done % 64 == 0:
                progress(done, len(keys))
        if copies:
            written |= _copy_stored(connection, compressor, source, copies)
        meta = {"format": FORMAT_VERSION, "app": APP, **metadata, "palette": world.palette.to_records()}
        if world.generator is not None:
            meta.update(seed=world.generator.seed, generator=world.generator.settings)
        connection.execute("DELETE FROM meta")  # every row anew, under one set of checksums
        connection.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", meta_rows(meta))
        connection.execute("COMMIT")
    except BaseException:
        if connection.in_transaction:
            connection.execute("ROLLBACK")
        raise
    finally:
        connection.close()
    return written, deleted


def _prepare_schema(connection, path) -> None:
    """Within the save's transaction: make the tables of a new file, or check an existing file's schema is
    still exactly ours (it may have changed since it was opened)."""
    if connection.execute("SELECT count(*) FROM sqlite_master").fetchone()[0] == 0:
        for sql in _TABLES.values():
            connection.execute(sql)
        return
    connection.text_factory = bytes
    try:
        _check_schema(connection, path)
    finally:
        connection.text_factory = str


_INSERT = "INSERT OR REPLACE INTO chunks (cx, cy, cz, blocks, light) VALUES (?, ?, ?, ?, ?)"


def _copy_stored(connection, compressor, source: StoredChunks, keys: list) -> set:
    """Copy chunks that were never read in from the world's source file; returns the keys copied.

    Their rows go across as they are once their checksums are checked (a row that fails is damaged, as
    when it is read); a format-1 file's chunks are decoded and written in the current format."""
    copied = set()
    if source.version >= CHECKSUMMED_FROM:
        for key, blocks, light in source.checked_rows(keys):
            connection.execute(_INSERT, (*key, blocks, light))
            copied.add(key)
        return copied
    for key in keys:
        layers = source.read(key)
        if layers is not None:
            connection.execute(_INSERT, (*key, *encode_values(compressor, key, *layers)))
            copied.add(key)
    return copied


def _write_chunk(connection, compressor, world: World, key, chunk) -> bool:
    """Write one chunk from memory (or the stored edit waiting for its column); False when it was deleted."""
    waiting = world.columns.edit(key) if chunk is None and world.generator is not None else None
    if waiting is not None:  # read from a file, its column not made yet: its light follows from the blocks
        connection.execute(_INSERT, (*key, *encode_blocks(compressor, key, waiting)))
        return True
    if chunk is None or (
        # air under open sky is what a plain world has where nothing is stored; a generated world would make
        # its land there again, so there the chunk is kept
        world.generator is None
        and chunk.blocks.uniform
        and chunk.blocks.value == 0
        and chunk.light.uniform
        and chunk.light.value == SKY_LIGHT
    ):
        connection.execute("DELETE FROM chunks WHERE cx = ? AND cy = ? AND cz = ?", key)
        return False
    connection.execute(
        _INSERT, (*key, *(encode_layer(compressor, key, name, getattr(chunk, name)) for name in _LAYERS))
    )
    return True


def open_world(path, progress: Progress | None = None, skip_damaged: bool = False) -> World:
    """Open a world file as a new World; WorldFileError says what is wrong with a bad one.

    The open is lazy: it reads the metadata and the index of the stored
    chunks, and each chunk is read from the file the first time the world
    needs it (see `voxedit.storage.stored_chunks`). A damaged chunk raises a
    DamagedChunkError that names it when it is read. With `skip_damaged` it
    reads as missing instead (air, or what the generator makes there) and
    its key goes into the list `world.damaged_chunks`, of the chunks found
    damaged so far. A skipped chunk stays in the file as it was until a save
    writes that chunk or a Save As leaves it out.
    """
    return open_document(path, progress, skip_damaged)[0]


def open_document(
    path, progress: Progress | None = None, skip_damaged: bool = False, *, label=None
) -> tuple[World, WorldDocument]:
    """Open a world file as `open_world` does: the World, and the document that says where it came from,
    with its metadata (camera, render settings) and the chunks it stores."""
    path = Path(path)
    if not path.is_file():
        raise WorldFileError(f"{label or path} does not exist")
    _finish_interrupted_save(path)
    connection = connect_read_only(path)
    try:
        _check_schema(connection, label or path)
        meta = read_metadata(connection.execute("SELECT key, value FROM meta").fetchall(), label or path)
    except (sqlite3.DatabaseError, UnicodeDecodeError) as error:  # SQLite's messages may quote damaged names
        raise WorldFileError(f"{label or path} is not a readable voxedit world: {error}") from error
    finally:
        connection.close()
    palette = stored_palette(meta)
    try:
        source = StoredChunks(path, skip_damaged, label, palette=palette)
    except sqlite3.DatabaseError as error:
        raise WorldFileError(f"{label or path} is not a readable voxedit world: {error}") from error
    settings = meta.get("generator")
    generator = terrain_generator(settings) if settings and settings["name"] == "terrain" else None
    world = World(generator=generator, palette=palette, source=source)
    world.damaged_chunks = source.damaged
    if progress is not None:
        progress(1, 1)
    metadata = {k: v for k, v in meta.items() if k not in ("format", "app", "palette", *IDENTITY_KEYS)}
    world_id = meta.get("world_id")
    document = WorldDocument(path=str(path), metadata=metadata, edited=set(source.keys), world_id=world_id)
    document.file = FileIdentity(world_id, source.save_id, *source.place)
    return world, document


def open_copy(path, progress: Progress | None = None, skip_damaged: bool = False) -> tuple[World, WorldDocument]:
    """Open a copy of a world file that another editor may be writing (it holds the file): read from a
    private snapshot of it, taken at once, so the copy never changes under the world. The document is
    untitled (saving asks for a path) and names the file it copies (`copy_of`)."""
    path = Path(path)
    if not path.is_file():
        raise WorldFileError(f"{path} does not exist")
    _finish_interrupted_save(path)
    folder = Path(tempfile.mkdtemp(prefix="voxedit-copy-"))
    snapshot = folder / path.name
    try:
        try:
            original = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True, timeout=10)
            copy = sqlite3.connect(snapshot)
            try:
                original.backup(copy)  # page by page, in one read transaction: the file as of one moment
            finally:
                copy.close()
                original.close()
        except sqlite3.Error as error:
            raise WorldFileError(f"{path} cannot be copied: {error}") from error
        world, document = open_document(snapshot, progress, skip_damaged, label=path)
    finally:  # the open connection keeps the snapshot's data; nothing is left behind on disk
        _remove_with_sidecars(snapshot)
        folder.rmdir()
    document.path, document.copy_of = None, str(path)
    document.file = document.world_id = None  # a copy is a world of its own from its first save on
    return world, document


def stored_keys(path) -> set:
    """The keys of the chunks the world file at `path` stores (empty when there is no such file).

    After a crash the recovery file is the whole world; the keys its world's own file stores beside it are
    what a save into that file must also write (a chunk the recovery no longer has is deleted there)."""
    path = Path(path)
    if not path.is_file():
        return set()
    _finish_interrupted_save(path)
    connection = connect_read_only(path)
    try:
        _check_schema(connection, path)
        return read_index(connection, path, skip_damaged=True)[0]
    except sqlite3.DatabaseError as error:
        raise WorldFileError(f"{path} is not a readable voxedit world: {error}") from error
    finally:
        connection.close()


def _finish_interrupted_save(path: Path) -> None:
    """A save killed mid-transaction leaves a hot journal beside the file; reading it read-only
    would fail, so let SQLite roll it back first, which restores the last completed save."""
    if not path.with_name(path.name + "-journal").exists():
        return
    try:
        connection = sqlite3.connect(path)
        try:
            connection.execute("SELECT count(*) FROM sqlite_master").fetchone()
        finally:
            connection.close()
    except sqlite3.Error as error:
        raise WorldFileError(f"{path} has an interrupted save that cannot be rolled back: {error}") from error


def _check_schema(connection, path) -> None:
    """A world file holds exactly the tables and indexes the format defines, each exactly as it defines it.

    Anything else is SQL of the file's own, which SQLite would run for us: a view or a virtual table when
    read (a recursive view never ends), a trigger when a save writes (one that deletes every chunk), a
    generated column, a default or a check each time a row is read or written. So the file is refused,
    naming what it holds, before any of it runs (a save's connection denies it all the same)."""
    entries = connection.execute("SELECT type, name, sql FROM sqlite_master").fetchall()
    for kind, name, sql in entries:
        if (kind, name) not in _SCHEMA:
            what = _text(kind)
            raise WorldFileError(f"{path} is not a voxedit world: it holds a {what} {_text(name)!r}")
        if kind == b"table" and _words(sql) != _words(_TABLES[name.decode()].encode()):
            raise WorldFileError(f"{path} is not a voxedit world: its {_text(name)} table has other columns")
    missing = _SCHEMA - {(kind, name) for kind, name, _ in entries}
    if any(kind == b"table" for kind, _ in missing):
        raise WorldFileError(f"{path} is not a voxedit world (no meta and chunks tables)")


def _words(sql) -> bytes | None:
    """A table's SQL without its spacing and case, as SQLite keeps what was typed."""
    return b"".join(sql.lower().split()) if isinstance(sql, bytes) else None


def _text(value) -> str:
    return value.decode("utf-8", "replace") if isinstance(value, bytes) else str(value)
