"""Where a world's chunks come from when it lacks them: nowhere (a world made in memory), or a world file.

The World asks one `ChunkSource` before it reads a box (`ensure`), before
it edits one (`prepare_edit`) and before a palette change relights
(`prepare_relight`); its grid asks it for a stored chunk it lacks (`read`),
its cache whether a chunk may leave memory (`drop`), and the palette
searches which stored chunks not read in hold an id (`holding`). Each
source answers for itself, so the World never asks which kind it has.

`NoChunks` holds nothing: every chunk a world never wrote is air under
open sky. `FileChunks` reads a world file's chunks the first time anything
needs them, so every read sees them as if they were loaded (blocks and
light as saved); sky heights, which a file does not keep, it works out per
column the first time an edit reaches it. A generated world's sources are
in `voxedit.world.columns`.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Iterator
from typing import Protocol

import numpy as np

from voxedit.blocks import PaletteChange
from voxedit.world import lighting, palette_effects
from voxedit.world.chunk import CHUNK_SIZE, SKY_LIGHT, Chunk, columns_in

ChunkKey = tuple[int, int, int]
Column = tuple[int, int]
Layers = tuple[np.ndarray | int, np.ndarray | int]

_COLUMN_NEIGHBOURS = [(dx, dz) for dx in (-1, 0, 1) for dz in (-1, 0, 1)]  # light reaches no further (REACH < 32)


class ChunkFile(Protocol):
    """The stored chunks of a world file (`voxedit.storage.StoredChunks`), as the world reads them.

    `keys` is the set of stored keys; the store keeps it up to date (a chunk
    found damaged and skipped leaves it) and the world only reads it. Reads
    happen on the thread that owns the world (the main thread: mesh
    snapshots are taken there).
    """

    keys: set

    def read(self, key: ChunkKey) -> Layers | None:
        """(blocks, light) of a stored chunk, each a 32³ array or one value; None when it is damaged and
        skipped (it then leaves `keys`)."""

    def block_layers(self, keys: Iterable[ChunkKey]) -> Iterator[tuple[ChunkKey, np.ndarray | int]]:
        """(key, blocks) of each stored chunk among `keys`, its light not read (a scan for the chunks holding
        an id); a chunk damaged and skipped is left out (and leaves `keys`)."""


class ChunkSource(Protocol):
    """What a world asks for the chunks and columns it lacks. The bodies here are what a source that holds
    nothing answers; a source overrides what it does hold."""

    #: keys of the chunks it can `read` as they were stored (a file's); empty for sources that make their own
    keys: Collection[ChunkKey] = frozenset()
    #: whether chunks it gave may leave memory and be read again (the cache follows only those)
    evictable: bool = False

    def read(self, key: ChunkKey) -> Layers | None:
        """(blocks, light) of a chunk of `keys`; None when it is damaged and skipped."""
        return None

    def ensure(self, lo, hi) -> None:
        """Bring in what a read of the box [lo, hi) needs (a generated world's missing columns)."""

    def prepare_edit(self, lo, hi) -> None:
        """Bring in everything an edit of the box [lo, hi) and its relight will read or write, before the
        edit writes anything (so a damaged chunk fails the edit cleanly)."""

    def prepare_relight(self, change: PaletteChange) -> None:
        """Bring in what the relight after a palette `change` reads: stored chunks lit under the old
        palette whose light it may change."""

    def holding(self, wanted: np.ndarray) -> Iterator[ChunkKey]:
        """Keys of the stored chunks not in memory whose blocks hold an id where `wanted` (by id) is True,
        read one at a time and not kept."""
        return iter(())

    def drop(self, key: ChunkKey, chunk: Chunk) -> bool:
        """Whether `chunk` may leave memory: True when a read brings it back exactly as it is."""
        return False


class NoChunks(ChunkSource):
    """A world made in memory: nothing is stored anywhere else, and a chunk never written is open air."""


class FileChunks(ChunkSource):
    """A world file's chunks, read the first time anything needs them (a lazily opened world).

    A clean chunk may be dropped from memory again (it is read back as
    saved); so may air under open sky, which is what a plain world has
    where nothing is stored.
    """

    evictable = True

    def __init__(self, world, store: ChunkFile) -> None:
        self._world = world
        self._store = store
        self.keys = store.keys  # the store's own set: it keeps it up to date
        self._ready: set[Column] = set()  # columns whose stored chunks are in and whose sky heights are known
        self._known_heights: set[Column] = set()

    def read(self, key: ChunkKey) -> Layers | None:
        return self._store.read(key)

    def prepare_edit(self, lo, hi) -> None:
        """Read in the stored chunks of every column the edit's relight reaches and work out their sky
        heights: the relight reads them."""
        reach = lighting.REACH
        for column in columns_in((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach)):
            self._prepare_column(column)

    def prepare_relight(self, change: PaletteChange) -> None:
        """Chunks still in the file were lit under the old palette: read in the columns of the ones that hold
        an id whose light changes, and their neighbours (light's reach), with their sky heights as they
        were before `change`, so that the relight that follows covers them too."""
        if not change.relight:
            return
        opaque = self._world.palette.opaque.copy()
        for block_id, before in change.before.items():
            if before is not None:
                opaque[block_id] = before.opaque
        for cx, cz in {(k[0], k[2]) for k in palette_effects.chunks_using(self._world, change.relight)}:
            for dx, dz in _COLUMN_NEIGHBOURS:
                self._prepare_column((cx + dx, cz + dz), opaque)

    def holding(self, wanted: np.ndarray) -> Iterator[ChunkKey]:
        chunks = self._world.grid.chunks
        unread = [k for k in self.keys if k not in chunks]
        for key, layer in self._store.block_layers(unread):  # blocks only, in one pass over the file
            if wanted[layer].any():
                yield key

    def drop(self, key: ChunkKey, chunk: Chunk) -> bool:
        if key not in self.keys and not _is_open_air(chunk):
            return False
        self._ready.discard((key[0], key[2]))  # an edit reaching its column reads it in again
        return True

    def _prepare_column(self, column: Column, opaque: np.ndarray | None = None) -> None:
        """Read in a column's stored chunks and work out its sky heights (by `opaque`, by default the
        palette's), once."""
        if column in self._ready:
            return
        grid = self._world.grid
        for key in grid.column_keys(*column):
            grid.get(key)
        if column not in self._known_heights:
            tops = lighting.column_heights(self._world, *column, opaque)
            if tops.any():
                self._world.heights.write((column[0] * CHUNK_SIZE, column[1] * CHUNK_SIZE), tops)
            self._known_heights.add(column)
        self._ready.add(column)


def _is_open_air(chunk: Chunk) -> bool:
    """Air under open sky throughout: what a plain world has where nothing is stored."""
    blocks, light = chunk.blocks, chunk.light
    return blocks.uniform and blocks.value == 0 and light.uniform and light.value == SKY_LIGHT
