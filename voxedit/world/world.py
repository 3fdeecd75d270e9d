"""The World: an unbounded grid of chunks with blocks, light and a sky heightmap.

Every write goes through `set_region`, which stores the blocks, updates the
heightmap, relights only the window the change can reach (see
`voxedit.world.lighting`), bumps the version of every chunk whose mesh is now
out of date and tells the listeners which ones they are.

A world opened from a file is lazy: it has a chunk `source` (the file, see
`voxedit.storage`) holding the keys of the stored chunks, and reads a chunk
from it the first time anything needs it, so every read sees stored chunks
as if they were loaded (their blocks and their light as saved). Sky heights,
which a file does not keep, are worked out per column from its chunks the
first time an edit reaches it. Clean chunks can be dropped from memory again
(`evict`) and are read again when needed. A generated world's stored chunks
are edits laid over its columns, read when a column is made.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Collection, Iterable, Iterator
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from voxedit.blocks import MAX_BLOCKS, Palette, PaletteChange
from voxedit.kernels.gather import gather_padded, slots_holding
from voxedit.kernels.meshing import padded_shape
from voxedit.meshing import mesh_snapshot, method_code, validate_voxels
from voxedit.world import lighting, palette_effects
from voxedit.world.chunk import (
    CHUNK_CELLS,
    CHUNK_SHAPE,
    CHUNK_SIZE,
    CHUNKS_HIGH,
    DARK,
    SKY_LIGHT,
    WORLD_HEIGHT,
    Chunk,
    ChunkPool,
    chunk_keys_in,
    chunk_of,
    chunk_range,
    column_box,
    columns_in,
    uniform_array,
)

ChunkKey = tuple[int, int, int]
Column = tuple[int, int]


@dataclass(frozen=True)
class WorldChange:
    """What one write did, as the world's listeners hear it.

    `remesh`: chunks whose meshes are out of date (the ones written and the
    neighbours whose border faces, AO or light changed). `written`: chunks
    whose stored blocks or light changed. `edited`: chunks whose blocks an
    edit changed. A generated column arriving (`generated`) writes chunks but
    edits none: it can be made again from the seed. `palette`: ids whose
    palette entries changed (or were added); the renderer's palette buffer
    shows a colour at once, and only an opacity, emission or blended-pass
    change brings `remesh` and `written` chunks with it.
    """

    remesh: frozenset
    written: frozenset
    edited: frozenset
    generated: bool = False
    palette: frozenset = frozenset()


ChangeListener = Callable[[WorldChange], None]


class ColumnMaker(Protocol):
    """Takes over making the columns of a generated world (a streamer, in the background)."""

    def make_now(self, cx: int, cz: int) -> None:
        """Make column (cx, cz) on this thread: an edit is about to land in it."""


class ChunkSource(Protocol):
    """The stored chunks of a lazily opened world (a world file), read on first use.

    `keys` is the set of stored keys; the source keeps it up to date (a
    chunk found damaged and skipped leaves it) and the world only reads it.
    Reads happen on the thread that owns the world (the main thread: mesh
    snapshots are taken there).
    """

    keys: set

    def read(self, key: ChunkKey) -> tuple[np.ndarray | int, np.ndarray | int] | None:
        """(blocks, light) of a stored chunk, each a 32³ array or one value; None when it is damaged and
        skipped (it then leaves `keys`)."""

    def block_layers(self, keys: Iterable[ChunkKey]) -> Iterator[tuple[ChunkKey, np.ndarray | int]]:
        """(key, blocks) of each stored chunk among `keys`, its light not read (a scan for the chunks holding
        an id); a chunk damaged and skipped is left out (and leaves `keys`)."""


_COLUMN_NEIGHBOURS = [(dx, dz) for dx in (-1, 0, 1) for dz in (-1, 0, 1)]  # light reaches no further (REACH < 32)
_NEIGHBOUR_OFFSETS = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]


class World:
    """All voxels of a world: 256 high (y in [0, 256)), unbounded in x and z.

    A chunk that was never written is air under open sky and is not stored.
    With a generator, a chunk column is made the first time any of it is
    needed; while a `column_maker` is set (a streamer), reads leave missing
    columns to it and only edits make theirs at once.
    """

    height = WORLD_HEIGHT

    def __init__(self, generator=None, palette: Palette | None = None, source: ChunkSource | None = None) -> None:
        #: makes the blocks of a chunk column the first time it is needed (None: an empty world)
        self.generator = generator
        self._palette = Palette() if palette is None else palette
        self._palette.add_listener(self._on_palette_changed)
        #: where stored chunks are read from on first use (a world file), or None
        self.source = source
        # a plain world's stored chunks are read as they are; a generated world's are overrides of its columns
        self._lazy = source is not None and generator is None
        self._stored = source.keys if self._lazy else frozenset()
        self._recent: OrderedDict[ChunkKey, None] = OrderedDict()  # chunks that may be evicted, oldest first
        self._evicted_versions: dict[ChunkKey, int] = {}  # so a chunk read again never reuses an old version
        self._ready: set[Column] = set()  # columns whose stored chunks are in and whose sky heights are known
        self._known_heights: set[Column] = set()
        #: who makes missing columns; None: this world makes them itself, on first use
        self.column_maker: ColumnMaker | None = None
        self._generated: set[Column] = set()
        #: stored blocks of chunks of columns not made yet (read from a file), laid over them when made
        self._overrides: dict[Column, dict[int, np.ndarray]] = {}
        self._chunks: dict[ChunkKey, Chunk] = {}
        self._block_pool = ChunkPool()
        self._light_pool = ChunkPool()
        self._heights: dict[Column, np.ndarray] = {}
        self._listeners: list[ChangeListener] = []
        #: chunks found damaged while reading this world from its file, and read as missing instead
        self.damaged_chunks: list[ChunkKey] = []

    # ---------------------------------------------------------------- palette
    @property
    def palette(self) -> Palette:
        """The world's own blocks and colours by id: what its voxels mean."""
        return self._palette

    def _on_palette_changed(self, change: PaletteChange) -> None:
        """Relight where opacity or emission changed, and tell the listeners; a colour needs no remesh."""
        if self._lazy and change.relight:
            self._read_holders(change)
        remesh, written = palette_effects.apply(self, change)
        for key in remesh:
            self._chunk_for_write(key).version += 1
        event = WorldChange(frozenset(remesh), frozenset(written), frozenset(), palette=change.ids)
        for listener in list(self._listeners):
            listener(event)

    def _read_holders(self, change: PaletteChange) -> None:
        """Chunks still in the file were lit under the old palette: read in the columns of the ones that hold
        an id whose light changes, and their neighbours (light's reach), with their sky heights as they
        were before `change`, so that the relight that follows covers them too."""
        opaque = self._palette.opaque.copy()
        for block_id, before in change.before.items():
            if before is not None:
                opaque[block_id] = before.opaque
        for cx, cz in {(k[0], k[2]) for k in self.chunks_using(change.relight)}:
            for dx, dz in _COLUMN_NEIGHBOURS:
                self._prepare_column((cx + dx, cz + dz), opaque)

    def chunks_holding(self, ids) -> set[ChunkKey]:
        """Keys of the stored chunks whose blocks hold any of `ids` (one vectorised pass over the pool)."""
        wanted = {int(i) for i in ids}
        found, keys, slots = set(), [], []
        for key, chunk in self._chunks.items():
            layer = chunk.blocks
            if layer.slot < 0:
                if layer.value in wanted:
                    found.add(key)
            else:
                keys.append(key)
                slots.append(layer.slot)
        if slots and wanted:
            ids = np.array(sorted(wanted), np.uint8)
            hits = slots_holding(self._block_pool.data, np.array(slots, np.int64), ids)
            found.update(k for k, hit in zip(keys, hits) if hit)
        return found

    def chunks_using(self, ids) -> set[ChunkKey]:
        """Keys of every stored chunk whose blocks hold any of `ids`: the ones in memory (`chunks_holding`)
        and the ones still in the file (a lazily opened world's unread chunks, a generated world's edits
        of columns not made yet), read one at a time and not kept."""
        found = self.chunks_holding(ids)
        wanted = np.zeros(MAX_BLOCKS, bool)
        wanted[[int(i) for i in ids]] = True
        if self._lazy:
            unread = [k for k in self._stored if k not in self._chunks]
            layers = self.source.block_layers(unread)  # blocks only, in one pass over the file
        else:
            layers = ((key, self.stored_override(key)) for key in self.override_keys())
        for key, layer in layers:
            if layer is not None and wanted[layer].any():
                found.add(key)
        return found

    # ----------------------------------------------------------------- chunks
    def chunk(self, key: ChunkKey) -> Chunk | None:
        """The stored chunk at `key` (read from the source on first use), or None where it is untouched air."""
        return self._get(key)

    def loaded_chunk(self, key: ChunkKey) -> Chunk | None:
        """The chunk at `key` if it is in memory; never reads the source."""
        return self._chunks.get(key)

    def chunk_keys(self) -> list[ChunkKey]:
        """Keys of every stored chunk: the ones in memory and the ones the source holds."""
        if not self._stored:
            return list(self._chunks)
        return list(self._chunks.keys() | self._stored)

    def column_keys(self, cx: int, cz: int) -> list[ChunkKey]:
        """Keys of the stored chunks (in memory or in the source) of column (cx, cz), bottom first."""
        keys = ((cx, cy, cz) for cy in range(CHUNKS_HIGH))
        return [k for k in keys if k in self._chunks or k in self._stored]

    def chunk_version(self, key: ChunkKey) -> int:
        """How many times the chunk's mesh went out of date; 0 for an untouched one."""
        chunk = self._chunks.get(key)
        return self._evicted_versions.get(key, 0) if chunk is None else chunk.version

    def _get(self, key: ChunkKey) -> Chunk | None:
        chunk = self._chunks.get(key)
        if chunk is None and key in self._stored:
            chunk = self._read_stored(key)
        return chunk

    def _chunk_for_write(self, key: ChunkKey) -> Chunk:
        chunk = self._get(key)
        if chunk is None:
            chunk = self._chunks[key] = Chunk(self._block_pool, self._light_pool)
            chunk.version = self._evicted_versions.pop(key, 0)
            if self._lazy:
                self._recent[key] = None
        return chunk

    def _read_stored(self, key: ChunkKey) -> Chunk | None:
        """Read a stored chunk from the source into memory (None: damaged, and skipped)."""
        layers = self.source.read(key)
        if layers is None:
            return None
        self.load_chunk(key, *layers)
        chunk = self._chunks[key]
        chunk.version = self._evicted_versions.pop(key, 0)
        self._recent[key] = None
        return chunk

    def _layer_view(self, key: ChunkKey, layer: str) -> np.ndarray:
        """The 32³ cells of a chunk's layer, with the virtual ones outside the world."""
        cy = key[1]
        if cy < 0:
            return uniform_array(0 if layer == "blocks" else DARK)
        if cy * CHUNK_SIZE >= WORLD_HEIGHT:
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        chunk = self._chunks.get(key)
        if chunk is None and (key not in self._stored or (chunk := self._read_stored(key)) is None):
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        return getattr(chunk, layer).view()

    # -------------------------------------------------------------- listeners
    def add_listener(self, listener: ChangeListener) -> None:
        """Call `listener(change)` with a WorldChange after each write."""
        self._listeners.append(listener)

    def remove_listener(self, listener: ChangeListener) -> None:
        self._listeners.remove(listener)

    # ----------------------------------------------------------------- voxels
    def get_voxel(self, x: int, y: int, z: int) -> int:
        """The block id at (x, y, z); ValueError for y outside [0, 256), TypeError for a coordinate that is
        not an integer (see `_coordinates`)."""
        if type(x) is not int or type(y) is not int or type(z) is not int:
            x, y, z = _coordinates(x, y, z)
        _check_y(y, y + 1)
        self.ensure_columns((x, 0, z), (x + 1, 1, z + 1))
        key = chunk_of(x, y, z)
        return int(self._layer_view(key, "blocks")[x % CHUNK_SIZE, y % CHUNK_SIZE, z % CHUNK_SIZE])

    def set_voxel(self, x: int, y: int, z: int, block: int | str) -> set[ChunkKey]:
        """Put `block` (an id or a name of the world's palette) at (x, y, z); returns the chunks to remesh."""
        if type(x) is not int or type(y) is not int or type(z) is not int:
            x, y, z = _coordinates(x, y, z)
        block_id = self._palette.resolve(block)
        return self.set_region((x, y, z), np.full((1, 1, 1), block_id, np.uint8))

    def get_region(self, lo: Iterable[int], hi: Iterable[int]) -> np.ndarray:
        """The blocks of the box [lo, hi) as a new uint8 array indexed [x, y, z]."""
        lo, hi = _box(lo, hi)
        _check_y(lo[1], hi[1])
        self.ensure_columns(lo, hi)
        return self.gather(lo, hi, "blocks")

    def set_region(self, lo: Iterable[int], blocks: np.ndarray) -> set[ChunkKey]:
        """Write a box of blocks with its low corner at `lo`; relight and report.

        Returns the keys of every chunk whose mesh must be rebuilt: the ones
        written and the neighbours whose border faces, AO or light changed.
        Nothing changes when the box leaves the world or holds ids its palette does not.
        """
        lo = _corner("lo", lo)
        blocks = validate_voxels(blocks, max_side=1 << 20, palette=self._palette)
        lo, hi = _box(lo, tuple(a + s for a, s in zip(lo, blocks.shape)))
        _check_y(lo[1], hi[1])
        if blocks.size == 0:
            return set()
        reach = lighting.REACH
        self.ensure_columns((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach))
        if self._lazy:
            self._prepare_columns((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach))
        # an edit lands on made terrain even while the maker is still on its way to these columns,
        # so a column arriving later cannot overwrite it
        self.make_columns(lo, hi)
        old = self.gather(lo, hi, "blocks")
        self.scatter(lo, blocks, "blocks")
        light_box = lighting.relight_after_edit(self, lo, hi, old, blocks)
        edited = chunk_keys_in(lo, hi)
        return self._changed(lo, hi, light_box, edited)

    def _changed(self, lo, hi, light_box, edited: set, generated: bool = False) -> set[ChunkKey]:
        """Bump every chunk whose cells or one-cell border changed, tell the listeners, return those keys."""
        boxes = [(lo, hi)] + ([light_box] if light_box is not None else [])
        remesh: set[ChunkKey] = set()
        for a, b in boxes:
            remesh |= chunk_keys_in((a[0] - 1, a[1] - 1, a[2] - 1), (b[0] + 1, b[1] + 1, b[2] + 1))
        for key in remesh:
            self._chunk_for_write(key).version += 1
        written = set().union(*(chunk_keys_in(a, b) for a, b in boxes))
        change = WorldChange(frozenset(remesh), frozenset(written), frozenset(edited), generated)
        for listener in list(self._listeners):
            listener(change)
        return remesh

    # ------------------------------------------------------------------ light
    def sunlight(self, x: int, y: int, z: int) -> int:
        """Sun level 0..15 at (x, y, z)."""
        return self._light_byte(x, y, z) >> 4

    def blocklight(self, x: int, y: int, z: int) -> int:
        """Block (torch) light level 0..15 at (x, y, z)."""
        return self._light_byte(x, y, z) & 15

    def _light_byte(self, x: int, y: int, z: int) -> int:
        if type(x) is not int or type(y) is not int or type(z) is not int:
            x, y, z = _coordinates(x, y, z)
        _check_y(y, y + 1)
        self.ensure_columns((x, 0, z), (x + 1, 1, z + 1))
        key = chunk_of(x, y, z)
        return int(self._layer_view(key, "light")[x % CHUNK_SIZE, y % CHUNK_SIZE, z % CHUNK_SIZE])

    def get_light_region(self, lo: Iterable[int], hi: Iterable[int]) -> tuple[np.ndarray, np.ndarray]:
        """(sun, block light) of the box [lo, hi), each a uint8 array indexed [x, y, z]."""
        lo, hi = _box(lo, hi)
        _check_y(lo[1], hi[1])
        self.ensure_columns(lo, hi)
        light = self.gather(lo, hi, "light")
        return light >> 4, light & 15

    # ---------------------------------------------------------- bulk copying
    def gather(self, lo, hi, layer: str) -> np.ndarray:
        """Copy a layer of the box [lo, hi) out of the chunks; y may leave the
        world, where cells read as air, dark below and open sky above."""
        out = np.empty(tuple(b - a for a, b in zip(lo, hi)), np.uint8)
        for key, src, dst in _pieces(lo, hi):
            out[dst] = self._layer_view(key, layer)[src]
        return out

    def scatter(self, lo, values: np.ndarray, layer: str) -> None:
        """Write a layer of the box at `lo` into the chunks (inside the world only)."""
        hi = tuple(a + s for a, s in zip(lo, values.shape))
        for key, src, dst in _pieces(lo, hi):
            if 0 <= key[1] * CHUNK_SIZE < WORLD_HEIGHT:
                stored = getattr(self._chunk_for_write(key), layer)
                stored.writable()[src] = values[dst]
                stored.compact()

    def _prepare_columns(self, lo, hi) -> None:
        """Read in the stored chunks of every column the box touches, and work out their sky heights, before
        an edit writes anything: its relight reads them, and a damaged one then fails the edit cleanly."""
        for column in columns_in(lo, hi):
            self._prepare_column(column)

    def _prepare_column(self, column: Column, opaque: np.ndarray | None = None) -> None:
        """Read in a column's stored chunks and work out its sky heights (by `opaque`, by default the
        palette's), once."""
        if column in self._ready:
            return
        for key in self.column_keys(*column):
            self._get(key)
        if column not in self._known_heights:
            self._column_heights(*column, opaque)
        self._ready.add(column)

    def _column_heights(self, cx: int, cz: int, opaque: np.ndarray | None = None) -> None:
        tops = lighting.column_heights(self, cx, cz, opaque)
        if tops.any():
            self._heights[(cx, cz)] = tops
        self._known_heights.add((cx, cz))

    # ---------------------------------------------------------------- memory
    def touch(self, keys: Iterable[ChunkKey]) -> None:
        """Mark chunks in memory as just used: they are the last to be evicted."""
        recent = self._recent
        for key in keys:
            if key in recent:
                recent.move_to_end(key)

    def evict(self, budget: int, keep: Collection[ChunkKey] = ()) -> list[ChunkKey]:
        """Drop chunks from memory, least recently used first, until their cell data is at most `budget`
        bytes; returns their keys. Only chunks that read back as they are go: a plain world's chunks that
        the source holds, or that are untouched air, and none in `keep` (the unsaved ones)."""
        if not self._lazy or self._cell_bytes() <= budget:
            return []
        evicted = []
        for key in list(self._recent):
            if self._cell_bytes() <= budget:
                break
            chunk = self._chunks.get(key)
            if chunk is None:
                del self._recent[key]
            elif key not in keep and (key in self._stored or _is_open_air(chunk)):
                del self._recent[key]
                del self._chunks[key]
                chunk.release()
                self._evicted_versions[key] = chunk.version
                self._ready.discard((key[0], key[2]))
                evicted.append(key)
        return evicted

    def _cell_bytes(self) -> int:
        return (self._block_pool.slots_in_use + self._light_pool.slots_in_use) * CHUNK_CELLS

    # ------------------------------------------------------------ generation
    def ensure_columns(self, lo, hi) -> None:
        """Make every missing chunk column the box [lo, hi) touches in x and z, unless a column
        maker owns making them (it brings them in the background)."""
        if self.column_maker is None:
            self._make_missing(lo, hi, lambda cx, cz: self.install_column(cx, cz, self.generator.column(cx, cz)))

    def make_columns(self, lo, hi) -> None:
        """Make every missing column the box touches on this thread now, even while a column maker owns
        making them: an edit is about to read and write them (a stored edit may wait in one)."""
        if self.column_maker is None:
            self.ensure_columns(lo, hi)
        else:
            self._make_missing(lo, hi, self.column_maker.make_now)

    def _make_missing(self, lo, hi, make: Callable[[int, int], None]) -> None:
        if self.generator is None:
            return
        for cx, cz in columns_in(lo, hi):
            if (cx, cz) not in self._generated:
                make(cx, cz)

    def is_generated(self, cx: int, cz: int) -> bool:
        return self.generator is None or (cx, cz) in self._generated

    def generated_columns(self) -> list[Column]:
        return list(self._generated)

    def install_column(self, cx: int, cz: int, blocks: np.ndarray, light=None) -> set[ChunkKey]:
        """Put a generated column (32 x 256 x 32) in place, with any stored edits laid over it, and light
        it on this thread; a column coming back passes the `light` (a RelightResult) it had."""
        if light is None:
            light = lighting.run_relight(self.column_light_job(cx, cz, blocks))
        else:
            self._lay_overrides(cx, cz, blocks)
        return self.put_column(cx, cz, blocks, light)

    def column_light_job(self, cx: int, cz: int, blocks: np.ndarray) -> lighting.RelightJob:
        """Lay stored edits over a new column's blocks and snapshot what lighting it needs;
        `lighting.run_relight(job)` may then run on a worker.

        The column was air until now, so the incremental relight makes its
        light, and its neighbours', exactly what a full relight would: the
        result is the same whichever order columns arrive in.
        """
        self._lay_overrides(cx, cz, blocks)
        return lighting.plan_fresh_column(self, *column_box(cx, cz), blocks)

    def _lay_overrides(self, cx: int, cz: int, blocks: np.ndarray) -> None:
        for cy in range(CHUNKS_HIGH):
            stored = self.stored_override((cx, cy, cz))
            if stored is not None:
                blocks[:, cy * CHUNK_SIZE : (cy + 1) * CHUNK_SIZE, :] = stored

    def has_stored_edits(self, cx: int, cz: int) -> bool:
        """Whether stored chunks (from a file) wait to be laid over this column when it is made."""
        if (cx, cz) in self._overrides:
            return True
        return self._overrides_in_source() and any((cx, cy, cz) in self.source.keys for cy in range(CHUNKS_HIGH))

    def _overrides_in_source(self) -> bool:
        return self.source is not None and self.generator is not None

    def put_column(self, cx: int, cz: int, blocks: np.ndarray, light) -> set[ChunkKey]:
        """Write a made column (stored edits already laid over `blocks`) and its light (a RelightResult
        or None); the change is reported as generated: it edits nothing."""
        lo, hi = column_box(cx, cz)
        self._generated.add((cx, cz))
        self._overrides.pop((cx, cz), None)
        self.scatter(lo, blocks, "blocks")
        lighting.update_heights(self, lo, hi, np.zeros_like(blocks), blocks)
        if light is not None:
            self.scatter(light.lo, light.light, "light")
        return self._changed(lo, hi, None if light is None else (light.lo, light.hi), set(), generated=True)

    def remove_column(self, cx: int, cz: int) -> np.ndarray:
        """Forget a made column (its blocks can be made again); returns its light, 32 x 256 x 32."""
        lo, hi = column_box(cx, cz)
        light = self.gather(lo, hi, "light")
        for cy in range(CHUNKS_HIGH):
            chunk = self._chunks.pop((cx, cy, cz), None)
            if chunk is not None:
                chunk.release()
        self._heights.pop((cx, cz), None)
        self._generated.discard((cx, cz))
        return light

    # ---------------------------------------------------------------- loading
    def set_override(self, key: ChunkKey, blocks: np.ndarray) -> None:
        """Stored blocks of a chunk of a generated world, laid over its column when that is made."""
        self._overrides.setdefault((key[0], key[2]), {})[key[1]] = blocks

    def stored_override(self, key: ChunkKey) -> np.ndarray | None:
        """The stored blocks of a chunk whose column is not made yet (read from the source), or None."""
        stored = self._overrides.get((key[0], key[2]), {}).get(key[1])
        if stored is not None or not self._overrides_in_source() or (key[0], key[2]) in self._generated:
            return stored
        layers = self.source.read(key) if key in self.source.keys else None
        if layers is None:
            return None
        return np.full(CHUNK_SHAPE, layers[0], np.uint8) if isinstance(layers[0], int) else layers[0]

    def override_keys(self) -> list[ChunkKey]:
        """Keys of the stored chunks still waiting for their columns to be made."""
        keys = {(cx, cy, cz) for (cx, cz), stored in self._overrides.items() for cy in stored}
        if self._overrides_in_source():
            keys.update(k for k in self.source.keys if (k[0], k[2]) not in self._generated)
        return list(keys)

    def load_chunk(self, key: ChunkKey, blocks: np.ndarray | int, light: np.ndarray | int) -> None:
        """Put a stored chunk in place as it was saved: no relight, no change events (its column's sky
        heights are worked out when an edit first prepares the column)."""
        chunk = self._chunks.get(key)
        if chunk is None:
            chunk = self._chunks[key] = Chunk(self._block_pool, self._light_pool)
        for layer, value in ((chunk.blocks, blocks), (chunk.light, light)):
            if isinstance(value, np.ndarray):
                layer.writable()[:] = value
                layer.compact()
            else:
                layer.value = int(value)

    # -------------------------------------------------------------- heightmap
    def heights(self, lo_xz: tuple[int, int], hi_xz: tuple[int, int]) -> np.ndarray:
        """Per column of [lo, hi) in x and z: one above the highest opaque cell (0: none)."""
        (x0, z0), (x1, z1) = lo_xz, hi_xz
        out = np.zeros((x1 - x0, z1 - z0), np.int16)
        for key, src, dst in _pieces((x0, 0, z0), (x1, 1, z1)):
            column = self._heights.get((key[0], key[2]))
            if column is not None:
                out[dst[0], dst[2]] = column[src[0], src[2]]
        return out

    def set_heights(self, lo_xz: tuple[int, int], values: np.ndarray) -> None:
        x0, z0 = lo_xz
        hi = (x0 + values.shape[0], 1, z0 + values.shape[1])
        for key, src, dst in _pieces((x0, 0, z0), hi):
            column = self._heights.setdefault((key[0], key[2]), np.zeros((CHUNK_SIZE,) * 2, np.int16))
            column[src[0], src[2]] = values[dst[0], dst[2]]

    # ---------------------------------------------------------------- meshing
    def surely_empty(self, key: ChunkKey) -> bool:
        """True when a chunk is air throughout: faces belong to the cells that show them, so it has no quad."""
        chunk = self._get(key)
        return chunk is None or (chunk.blocks.uniform and chunk.blocks.value == 0)

    def padded_chunk(self, cx: int, cy: int, cz: int) -> tuple[np.ndarray, np.ndarray]:
        """Blocks and light of a chunk plus its one-cell border, laid out by
        `padded_shape` (the chunk at [1, 33) on each axis)."""
        get = self._get
        layers = []  # block slot, block value, light slot, light value of each neighbour
        for dx, dy, dz in _NEIGHBOUR_OFFSETS:
            y = cy + dy
            chunk = get((cx + dx, y, cz + dz)) if 0 <= y < CHUNKS_HIGH else None
            if chunk is None:
                layers += (-1, 0, -1, DARK if y < 0 else SKY_LIGHT)
            else:
                blocks, light = chunk.blocks, chunk.light
                layers += (blocks.slot, blocks.value, light.slot, light.value)
        table = np.array(layers, np.int64).reshape(27, 4).T
        shape = padded_shape((CHUNK_SIZE,) * 3)
        blocks = gather_padded(self._block_pool.data, table[0], table[1], np.empty(shape, np.uint8))
        light = gather_padded(self._light_pool.data, table[2], table[3], np.empty(shape, np.uint8))
        return blocks, light

    def mesh_chunk(self, cx: int, cy: int, cz: int, method: str = "greedy") -> np.ndarray:
        """Quads of one chunk in chunk-local coordinates, with per-corner light.

        The records are those of `voxedit.meshing.mesh_voxels` plus `sun` and
        `blocklight` (4 corners each): the smooth light of the corner, the
        rounded mean of the open cells among the four around it in front of
        the face (the diagonal only when one of the two sides is open).
        Neighbouring chunks are read for culling, AO and light.
        """
        method_code(method)
        if not 0 <= cy < CHUNKS_HIGH:
            raise ValueError(f"chunk y {cy} is outside the world (0..{CHUNKS_HIGH - 1})")
        self.ensure_columns(
            ((cx - 1) * CHUNK_SIZE, 0, (cz - 1) * CHUNK_SIZE), ((cx + 2) * CHUNK_SIZE, 1, (cz + 2) * CHUNK_SIZE)
        )
        return mesh_snapshot(*self.padded_chunk(cx, cy, cz), method, opaque=self._palette.opaque).quads

    # ------------------------------------------------------------ statistics
    def memory_stats(self) -> dict[str, int]:
        """Chunks in memory, how many of their layers hold arrays, bytes of cell data, and chunks the source
        holds (read in or not)."""
        layers = self._block_pool.slots_in_use + self._light_pool.slots_in_use  # one slot per array layer
        return {
            "chunks": len(self._chunks),
            "array_layers": layers,
            "bytes": layers * CHUNK_CELLS,
            "stored": len(self._stored),
        }


def _coordinate(name: str, value) -> int:
    """`value` as an int when it is a Python or numpy integer; anything else (a float, which would be
    truncated toward zero, a bool, a string) is a TypeError naming the argument."""
    if type(value) is int:
        return value
    if isinstance(value, np.integer):
        return int(value)
    raise TypeError(f"{name} must be an integer (a Python or numpy int), not {type(value).__name__} {value!r}")


def _coordinates(x, y, z) -> tuple[int, int, int]:
    return _coordinate("x", x), _coordinate("y", y), _coordinate("z", z)


def _corner(name: str, corner) -> tuple[int, int, int]:
    """A box corner: three integer coordinates (a tuple, a list, a numpy array of integers)."""
    try:
        values = tuple(corner)
    except TypeError:
        raise TypeError(f"{name} must be three integers, not {type(corner).__name__} {corner!r}") from None
    if len(values) != 3:
        raise ValueError(f"{name} must be three integers, got {len(values)}: {corner!r}")
    x, y, z = values
    if type(x) is int and type(y) is int and type(z) is int:
        return values
    return tuple(_coordinate(f"{name}[{axis}] ({'xyz'[axis]})", v) for axis, v in enumerate(values))


def _is_open_air(chunk: Chunk) -> bool:
    """Air under open sky throughout: what a plain world has where nothing is stored."""
    blocks, light = chunk.blocks, chunk.light
    return blocks.uniform and blocks.value == 0 and light.uniform and light.value == SKY_LIGHT


def _box(lo, hi) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    lo, hi = _corner("lo", lo), _corner("hi", hi)
    if any(b < a for a, b in zip(lo, hi)):
        raise ValueError(f"bad box {lo} .. {hi}")
    return lo, hi


def _check_y(y0: int, y1: int) -> None:
    if y0 < 0 or y1 > WORLD_HEIGHT:
        raise ValueError(f"y range [{y0}, {y1}) leaves the world [0, {WORLD_HEIGHT})")


def _pieces(lo, hi):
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
