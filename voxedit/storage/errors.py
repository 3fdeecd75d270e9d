"""What can go wrong with a world file, as exceptions whose messages a person can act on.

Every failure to read or write a world file is a WorldFileError. Two kinds
say more: a DamagedChunkError names the chunk, so a reader can skip it and go
on, a WorldLockedError says who holds the file, so the editor can offer a
read-only copy instead, and a WorldReplacedError says that the file at the
world's path is another one now, so the editor can ask before saving over it.
"""

from __future__ import annotations


class WorldFileError(Exception):
    """A world file cannot be read or written; the message says what is wrong."""


class DamagedChunkError(WorldFileError):
    """One chunk of a world file is damaged; `key` is its (cx, cy, cz) as stored."""

    def __init__(self, path, key, reason: str):
        super().__init__(f"{path}: chunk {key} is damaged ({reason})")
        self.key = key


class WorldLockedError(WorldFileError):
    """The world file is held by another editor; `holder` has its pid, user and host where they are known."""

    def __init__(self, path, holder: dict):
        labels = (("pid", "process"), ("user", "of"), ("host", "on"))
        who = " ".join(f"{label} {holder[key]}" for key, label in labels if key in holder)
        super().__init__(
            f"{path} is open in another voxedit ({who or 'which one is not known'}); "
            "close it there, or open a read-only copy"
        )
        self.path = str(path)
        self.holder = holder


class WorldReplacedError(WorldFileError):
    """The file at the world's path is no longer the one it was opened from or last saved to: a sync
    client, a checkout or a copy replaced it. A save writes nothing then: saving over it takes
    `save_world(..., overwrite=True)`, which writes the whole world in its place, or another path."""

    def __init__(self, path):
        super().__init__(
            f"{path} was replaced by another program since this world was opened or last saved; nothing was "
            "written: overwrite it with the whole world, or save under another name"
        )
        self.path = str(path)
