"""The session's files (`session.files`): opening and saving its world, the lock on its file, the autosave
and the recovery of the work an editor left behind.

It holds the lock on the world file the session has open (`voxedit.storage.lock_world`), from the open or
the first save until the world is replaced or the session closes, so a second editor is refused; a Save As
takes the new file's lock before writing and lets the old one go after. The autosave writes a complete copy
to the recovery file with a record of whose work it is (see `voxedit.session.recovery`), and a recovery is
offered only while it is news. Damaged chunks are told of as they are found (a status line and the
session's `damaged_chunk` event): they read as missing, and a save leaves them in their file as they are.
"""

from __future__ import annotations

import os
from dataclasses import asdict, replace
from pathlib import Path

from voxedit.session.recovery import RECOVERY_KEY, is_offered, read_record, recovery_record, set_aside
from voxedit.storage import (
    SUFFIX,
    StoredChunks,
    WorldLock,
    lock_world,
    open_copy,
    open_document,
    save_world,
    stored_keys,
)

_CAMERA_KEYS = ("x", "y", "z", "yaw", "pitch")


def default_data_dir() -> Path:
    """Where an untitled world's autosave goes: the app-data folder (on Linux ~/.local/share/voxedit/voxedit)."""
    return Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share") / "voxedit" / "voxedit"


class SessionFiles:
    """The file side of one session: `open`, `save`, the autosave and its recovery, and the file's lock."""

    def __init__(self, session, data_dir: str | Path | None = None):
        self.session = session
        #: where the untitled world's autosave goes
        self.data_dir = Path(data_dir) if data_dir is not None else default_data_dir()
        self._lock: WorldLock | None = None  # the lock on the document's file, held while it is open here

    # ---------------------------------------------------------------- locks
    def lock_for(self, path) -> WorldLock | None:
        """The lock of the world file at `path`: the one held if it is that file's, else taken now
        (WorldLockedError when another editor holds it)."""
        if path is None:
            return None
        if self._lock is not None and self._lock.path == os.path.realpath(path):
            return self._lock
        return lock_world(path)

    def keep_lock(self, lock: WorldLock | None) -> None:
        """Hold `lock` from now on, releasing the one held before."""
        if self._lock is not None and self._lock is not lock:
            self._lock.release()
        self._lock = lock

    def drop_unkept(self, lock: WorldLock | None) -> None:
        """Release a lock taken for something that then failed, unless it is the one held."""
        if lock is not None and lock is not self._lock:
            lock.release()

    # ------------------------------------------------------- open and save
    def open(self, path, progress=None, *, read_only: bool = False, camera=None) -> None:
        """Replace the session's world with a saved one, and hold its file's lock; WorldFileError (and
        nothing changed) for a bad file, WorldLockedError when another editor has it open.

        `read_only` opens a copy instead, without the lock (what a second editor may do): it is untitled,
        so saving it asks for a path, and the document says what it is a copy of (`copy_of`)."""
        lock = None if read_only else self.lock_for(path)
        try:
            world, document = (open_copy if read_only else open_document)(path, progress, skip_damaged=True)
            self._report_damage(world)
            self.session.replace_world(world, camera, document, lock=lock)
        except BaseException:
            self.drop_unkept(lock)
            raise

    def save(self, path=None, progress=None, *, overwrite: bool = False) -> Path:
        """Save to `path`, or to the world's own file (only what changed); an untitled world needs a path.

        WorldReplacedError, and nothing written, when the file at the world's own path is no longer the one
        it was opened from or last saved to (a sync client or a checkout replaced it); `overwrite` then
        writes the whole world in its place. A new path's lock is taken before the save (WorldLockedError
        when another editor holds that file), and the old file's is released once the save is done."""
        session = self.session
        if path is None and session.document.path is None:
            raise ValueError("this world is untitled: saving it needs a path, as in session.save('world.voxw')")
        path = Path(path if path is not None else session.document.path)
        old_recovery = self.recovery_path()
        self._store_view()
        lock = self.lock_for(path)  # a new path: its lock, taken first; the old file's goes after the save
        try:
            save_world(session.world, path, progress, document=session.document, overwrite=overwrite)
        except BaseException:
            self.drop_unkept(lock)
            raise
        self.keep_lock(lock)
        session.document.copy_of = None
        old_recovery.unlink(missing_ok=True)  # the save holds everything the autosave did
        session.events.document_changed.emit()
        return path

    def _store_view(self) -> None:
        """Put the camera and render settings into the document's metadata, to be saved with it."""
        view, metadata = self.session.view, self.session.document.metadata
        metadata["camera"] = {k: getattr(view.camera, k) for k in _CAMERA_KEYS}
        metadata["render"] = {k: v for k, v in asdict(view.render).items() if k != "preview"}

    # ------------------------------------------------------------- recovery
    def recovery_path(self) -> Path:
        """Where the autosave of this world goes: beside its file, or in the app-data folder while untitled."""
        document = self.session.document
        if document.path:
            return Path(document.path + ".recovery")
        return self.data_dir / f"untitled{SUFFIX}.recovery"

    def autosave(self) -> Path | None:
        """Write a complete copy to the recovery file if there are unsaved changes; returns its path.

        The copy's metadata says whose work it is and which save of the world's file it is based on (see
        `voxedit.session.recovery`), so that a later session offers it only while it is news."""
        session = self.session
        if not session.modified:
            return None
        path = self.recovery_path()
        path.parent.mkdir(parents=True, exist_ok=True)
        self._store_view()
        record = recovery_record(session.session_id, session.document)
        copy = replace(session.document, metadata={**session.document.metadata, RECOVERY_KEY: record})
        save_world(session.world, path, document=copy, as_copy=True)  # the copy takes what the save does to it
        return path

    def pending_recovery(self) -> Path | None:
        """The recovery file to offer for the world now open (`recover` takes it, `discard_recovery` declines
        it), or None: one left by another session, based on the save the world's file holds now (the
        rules are in `voxedit.session.recovery`). A read-only copy has none.

        A recovery there that must not be offered (older than the file, this session's own, unreadable) is
        set aside as NAME-stale-N, and a message says so: nothing is deleted that was not saved."""
        session, path = self.session, self.recovery_path()
        if session.document.copy_of is not None or not path.is_file():
            return None
        if is_offered(read_record(path), session.session_id, session.document.path):
            return path
        try:
            kept = f"kept as {set_aside(path).name}"
        except OSError as error:  # a read-only folder: it stays, and is looked at again next time
            kept = f"left as it is ({error.strerror})"
        session.events.message.emit(f"{path} holds no unsaved work on this world as it is now; {kept}")
        return None

    def discard_recovery(self) -> None:
        self.recovery_path().unlink(missing_ok=True)

    def recover(self) -> None:
        """Replace the world with its autosave (after a crash): the work it holds is unsaved until the next save.

        The world stays the document's: its path and the file it was opened from, so the next save goes
        into that file as into any other. The autosave is a complete file, so every chunk it stores is
        unsaved, and so is every chunk the world's own file stores: one that the autosave no longer has
        (cleared to air) must go from that file too."""
        session = self.session
        world, recovered = open_document(self.recovery_path(), skip_damaged=True)
        self._report_damage(world)
        own = stored_keys(session.document.path) if session.document.path else set()
        metadata = {k: v for k, v in recovered.metadata.items() if k != RECOVERY_KEY}
        chunks = recovered.edited | own
        document = replace(session.document, metadata=metadata, unsaved=set(chunks), edited=chunks, copy_of=None)
        session.replace_world(world, document=document)

    # --------------------------------------------------------------- damage
    def _report_damage(self, world) -> None:
        """Chunks are read as the world needs them: tell of each damaged one as it is found (it reads as
        missing, and a save leaves it in its file as it is)."""
        if isinstance(world.source, StoredChunks):
            for key in world.damaged_chunks:
                self._tell_damage(key, f"{world.source.label}: chunk {key} is no chunk of a world; it is left out")
            world.source.on_damaged = lambda key, error: self._tell_damage(key, f"{error}; it reads as missing")

    def _tell_damage(self, key, text: str) -> None:
        self.session.events.damaged_chunk.emit(key, text)
        self.session.events.message.emit(text)
