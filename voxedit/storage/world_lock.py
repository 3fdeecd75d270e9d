"""One editor per world file: an OS lock on a file beside it, which dies with the process that holds it.

`lock_world(path)` takes the lock or raises WorldLockedError, which says who
holds it (process id, user and host, as the holder wrote them into the lock
file). An editor takes it when it opens a world and keeps it until it closes
the world; a second editor that tries is refused and can offer a read-only
copy instead (`open_copy`, read from a snapshot): opening never takes the lock.

The lock is two `flock`s. One is on "<world>.lock" beside the world's real
path (links resolved): a Save As replaces the world file with a new one, and
a lock on the old file alone would not hold the new one, nor a path whose
file does not exist yet. The other is on the world file itself, its inode:
a hard link gives one file two names and so two lock files, and only the
file's own lock makes the second editor's open through the other name the
same "in use" refusal (who holds it is read from /proc/locks where there is
one). After a save writes the file anew, the holder moves that lock to the
new file (`WorldLock.follow_file`). The kernel drops a flock when its holder
exits, however it exits, so a crash or a kill never leaves a stale lock; a
lock file left by one is harmless and taken over by the next editor.
Releasing removes the lock file while still holding it, and a newcomer
checks that the file it locked is still the one at the path, so two editors
never both hold "the" lock.

A flock is not a POSIX record lock, so it never meets SQLite's own locks on
the file; but closing any descriptor of a file drops this process's POSIX
locks on it, so the file's descriptor is closed only where no save of this
process is running on it (at release, and after a save replaced the file).

`save_world` takes the lock for the length of a save unless this process
holds it already, so a save never writes over a file another editor has open
or is saving. The lock is advisory: only voxedit honours it.
"""

from __future__ import annotations

import fcntl
import getpass
import json
import os
import socket

from voxedit.storage.errors import WorldFileError, WorldLockedError

_held: dict[str, WorldLock] = {}  # the locks this process holds, by the world file's real path


class WorldLock:
    """The lock on one world file, held until `release` (or the end of a `with` block, or of the process)."""

    def __init__(self, world_path: str, descriptor: int, pin: int | None):
        self.path = world_path
        self._descriptor = descriptor
        self._pin = pin  # the descriptor that holds the world file's own lock (None: no file yet)
        _held[world_path] = self

    def follow_file(self) -> None:
        """The world file at the path was written anew (a new inode): hold that file from now on."""
        if self._descriptor is None:
            return
        old, self._pin = self._pin, _lock_file_itself(self.path)
        if old is not None:
            os.close(old)

    def release(self) -> None:
        """Let the world file go; releasing twice is harmless."""
        if self._descriptor is None:
            return
        _held.pop(self.path, None)
        _remove_held(self._descriptor, self.path)
        if self._pin is not None:
            os.close(self._pin)
        self._descriptor = self._pin = None

    def __enter__(self) -> WorldLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def lock_world(path) -> WorldLock:
    """Take the lock on the world file at `path` (which need not exist yet).

    Raises WorldLockedError when another editor holds it (this process too,
    through another WorldLock), and WorldFileError when the lock file cannot
    be made (a read-only folder). After a Save As to a new path, take the
    new path's lock before saving and release the old one after.
    """
    try:
        return acquire(path)
    except OSError as error:
        raise WorldFileError(f"cannot lock {path}: {error}") from error


def held_here(path) -> bool:
    """Whether this process holds the lock on the world file at `path`."""
    return os.path.realpath(path) in _held


def follow_saved_file(path) -> None:
    """A save wrote the world file at `path` anew: the lock this process holds on it (if any) moves to it."""
    lock = _held.get(os.path.realpath(path))
    if lock is not None:
        lock.follow_file()


def acquire(path) -> WorldLock:
    """`lock_world`, but an OSError stays one, for callers that report it in their own words."""
    world_path = os.path.realpath(path)
    while True:
        descriptor = os.open(_lock_path(world_path), os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(descriptor)
            os.close(descriptor)
            raise WorldLockedError(path, holder) from None
        except BaseException:
            os.close(descriptor)
            raise
        if _still_at(descriptor, _lock_path(world_path)):
            break
        os.close(descriptor)  # its holder released it and removed it after we opened it: take the new one
    try:
        pin = _lock_file_itself(world_path)
    except BlockingIOError:  # held through another name of the same file (a hard link)
        _remove_held(descriptor, world_path)
        raise WorldLockedError(path, _inode_holder(world_path)) from None
    except BaseException:
        os.close(descriptor)
        raise
    _write_holder(descriptor)
    return WorldLock(world_path, descriptor, pin)


def _lock_file_itself(world_path: str) -> int | None:
    """Lock the world file's own inode (BlockingIOError when another editor holds it by any name); its
    descriptor, or None when there is no file yet."""
    try:
        pin = os.open(world_path, os.O_RDONLY | os.O_CLOEXEC)
    except FileNotFoundError:
        return None
    try:
        fcntl.flock(pin, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BaseException:
        os.close(pin)
        raise
    return pin


def _inode_holder(world_path: str) -> dict:
    """Who holds the flock on the world file's inode, as /proc/locks tells it (Linux): its pid and this host."""
    try:
        status = os.stat(world_path)
        with open("/proc/locks") as table:
            lines = table.read().splitlines()
    except OSError:
        return {}
    place = f"{os.major(status.st_dev):02x}:{os.minor(status.st_dev):02x}:{status.st_ino}"
    for line in lines:
        fields = line.split()
        if len(fields) >= 6 and fields[1] == "FLOCK" and fields[5] == place and fields[4].isdigit():
            return {"pid": int(fields[4]), "host": socket.gethostname()}
    return {}


def _remove_held(descriptor: int, world_path: str) -> None:
    """Remove the lock file while still holding it (see the module's docstring), then let it go."""
    try:
        os.unlink(_lock_path(world_path))
    except OSError:
        pass
    os.close(descriptor)


def _lock_path(world_path: str) -> str:
    return world_path + ".lock"


def _still_at(descriptor: int, path: str) -> bool:
    try:
        on_disk = os.stat(path)
    except FileNotFoundError:
        return False
    held = os.fstat(descriptor)
    return (held.st_dev, held.st_ino) == (on_disk.st_dev, on_disk.st_ino)


def _write_holder(descriptor: int) -> None:
    try:
        user = getpass.getuser()
    except (KeyError, OSError):  # no name for this uid (a container)
        user = None
    holder = {"pid": os.getpid(), "user": user, "host": socket.gethostname()}
    os.ftruncate(descriptor, 0)
    os.pwrite(descriptor, json.dumps({k: v for k, v in holder.items() if v is not None}).encode(), 0)


def _read_holder(descriptor: int) -> dict:
    """Who wrote the lock file, as far as it says: only a whole pid and short names are believed."""
    try:
        holder = json.loads(os.pread(descriptor, 4096, 0))
    except (OSError, ValueError):  # being written right now, or not ours
        return {}
    if not isinstance(holder, dict):
        return {}
    checks = {"pid": lambda v: type(v) is int, "user": _short_name, "host": _short_name}
    return {k: v for k, v in holder.items() if k in checks and checks[k](v)}


def _short_name(value) -> bool:
    return isinstance(value, str) and 0 < len(value) <= 255 and value.isprintable()
