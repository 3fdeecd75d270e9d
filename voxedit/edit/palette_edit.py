"""Changes of a world's palette as undoable steps: add a colour, change one, remove one.

A palette edit records the entries it touched before and after, so undo and
redo put them back exactly (`Palette.restore`), and the world relights and
remeshes what that changes by itself (a colour alone remeshes nothing). A
removal that replaces a colour still in use is one step of two parts: the
voxels rewritten through the one commit path, then the entry taken out;
undone, the entry comes back first and then its voxels.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from voxedit.blocks import Block
from voxedit.edit.edits import Edit, EditGroup, commit
from voxedit.world import CHUNK_SIZE, World, palette_effects

#: what the undo history's budget counts for one entry of a palette edit
_ENTRY_BYTES = 128


@dataclass
class PaletteEdit:
    """Entries of a world's palette by id, before and after the change (None: no entry)."""

    before: dict[int, Block | None]
    after: dict[int, Block | None]
    chunks: set = field(default_factory=set)  # none: the world remeshes what a palette change needs

    @property
    def changed(self) -> int:
        return sum(self.before[i] != self.after[i] for i in self.after)

    @property
    def nbytes(self) -> int:
        return _ENTRY_BYTES * len(self.after)

    def undo(self, world: World) -> set:
        world.palette.restore(self.before)
        return set()

    def redo(self, world: World) -> set:
        world.palette.restore(self.after)
        return set()


def add_colour(world: World, color, name: str | None = None, emission: int = 0, *, opaque: bool | None = None):
    """Add an entry to the world's palette (see `Palette.add`); returns (its id, the PaletteEdit)."""
    block_id = world.palette.add(color, name, emission, opaque=opaque)
    return block_id, PaletteEdit({block_id: None}, {block_id: world.palette[block_id]})


def update_colour(world: World, key: int | str, **changes) -> PaletteEdit:
    """Change an entry's colour, name, emission or opacity (see `Palette.update`) as one edit."""
    old = world.palette[key]
    new = world.palette.update(old.id, **changes)
    return PaletteEdit({old.id: old}, {old.id: new})


def added_entries(world: World, ids) -> PaletteEdit:
    """The edit that added these entries (already in the palette): undone, they go again."""
    return PaletteEdit(dict.fromkeys(ids), {i: world.palette[i] for i in ids})


def remove_colour(world: World, key: int | str, replacement: int | str | None = None) -> EditGroup:
    """Take an entry of the world's own out of its palette. Where voxels still hold it, `replacement`
    (an id or a name) takes their place first; without one that is a ValueError, and nothing changes."""
    palette = world.palette
    old = palette[key]
    new_id = None if replacement is None else palette.resolve(replacement)
    if new_id == old.id:
        raise ValueError(f"{old.name!r} cannot replace itself")
    if palette.is_builtin(old.id):
        raise ValueError(f"the built-in block {old.name!r} stays in every palette")
    used = palette_effects.chunks_using(world, {old.id})
    if used and new_id is None:
        raise ValueError(f"{old.name!r} is used in {len(used)} chunks: say which colour replaces it")
    group = EditGroup()
    for key in sorted(used):
        group.add(_replace_in_chunk(world, key, old.id, new_id))
    palette.remove(old.id)
    group.add(PaletteEdit({old.id: old}, {old.id: None}))
    return group


def _replace_in_chunk(world: World, key, old_id: int, new_id: int) -> Edit:
    lo = tuple(k * CHUNK_SIZE for k in key)
    hi = tuple(a + CHUNK_SIZE for a in lo)
    world.columns.prepare_edit(lo, hi)  # a generated world's stored edit may wait for its column to be made
    old = world.get_region(lo, hi)
    return commit(world, lo, old, np.where(old == old_id, np.uint8(new_id), old))
