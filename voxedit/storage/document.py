"""The file side of a world: where it lives, what its file keeps beside the chunks, and what changed since
the last save.

A `WorldDocument` follows the world's change events: chunks an edit wrote
(blocks, or light that spread from it) are unsaved until the next save;
chunks an edit changed the blocks of are edited for good, which is what a
generated world's file keeps (everything else comes back from the seed).
Generated columns arriving change neither. A change of the world's palette
leaves the document unsaved until the next save (the file keeps the
palette).

A save runs for a while, and the window pumps events during it (its
progress dialog), so an edit can land in the middle: the document watches
the save (`begin_save`), and what changed meanwhile stays unsaved when the
save is done, so the next save writes it.

The document also knows which file it belongs to (`file`: the world and save
ids the file held and its identity on disk, as opened or last saved), so a
save can tell that the file at its path was replaced meanwhile.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from voxedit.world import ChunkKey, World, WorldChange


@dataclass(frozen=True)
class FileIdentity:
    """Which file a world file is: the ids in its metadata and where it is on disk (device, inode).

    A file replaced under its name (a sync client or a checkout renames another over it) is another inode;
    one copied over in place keeps the inode but holds another world's ids, or another save's."""

    world_id: str | None
    save_id: str | None
    device: int
    inode: int


@dataclass
class WorldDocument:
    #: the file the world was last saved to or opened from (None: never saved)
    path: str | None = None
    #: what the file keeps beside the chunks: camera, render settings (seed and generator come from the world)
    metadata: dict = field(default_factory=dict)
    #: chunks whose blocks or light changed since the last save
    unsaved: set[ChunkKey] = field(default_factory=set)
    #: chunks a person changed, ever (including the ones read from the file)
    edited: set[ChunkKey] = field(default_factory=set)
    #: the world's palette changed since the last save
    palette_unsaved: bool = False
    #: the file this untitled world is a read-only copy of (opened while another editor held it), or None
    copy_of: str | None = None
    #: the world's id, fixed at its first save and kept in its file (None: never saved, or an older file)
    world_id: str | None = None
    #: the file at `path` as it was opened or last saved (None: no file yet)
    file: FileIdentity | None = None
    #: what changed while a save runs (None: no save running)
    _during_save: set | None = field(default=None, repr=False)
    _palette_during_save: bool = field(default=False, repr=False)

    @property
    def save_id(self) -> str | None:
        """The id of the save the document's file holds (the one opened, or the last one made)."""
        return None if self.file is None else self.file.save_id

    def follow(self, world: World) -> None:
        world.events.changed.connect(self._on_world_changed)

    def unfollow(self, world: World) -> None:
        world.events.changed.disconnect(self._on_world_changed)

    def _on_world_changed(self, change: WorldChange) -> None:
        if not change.generated:
            self.unsaved |= change.written
            self.edited |= change.edited
            if self._during_save is not None:
                self._during_save |= change.written
        if change.palette:
            self.palette_unsaved = True
            self._palette_during_save = self._during_save is not None

    @property
    def modified(self) -> bool:
        """Whether anything changed since the last save."""
        return bool(self.unsaved) or self.palette_unsaved

    def begin_save(self) -> None:
        """A save starts: what changes from now on is still unsaved after it (`mark_saved`)."""
        self._during_save, self._palette_during_save = set(), False

    def abandon_save(self) -> None:
        """The save failed: everything stays unsaved, as it was."""
        self._during_save = None

    def mark_saved(self, path, file: FileIdentity | None = None) -> None:
        """The save begun by `begin_save` is complete in `path` (now the file `file`): only what changed
        while it ran is still unsaved."""
        self.path = str(path)
        self.unsaved = self._during_save or set()
        self.palette_unsaved = self._palette_during_save
        self._during_save, self._palette_during_save = None, False
        if file is not None:
            self.file, self.world_id = file, file.world_id
