"""The one path every edit takes, and the undoable record it leaves.

`commit` writes a box of new blocks, which relights the reachable window,
bumps chunk versions and emits `world.events.changed` (the mesh
scheduler follows it). It returns an `Edit` that keeps only the changed cells with
their old and new blocks, so undo and redo go through the same path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from voxedit.world import ChunkKey, World


@dataclass
class Edit:
    """The changed cells of one box: flat indices into it, old and new blocks."""

    lo: tuple[int, int, int]
    shape: tuple[int, int, int]
    cells: np.ndarray
    old: np.ndarray
    new: np.ndarray
    chunks: set[ChunkKey] = field(default_factory=set)

    @property
    def changed(self) -> int:
        return len(self.cells)

    @property
    def nbytes(self) -> int:
        """Memory the record holds: what the undo history's budget counts."""
        return self.cells.nbytes + self.old.nbytes + self.new.nbytes

    def undo(self, world: World) -> set[ChunkKey]:
        """Put the old blocks back; returns (and remembers) the chunks to remesh."""
        return self._write(world, self.old)

    def redo(self, world: World) -> set[ChunkKey]:
        return self._write(world, self.new)

    def _write(self, world: World, values: np.ndarray) -> set[ChunkKey]:
        if not self.changed:
            return set()
        hi = tuple(a + s for a, s in zip(self.lo, self.shape))
        box = world.get_region(self.lo, hi)
        box.reshape(-1)[self.cells] = values
        self.chunks = world.set_region(self.lo, box)
        return self.chunks


class Undoable(Protocol):
    """What the history keeps: an Edit, an EditGroup, a palette edit."""

    changed: int
    nbytes: int
    chunks: set[ChunkKey]

    def undo(self, world: World) -> set[ChunkKey]: ...
    def redo(self, world: World) -> set[ChunkKey]: ...


@dataclass
class EditGroup:
    """Several edits that undo and redo as one (a brush stroke, a mirrored dab, a colour and its voxels)."""

    edits: list[Undoable] = field(default_factory=list)

    def add(self, edit: Undoable) -> None:
        if edit.changed:
            self.edits.append(edit)

    @property
    def changed(self) -> int:
        return sum(e.changed for e in self.edits)

    @property
    def nbytes(self) -> int:
        return sum(e.nbytes for e in self.edits)

    @property
    def chunks(self) -> set[ChunkKey]:
        return set().union(*(e.chunks for e in self.edits))

    def undo(self, world: World) -> set[ChunkKey]:
        return set().union(*(e.undo(world) for e in reversed(self.edits)))

    def redo(self, world: World) -> set[ChunkKey]:
        return set().union(*(e.redo(world) for e in self.edits))


def commit(world: World, lo, old: np.ndarray, new: np.ndarray) -> Edit:
    """Write `new` at `lo` where it differs from `old` (what the box held) and record it.

    The smallest box around the changed cells is written (outside them it
    holds what was there) and recorded, so the edit, its undo and its redo
    write and relight the same box."""
    lo = tuple(int(v) for v in lo)
    coords = np.nonzero(old != new)
    if len(coords[0]) == 0:
        return Edit(lo, old.shape, np.zeros(0, np.intp), old.reshape(-1)[:0], new.reshape(-1)[:0])
    box_lo = [int(c.min()) for c in coords]
    inner = tuple(slice(a, int(c.max()) + 1) for a, c in zip(box_lo, coords))
    shape = tuple(s.stop - s.start for s in inner)
    changed = np.ravel_multi_index(tuple(c - a for c, a in zip(coords, box_lo)), shape)  # in order, as coords
    corner = tuple(lo[i] + box_lo[i] for i in range(3))
    edit = Edit(corner, shape, changed, old[coords], new[coords])
    edit.chunks = world.set_region(corner, np.ascontiguousarray(new[inner]))
    return edit
