"""A world file's chunks, read when they are first needed: the chunk source of a lazily opened World.

Opening a world reads its metadata and an index of the stored keys, nothing
more, and keeps a read-only connection to the file. `read(key)` then reads
and decodes one chunk (`decode_chunk`: bounded, checksummed) the first time
the world needs it, so a world of a million chunks opens in about a second
and costs memory only for what is looked at.

The connection stays open on the file as it was opened, so when a sync
client or a checkout renames another file over the path, the chunks not
read yet still come from the world's own file, never from the one that
replaced it. Nobody else writes that file: the editor holding the file's
lock only writes chunks it holds in memory, and after each save the source
follows the file the world was saved to (`follow_save`). A file copied over
in place (the same inode, another world's rows) cannot be read around: each
read checks that the file still holds the save it was opened at (its
`save_id`), and a chunk read after that is a WorldReplacedError (damaged,
with `skip_damaged`), never another world's chunk. A read-only copy of a
file another editor holds is read from a private snapshot instead
(`voxedit.storage.world_file.open_copy`).

No statement run here or by a save may run SQL the file brings: the
connections deny, through SQLite's authorizer, every access made by a
trigger or a view (see `deny_file_sql`).

A key that is not a chunk of the world (a text or real coordinate, a chunk
above or below it) is found when the index is read; a chunk whose bytes are
damaged, when it is read. Either is a DamagedChunkError, or with
`skip_damaged` it reads as missing, leaves `keys` and is listed in
`damaged`. Reads come from the thread that owns the world; a lock keeps the
connection safe all the same.
"""

from __future__ import annotations

import json
import os
import sqlite3
import threading
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

from voxedit.blocks import Palette
from voxedit.storage.chunk_codec import decode_blocks, decode_chunk, verify_row
from voxedit.storage.errors import DamagedChunkError, WorldFileError, WorldReplacedError

MAX_VALUE_BYTES = 1 << 20  # a layer is at most ~33 KB and metadata far less: anything longer is not ours
_GOOD_KEY = "typeof(cx) = 'integer' AND typeof(cy) = 'integer' AND typeof(cz) = 'integer' AND cy BETWEEN 0 AND 7"
_SMALL = f"length(blocks) <= {MAX_VALUE_BYTES} AND length(light) <= {MAX_VALUE_BYTES}"
#: past this many keys, rows are copied by reading the table through once instead of one by one
_BULK = 256


def connect_read_only(path: Path) -> sqlite3.Connection:
    """A read-only connection that reads no value past MAX_VALUE_BYTES, hands text back as bytes and runs no
    SQL of the file's own."""
    try:
        connection = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True, check_same_thread=False)
    except sqlite3.Error as error:
        raise WorldFileError(f"{path} cannot be opened: {error}") from error
    connection.setlimit(sqlite3.SQLITE_LIMIT_LENGTH, MAX_VALUE_BYTES)
    connection.text_factory = bytes  # text is decoded where it is read, so bad UTF-8 is damage like any other
    deny_file_sql(connection)
    return connection


def deny_file_sql(connection: sqlite3.Connection) -> None:
    """Refuse, when a statement is prepared, everything a trigger or a view of the file would do.

    SQLite names the trigger or view behind each access it authorizes; our statements touch tables only,
    so an access with a name comes from SQL the file brought (a trigger on the meta table that deletes
    every chunk, say) and is denied: the statement fails instead of running it."""

    def authorize(_action, _arg1, _arg2, _database, trigger_or_view):
        return sqlite3.SQLITE_OK if trigger_or_view is None else sqlite3.SQLITE_DENY

    connection.set_authorizer(authorize)


#: the save id row's text, as a column of a query on the chunks: read in the same statement (and so the same
#: read transaction) as the rows, it costs next to nothing where a statement of its own costs as much as a row
_SAVE_TEXT = "(SELECT value FROM meta WHERE key = 'save_id')"


def read_save_id(connection: sqlite3.Connection) -> str | None:
    """The save id a world file's metadata holds (None in a file from before ids, or a damaged one)."""
    return _save_id(connection.execute(f"SELECT {_SAVE_TEXT}").fetchone()[0])


def _save_id(text) -> str | None:
    try:
        value = json.loads(text) if text is not None else None
    except (ValueError, TypeError):
        return None
    return value if isinstance(value, str) else None


def file_place(path) -> tuple[int, int]:
    """(device, inode) of the file at `path`: which file it is, whatever its name."""
    status = os.stat(path)
    return status.st_dev, status.st_ino


def read_index(connection: sqlite3.Connection, path, skip_damaged: bool) -> tuple[set, list]:
    """The keys of the stored chunks, and the keys that are no chunk of the world (with `skip_damaged`;
    without it the first of those is a DamagedChunkError)."""
    bad = connection.execute(f"SELECT cx, cy, cz FROM chunks WHERE NOT ({_GOOD_KEY})").fetchall()
    if bad and not skip_damaged:
        raise DamagedChunkError(path, tuple(bad[0]), "it lies outside the world")
    keys = set(connection.execute(f"SELECT cx, cy, cz FROM chunks WHERE {_GOOD_KEY}").fetchall())
    return keys, [tuple(key) for key in bad]


class StoredChunks:
    """The stored chunks of one world file: `keys`, the index, and `read(key)`, one chunk decoded."""

    def __init__(self, path, skip_damaged: bool = False, label=None, palette: Palette | None = None):
        self.path = Path(path)
        #: the world's palette: a chunk holding an id it has no entry for is damaged (None: the built-in one)
        self.palette = palette
        #: the name messages give the file (a read-only copy is read from a snapshot but named as the original)
        self.label = label if label is not None else self.path
        self.skip_damaged = skip_damaged
        #: keys found to be no chunk of the world, or damaged, so far (with skip_damaged)
        self.damaged: list = []
        #: called with (key, error) when a damaged chunk is skipped
        self.on_damaged: Callable | None = None
        self.keys: set = set()
        self._lock = threading.Lock()
        self._connect(self.path)

    def _connect(self, path: Path) -> None:
        """Read from `path` from now on: its index into `keys` (in place: the world holds this set), its format,
        the save it holds and where it is on disk."""
        connection = connect_read_only(path)
        try:
            version = connection.execute("SELECT value FROM meta WHERE key = 'format'").fetchone()
            keys, bad = read_index(connection, self.label, self.skip_damaged)
            save_id, place = read_save_id(connection), file_place(path)
        except BaseException:
            connection.close()
            raise
        self.keys.clear()
        self.keys.update(keys)
        self.damaged.extend(bad)
        with self._lock:
            old = getattr(self, "_connection", None)
            self._connection, self.version = connection, int(version[0]) if version else 1
            #: the save the file held when it was opened or last saved here, and (device, inode) of the file
            self.save_id, self.place = save_id, place
        if old is not None:
            old.close()

    # --------------------------------------------------------------- reading
    def read(self, key) -> tuple | None:
        """(blocks, light) of the stored chunk at `key`; None when it is damaged and skipped."""
        try:
            row = self.row(key)
            if row is None:
                raise DamagedChunkError(self.label, key, "it is no longer in the file")
            return decode_chunk(self.label, key, *row, self.version, self.palette)
        except DamagedChunkError as error:
            return self._damaged(key, error)

    def row(self, key) -> tuple[bytes, bytes] | None:
        """The stored (blocks, light) blobs of the chunk at `key`, as they are in the file, or None."""
        query = (  # always one row: the save id, and the chunk's layers or nulls
            f"SELECT saved.value, blocks, light FROM (SELECT {_SAVE_TEXT} AS value) AS saved"
            " LEFT JOIN chunks ON cx = ? AND cy = ? AND cz = ?"
        )
        with self._lock:
            try:
                rows = self._connection.execute(query, key).fetchall()  # fetched whole: no statement stays open
            except sqlite3.DatabaseError as error:  # past the value limit, a malformed page
                raise DamagedChunkError(self.label, key, f"it cannot be read: {error}") from error
        save_text, blocks, light = rows[0]
        self._check_unchanged(key, save_text)
        return None if blocks is None else (blocks, light)

    def _check_unchanged(self, key, save_text) -> None:
        """Raise when the file no longer holds the save it was opened at (`save_text`, read with the rows):
        another program wrote over it in place, and its rows are another world's."""
        if _save_id(save_text) != self.save_id:
            error = WorldReplacedError(self.label)
            if self.skip_damaged:  # found as damage is, so the world goes on and says so
                raise DamagedChunkError(self.label, key, str(error)) from error
            raise error

    def block_layers(self, keys: Iterable) -> Iterator[tuple[tuple, object]]:
        """(key, block layer: a 32³ uint8 array or one id) for each of `keys` the file holds, decoded and checked
        as `read` checks blocks (the light is left for `read`), in one pass over the table for many keys: what
        a scan for the chunks holding an id needs. What fails is damaged, as in `read`."""

        def decode(key, blocks, _light):
            return decode_blocks(self.label, key, blocks, self.version, self.palette)

        return ((key, layer) for key, _, _, layer in self._checked(keys, decode))

    def checked_rows(self, keys: Iterable) -> Iterator[tuple[tuple, bytes, bytes]]:
        """(key, blocks, light) as stored, for each of `keys` the file holds whose checksums hold (a file of
        format 2 or later: format-1 rows have none); what fails is damaged, as in `read`."""

        def verify(key, blocks, light):
            verify_row(self.label, key, blocks, light)

        return ((key, blocks, light) for key, blocks, light, _ in self._checked(keys, verify))

    def _checked(self, keys: Iterable, check: Callable) -> Iterator[tuple[tuple, bytes, bytes, object]]:
        """(key, blocks, light, what `check(key, blocks, light)` returns) for each of `keys` the file holds;
        a row `check` finds damaged (DamagedChunkError) is skipped as damaged, as in `read`."""
        keys = [k for k in keys if k in self.keys]
        for key, blocks, light in self._rows(keys):
            try:
                checked = check(key, blocks, light)
            except DamagedChunkError as error:
                self._damaged(key, error)
                continue
            yield key, blocks, light, checked

    def _rows(self, keys: list) -> Iterator[tuple[tuple, bytes, bytes]]:
        if len(keys) <= _BULK:
            for key in keys:
                try:
                    row = self.row(key)
                except DamagedChunkError as error:
                    self._damaged(key, error)
                    continue
                if row is not None:
                    yield key, *row
            return
        wanted, found = set(keys), set()
        with self._lock:  # one pass over the table, streamed: the rows may be far more than fit in memory
            try:
                for save_text, *key, blocks, light in self._connection.execute(
                    f"SELECT {_SAVE_TEXT}, cx, cy, cz, blocks, light FROM chunks WHERE {_SMALL}"
                ):
                    key = tuple(key)
                    self._check_unchanged(key, save_text)
                    if key in wanted:
                        found.add(key)
                        yield key, blocks, light
            except sqlite3.DatabaseError as error:
                raise WorldFileError(f"{self.label} cannot be read: {error}") from error
        for key in wanted - found:  # a value past the limit
            self._damaged(key, DamagedChunkError(self.label, key, "a layer is past the size limit"))

    def _damaged(self, key, error: DamagedChunkError) -> None:
        if not self.skip_damaged:
            raise error
        self.keys.discard(key)
        self.damaged.append(key)
        if self.on_damaged is not None:
            self.on_damaged(key, error)
        return None

    # ---------------------------------------------------------------- saving
    def follow_save(self, path, written: Iterable, deleted: Iterable, save_id: str | None) -> None:
        """The world was saved to `path` (and is in memory what it is there), as the save `save_id`: read from
        that file from now on. Saved into this very file (the same inode), only the index changes: `written`
        keys are stored now, `deleted` are not; a file written whole in place of it is read anew."""
        path = Path(path)
        if file_place(path) == self.place:
            self.keys.update(written)
            self.keys.difference_update(deleted)
            self.save_id = save_id
            return
        self._connect(path)
        self.path, self.label = path, path

    def close(self) -> None:
        with self._lock:
            self._connection.close()
