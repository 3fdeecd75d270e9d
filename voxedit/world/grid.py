"""What a world holds in memory: its chunks, which of them may be dropped again, and its sky heights.

`ChunkGrid` keeps the chunks by key, their layers in two pools (one for
blocks, one for light), and copies boxes of cells in and out of them
(`gather`, `scatter`). A chunk it lacks it asks of the world's chunk
source (`voxedit.world.sources`), which reads it from a file or has none.
It writes cells as they are given: no relight, no versions, no events;
that is the World's work.

`ChunkCache` keeps the order in which chunks were last used and drops the
oldest when their cell data grows past a budget, but only chunks the
source reads back exactly as they are; a chunk read again takes up the
version it had, so a mesh made before it left is never taken for current.

`Heightmap` holds, per column of cells, one above its highest opaque cell:
where the sun's light stops falling straight down.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Collection, Iterable

import numpy as np

from voxedit.world.chunk import (
    CHUNK_CELLS,
    CHUNK_SIZE,
    CHUNKS_HIGH,
    DARK,
    SKY_LIGHT,
    WORLD_HEIGHT,
    Chunk,
    ChunkPool,
    chunk_range,
    uniform_array,
)

ChunkKey = tuple[int, int, int]
Column = tuple[int, int]


class ChunkGrid:
    """The chunks of a world in memory, by key; a chunk it lacks is read from `source` on first use."""

    def __init__(self, source) -> None:
        #: where a chunk missing here may be read from (a `ChunkSource`)
        self.source = source
        self._stored = source.keys  # the source keeps this collection up to date in place
        self.chunks: dict[ChunkKey, Chunk] = {}
        self.block_pool = ChunkPool()
        self.light_pool = ChunkPool()
        self.cache = ChunkCache(self)

    def get(self, key: ChunkKey) -> Chunk | None:
        """The chunk at `key`, read from the source if it holds it; None where it is untouched air."""
        chunk = self.chunks.get(key)
        if chunk is None and key in self._stored:
            chunk = self._read(key)
        return chunk

    def for_write(self, key: ChunkKey) -> Chunk:
        """The chunk at `key`, made (air under open sky) where there is none."""
        chunk = self.get(key)
        if chunk is None:
            chunk = self.chunks[key] = Chunk(self.block_pool, self.light_pool)
            self.cache.arrived(key, chunk)
        return chunk

    def load(self, key: ChunkKey, blocks: np.ndarray | int, light: np.ndarray | int) -> Chunk:
        """Put a stored chunk in place as it was saved (each layer a 32³ array or one value): no relight, no
        change events (a lazily read world works out its column's sky heights when an edit first reaches it)."""
        chunk = self.chunks.get(key)
        if chunk is None:
            chunk = self.chunks[key] = Chunk(self.block_pool, self.light_pool)
        for layer, value in ((chunk.blocks, blocks), (chunk.light, light)):
            if isinstance(value, np.ndarray):
                layer.writable()[:] = value
                layer.compact()
            else:
                layer.value = int(value)
        return chunk

    def pop(self, key: ChunkKey) -> Chunk | None:
        """Forget the chunk at `key` and give its pool slots back; returns it (None: there was none)."""
        chunk = self.chunks.pop(key, None)
        if chunk is not None:
            chunk.release()
        return chunk

    def keys(self) -> list[ChunkKey]:
        """Keys of every stored chunk: the ones in memory and the ones the source holds."""
        stored = self._stored
        return list(self.chunks.keys() | stored) if stored else list(self.chunks)

    def column_keys(self, cx: int, cz: int) -> list[ChunkKey]:
        """Keys of the stored chunks (in memory or in the source) of column (cx, cz), bottom first."""
        stored = self._stored
        keys = ((cx, cy, cz) for cy in range(CHUNKS_HIGH))
        return [k for k in keys if k in self.chunks or k in stored]

    def version(self, key: ChunkKey) -> int:
        """How many times the chunk's mesh went out of date; 0 for an untouched one."""
        chunk = self.chunks.get(key)
        return self.cache.version(key) if chunk is None else chunk.version

    def view(self, key: ChunkKey, layer: str) -> np.ndarray:
        """The 32³ cells of a chunk's layer ("blocks" or "light"), for reading only; outside the world they
        read as air, dark below and open sky above."""
        cy = key[1]
        if cy < 0:
            return uniform_array(0 if layer == "blocks" else DARK)
        if cy * CHUNK_SIZE >= WORLD_HEIGHT:
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        chunk = self.chunks.get(key)
        if chunk is None and (key not in self._stored or (chunk := self._read(key)) is None):
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        return getattr(chunk, layer).view()

    def gather(self, lo, hi, layer: str) -> np.ndarray:
        """Copy a layer of the box [lo, hi) out of the chunks; y may leave the world (see `view`)."""
        out = np.empty(tuple(b - a for a, b in zip(lo, hi)), np.uint8)
        for key, src, dst in pieces(lo, hi):
            out[dst] = self.view(key, layer)[src]
        return out

    def scatter(self, lo, values: np.ndarray, layer: str) -> None:
        """Write a layer of the box at `lo` into the chunks (inside the world only)."""
        hi = tuple(a + s for a, s in zip(lo, values.shape))
        for key, src, dst in pieces(lo, hi):
            if 0 <= key[1] * CHUNK_SIZE < WORLD_HEIGHT:
                stored = getattr(self.for_write(key), layer)
                stored.writable()[src] = values[dst]
                stored.compact()

    def _read(self, key: ChunkKey) -> Chunk | None:
        """Read a chunk the source holds into memory (None: damaged, and skipped)."""
        layers = self.source.read(key)
        if layers is None:
            return None
        chunk = self.load(key, *layers)
        self.cache.arrived(key, chunk)
        return chunk


class ChunkCache:
    """Which chunks of a grid may leave memory again, least recently used first.

    Only chunks of a source that reads them back are followed (a world file's:
    `source.evictable`); the rest stay until the world lets them go itself.
    """

    def __init__(self, grid: ChunkGrid) -> None:
        self._grid = grid
        self._follows = grid.source.evictable
        self._recent: OrderedDict[ChunkKey, None] = OrderedDict()  # chunks that may be evicted, oldest first
        self._versions: dict[ChunkKey, int] = {}  # of evicted chunks, so one read again never reuses an old version

    def arrived(self, key: ChunkKey, chunk: Chunk) -> None:
        """A chunk came into memory (read or made): it takes up the version it had, and is the newest."""
        chunk.version = self._versions.pop(key, 0)
        if self._follows:
            self._recent[key] = None

    def version(self, key: ChunkKey) -> int:
        """The version of a chunk not in memory: the one it left with (0: it never was)."""
        return self._versions.get(key, 0)

    def touch(self, keys: Iterable[ChunkKey]) -> None:
        """Mark chunks in memory as just used: they are the last to be evicted."""
        recent = self._recent
        for key in keys:
            if key in recent:
                recent.move_to_end(key)

    def evict(self, budget: int, keep: Collection[ChunkKey] = ()) -> list[ChunkKey]:
        """Drop chunks from memory, least recently used first, until their cell data is at most `budget`
        bytes; returns their keys. Only chunks that read back as they are go (`source.drop` says which),
        and none in `keep` (the unsaved ones)."""
        grid = self._grid
        if self._cell_bytes() <= budget:
            return []
        evicted = []
        for key in list(self._recent):
            if self._cell_bytes() <= budget:
                break
            chunk = grid.chunks.get(key)
            if chunk is None:
                del self._recent[key]
            elif key not in keep and grid.source.drop(key, chunk):
                del self._recent[key]
                grid.pop(key)
                self._versions[key] = chunk.version
                evicted.append(key)
        return evicted

    def memory_stats(self) -> dict[str, int]:
        """Chunks in memory, how many of their layers hold arrays, bytes of cell data, and chunks the source
        holds (read in or not)."""
        grid = self._grid
        layers = grid.block_pool.slots_in_use + grid.light_pool.slots_in_use  # one slot per array layer
        return {
            "chunks": len(grid.chunks),
            "array_layers": layers,
            "bytes": layers * CHUNK_CELLS,
            "stored": len(grid.source.keys),
        }

    def _cell_bytes(self) -> int:
        grid = self._grid
        return (grid.block_pool.slots_in_use + grid.light_pool.slots_in_use) * CHUNK_CELLS


class Heightmap:
    """Per column of cells (x, z): one above its highest opaque cell, 0 where it has none."""

    def __init__(self) -> None:
        self._columns: dict[Column, np.ndarray] = {}  # chunk column -> 32 x 32 int16

    def read(self, lo_xz: tuple[int, int], hi_xz: tuple[int, int]) -> np.ndarray:
        """The heights of the cells [lo, hi) in x and z, as int16."""
        (x0, z0), (x1, z1) = lo_xz, hi_xz
        out = np.zeros((x1 - x0, z1 - z0), np.int16)
        for key, src, dst in pieces((x0, 0, z0), (x1, 1, z1)):
            column = self._columns.get((key[0], key[2]))
            if column is not None:
                out[dst[0], dst[2]] = column[src[0], src[2]]
        return out

    def write(self, lo_xz: tuple[int, int], values: np.ndarray) -> None:
        """Set the heights of the cells from `lo_xz` on, as many as `values` (x by z) holds."""
        x0, z0 = lo_xz
        hi = (x0 + values.shape[0], 1, z0 + values.shape[1])
        for key, src, dst in pieces((x0, 0, z0), hi):
            column = self._columns.setdefault((key[0], key[2]), np.zeros((CHUNK_SIZE,) * 2, np.int16))
            column[src[0], src[2]] = values[dst[0], dst[2]]

    def forget(self, column: Column) -> None:
        """Drop a chunk column's heights (its cells are gone from memory)."""
        self._columns.pop(column, None)


def pieces(lo, hi):
    """(chunk key, slice inside the chunk, slice inside the box) for each chunk the box overlaps."""
    rx, ry, rz = chunk_range(lo, hi)
    for cx in rx:
        for cy in ry:
            for cz in rz:
                key = (cx, cy, cz)
                src, dst = [], []
                for axis, c in enumerate(key):
                    start = max(lo[axis], c * CHUNK_SIZE)
                    stop = min(hi[axis], (c + 1) * CHUNK_SIZE)
                    src.append(slice(start - c * CHUNK_SIZE, stop - c * CHUNK_SIZE))
                    dst.append(slice(start - lo[axis], stop - lo[axis]))
                yield key, tuple(src), tuple(dst)
