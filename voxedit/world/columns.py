"""A generated world's chunk sources: columns made from the terrain generator, with a file's edits laid over.

A chunk column (32 x 256 x 32) of a generated world is made the first time
any of it is needed: `GeneratedColumns.ensure` asks the generator for its
blocks and lights it on this thread. While a column maker is set (a
streamer, which makes them in the background and hands each over with
`light_job` and `put`), reads leave missing columns to it and only an edit
makes its columns at once, so that a column arriving later cannot
overwrite the edit.

A column arrives where the world had air, so lighting it incrementally
makes its light and its neighbours' exactly what a full relight would:
the world comes out the same whichever order its columns arrive in.

`EditedColumns` is a generated world opened from a file: the file holds
the chunks that were edited, and each is laid over its column's generated
blocks when the column is made (its light follows from the blocks).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Protocol

import numpy as np

from voxedit.world import lighting
from voxedit.world.chunk import CHUNK_SHAPE, CHUNK_SIZE, CHUNKS_HIGH, column_box, columns_in
from voxedit.world.sources import ChunkFile, ChunkSource

ChunkKey = tuple[int, int, int]
Column = tuple[int, int]


class ColumnMaker(Protocol):
    """Takes over making the columns of a generated world (a streamer, in the background)."""

    def make_now(self, cx: int, cz: int) -> None:
        """Make column (cx, cz) on this thread: an edit is about to land in it."""


class GeneratedColumns(ChunkSource):
    """The columns of a generated world: made from `generator` on first use, or brought in by `maker`."""

    def __init__(self, world, generator) -> None:
        self._world = world
        #: makes the blocks of a chunk column (`column(cx, cz)`, 32 x 256 x 32)
        self.generator = generator
        #: who makes missing columns; None: they are made here, on first use
        self.maker: ColumnMaker | None = None
        self._made: set[Column] = set()

    # ------------------------------------------------------------ the source
    def ensure(self, lo, hi) -> None:
        """Make every missing column the box touches in x and z, unless a maker owns making them (it brings
        them in the background)."""
        if self.maker is None:
            self._make_missing(lo, hi, self._make_here)

    def prepare_edit(self, lo, hi) -> None:
        """Make the columns the edit's relight reads, and the edited ones now even while a maker owns making
        them: a stored edit may wait in one, and a column arriving later must not overwrite the edit."""
        reach = lighting.REACH
        self.ensure((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach))
        if self.maker is not None:
            self._make_missing(lo, hi, self.maker.make_now)

    # --------------------------------------------------------------- status
    def is_generated(self, cx: int, cz: int) -> bool:
        """Whether column (cx, cz) is made and in memory."""
        return (cx, cz) in self._made

    def generated(self) -> list[Column]:
        """The columns made and in memory."""
        return list(self._made)

    # ------------------------------------------------------------- hand-off
    def install(self, cx: int, cz: int, blocks: np.ndarray, light=None) -> set[ChunkKey]:
        """Put a generated column (32 x 256 x 32) in place, with any stored edits laid over it, and light it on
        this thread; a column coming back passes the `light` (a RelightResult) it had. Returns the chunks to
        remesh."""
        self._lay_edits(cx, cz, blocks)
        if light is None:
            light = light_column(self._world, cx, cz, blocks)
        return self.put(cx, cz, blocks, light)

    def light_job(self, cx: int, cz: int, blocks: np.ndarray) -> lighting.RelightJob:
        """Lay stored edits over a new column's blocks and snapshot what lighting it needs;
        `lighting.run_relight(job)` may then run on a worker."""
        self._lay_edits(cx, cz, blocks)
        return lighting.plan_fresh_column(self._world, *column_box(cx, cz), blocks)

    def put(self, cx: int, cz: int, blocks: np.ndarray, light) -> set[ChunkKey]:
        """Write a made column (stored edits already laid over `blocks`) and its light (a RelightResult or
        None); the change is reported as generated: it edits nothing."""
        self._made.add((cx, cz))
        return put_column(self._world, cx, cz, blocks, light)

    def remove(self, cx: int, cz: int) -> np.ndarray:
        """Forget a made column (its blocks can be made again); returns its light, 32 x 256 x 32."""
        world = self._world
        light = world.grid.gather(*column_box(cx, cz), "light")
        for cy in range(CHUNKS_HIGH):
            world.grid.pop((cx, cy, cz))
        world.heights.forget((cx, cz))
        self._made.discard((cx, cz))
        return light

    # ------------------------------------------------------------ stored edits
    def has_edits(self, cx: int, cz: int) -> bool:
        """Whether stored chunks (from a file) wait to be laid over this column when it is made."""
        return False

    def edit(self, key: ChunkKey) -> np.ndarray | None:
        """The stored blocks of a chunk whose column is not made yet (read from the file), or None."""
        return None

    def edit_keys(self) -> list[ChunkKey]:
        """Keys of the stored chunks still waiting for their columns to be made."""
        return []

    def _lay_edits(self, cx: int, cz: int, blocks: np.ndarray) -> None:
        """Lay the stored edits of column (cx, cz) over its generated `blocks` (none here)."""

    # -------------------------------------------------------------- private
    def _make_here(self, cx: int, cz: int) -> None:
        self.install(cx, cz, self.generator.column(cx, cz))

    def _make_missing(self, lo, hi, make: Callable[[int, int], None]) -> None:
        for cx, cz in columns_in(lo, hi):
            if (cx, cz) not in self._made:
                make(cx, cz)


class EditedColumns(GeneratedColumns):
    """A generated world opened from a file: its stored chunks are edits, laid over their columns as they are
    made (read from the file then, not kept)."""

    def __init__(self, world, generator, store: ChunkFile) -> None:
        super().__init__(world, generator)
        self._store = store

    def holding(self, wanted: np.ndarray) -> Iterator[ChunkKey]:
        for key in self.edit_keys():
            layer = self.edit(key)
            if layer is not None and wanted[layer].any():
                yield key

    def has_edits(self, cx: int, cz: int) -> bool:
        keys = self._store.keys
        return any((cx, cy, cz) in keys for cy in range(CHUNKS_HIGH))

    def edit(self, key: ChunkKey) -> np.ndarray | None:
        if (key[0], key[2]) in self._made or key not in self._store.keys:
            return None
        layers = self._store.read(key)
        if layers is None:
            return None
        return np.full(CHUNK_SHAPE, layers[0], np.uint8) if isinstance(layers[0], int) else layers[0]

    def edit_keys(self) -> list[ChunkKey]:
        return [k for k in self._store.keys if (k[0], k[2]) not in self._made]

    def _lay_edits(self, cx: int, cz: int, blocks: np.ndarray) -> None:
        for cy in range(CHUNKS_HIGH):
            stored = self.edit((cx, cy, cz))
            if stored is not None:
                blocks[:, cy * CHUNK_SIZE : (cy + 1) * CHUNK_SIZE, :] = stored


def light_column(world, cx: int, cz: int, blocks: np.ndarray) -> lighting.RelightResult | None:
    """The light of a whole column of blocks (32 x 256 x 32) arriving where `world` has air, made on this
    thread (a worker runs the job of `lighting.plan_fresh_column` instead); None where it lights nothing."""
    return lighting.run_relight(lighting.plan_fresh_column(world, *column_box(cx, cz), blocks))


def put_column(world, cx: int, cz: int, blocks: np.ndarray, light) -> set[ChunkKey]:
    """Write a whole column of blocks (32 x 256 x 32) where `world` had air, and its light (a RelightResult,
    as `light_column` or a worker made it, or None where it lit nothing); the change is reported as
    generated: it edits nothing, and can be made again. Returns the chunks to remesh."""
    lo, hi = column_box(cx, cz)
    world.grid.scatter(lo, blocks, "blocks")
    lighting.update_heights(world, lo, hi, np.zeros_like(blocks), blocks)
    if light is not None:
        world.grid.scatter(light.lo, light.light, "light")
    return world.mark_changed(lo, hi, None if light is None else (light.lo, light.hi), set(), generated=True)
