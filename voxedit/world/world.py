"""The World: an unbounded grid of chunks with blocks, light and a sky heightmap.

Every write goes through `set_region`, which stores the blocks, updates the
heightmap, relights only the window the change can reach (see
`voxedit.world.lighting`), bumps the version of every chunk whose mesh is now
out of date and tells its subscribers which ones they are: a `WorldChange`
on the psygnal signal `world.events.changed`.

The World keeps what it holds in memory in its grid (`voxedit.world.grid`:
the chunks, the cache that may drop clean ones again, the sky heights) and
asks one chunk source (`world.columns`) for whatever it lacks: nothing (a
world made in memory), a world file read lazily (`voxedit.world.sources`),
or the terrain generator, with or without a file's edits laid over its
columns (`voxedit.world.columns`). Meshing reads snapshots of it
(`voxedit.world.snapshots`); what a palette change does to it is in
`voxedit.world.palette_effects`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from psygnal import Signal, SignalGroup

from voxedit.blocks import Palette, PaletteChange
from voxedit.meshing import validate_voxels
from voxedit.world import lighting, palette_effects, snapshots
from voxedit.world.chunk import CHUNK_SIZE, WORLD_HEIGHT, Chunk, chunk_keys_in, chunk_of
from voxedit.world.columns import EditedColumns, GeneratedColumns
from voxedit.world.grid import ChunkGrid, Heightmap
from voxedit.world.sources import ChunkFile, ChunkSource, FileChunks, NoChunks

ChunkKey = tuple[int, int, int]


@dataclass(frozen=True)
class WorldChange:
    """What one write did, as the world's subscribers hear it.

    `remesh`: chunks whose meshes are out of date (the ones written and the
    neighbours whose border faces, AO or light changed). `written`: chunks
    whose stored blocks or light changed. `edited`: chunks whose blocks an
    edit changed. A generated column arriving (`generated`) writes chunks but
    edits none: it can be made again from the seed. `palette`: ids whose
    palette entries changed (or were added); the renderer's palette buffer
    shows a colour at once, and only an opacity, emission or see-through pass
    change brings `remesh` and `written` chunks with it.
    """

    remesh: frozenset
    written: frozenset
    edited: frozenset
    generated: bool = False
    palette: frozenset = frozenset()


class WorldEvents(SignalGroup):
    """A world's signal: `changed` carries the WorldChange of each write, after the chunks' versions moved."""

    changed = Signal(WorldChange)


class World:
    """All voxels of a world: 256 high (y in [0, 256)), unbounded in x and z.

    A chunk that was never written is air under open sky and is not stored.
    With a generator, a chunk column is made the first time any of it is
    needed; while a column maker is set (`world.columns.maker`, a streamer),
    reads leave missing columns to it and only edits make theirs at once.
    With a `source` (a world file), stored chunks are read the first time
    anything needs them; in a generated world they are edits, laid over
    their columns as those are made.
    """

    height = WORLD_HEIGHT

    def __init__(self, generator=None, palette: Palette | None = None, source: ChunkFile | None = None) -> None:
        #: makes the blocks of a chunk column the first time it is needed (None: no terrain)
        self.generator = generator
        #: the file the world was opened from (a `ChunkFile`), or None
        self.source = source
        #: chunks found damaged while reading this world from its file, and read as missing instead
        self.damaged_chunks: list[ChunkKey] = []
        self.events = WorldEvents()
        #: where what the world lacks comes from (see `voxedit.world.sources`)
        self.columns: ChunkSource = _chunk_source(self, generator, source)
        self.grid = ChunkGrid(self.columns)
        #: which chunks may leave memory again, and how much memory they take
        self.cache = self.grid.cache
        self.heights = Heightmap()
        self._palette = Palette() if palette is None else palette
        # before anyone else hears the change: they read light and versions the handler updates
        self._palette.events.changed.connect(self._on_palette_changed, priority=1)

    @property
    def palette(self) -> Palette:
        """The world's own blocks and colours by id: what its voxels mean."""
        return self._palette

    def _on_palette_changed(self, change: PaletteChange) -> None:
        """Relight where opacity or emission changed, and tell the subscribers; a colour needs no remesh."""
        remesh, written = palette_effects.apply(self, change)
        for key in remesh:
            self.grid.for_write(key).version += 1
        self.events.changed.emit(WorldChange(frozenset(remesh), frozenset(written), frozenset(), palette=change.ids))

    # ----------------------------------------------------------------- chunks
    def chunk(self, key: ChunkKey) -> Chunk | None:
        """The stored chunk at `key` (read from the source on first use), or None where it is untouched air."""
        return self.grid.get(key)

    def chunk_keys(self) -> list[ChunkKey]:
        """Keys of every stored chunk: the ones in memory and the ones the source holds."""
        return self.grid.keys()

    def chunk_version(self, key: ChunkKey) -> int:
        """How many times the chunk's mesh went out of date; 0 for an untouched one."""
        return self.grid.version(key)

    # ----------------------------------------------------------------- voxels
    def get_voxel(self, x: int, y: int, z: int) -> int:
        """The block id at (x, y, z); ValueError for y outside [0, 256), TypeError for a coordinate that is
        not an integer (see `_coordinates`)."""
        return _cell(self, "blocks", x, y, z)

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
        self.columns.ensure(lo, hi)
        return self.grid.gather(lo, hi, "blocks")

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
        self.columns.prepare_edit(lo, hi)
        old = self.grid.gather(lo, hi, "blocks")
        self.grid.scatter(lo, blocks, "blocks")
        light_box = lighting.relight_after_edit(self, lo, hi, old, blocks)
        return self.mark_changed(lo, hi, light_box, chunk_keys_in(lo, hi))

    def mark_changed(self, lo, hi, light_box, edited: set, generated: bool = False) -> set[ChunkKey]:
        """After cells of [lo, hi) (and light of `light_box`, or None) were written: bump every chunk whose
        cells or one-cell border changed, tell the subscribers, return those keys. Writers that go past
        `set_region` (a generated column arriving) call it themselves."""
        boxes = [(lo, hi)] + ([light_box] if light_box is not None else [])
        remesh: set[ChunkKey] = set()
        for a, b in boxes:
            remesh |= chunk_keys_in((a[0] - 1, a[1] - 1, a[2] - 1), (b[0] + 1, b[1] + 1, b[2] + 1))
        for key in remesh:
            self.grid.for_write(key).version += 1
        written = set().union(*(chunk_keys_in(a, b) for a, b in boxes))
        self.events.changed.emit(WorldChange(frozenset(remesh), frozenset(written), frozenset(edited), generated))
        return remesh

    # ------------------------------------------------------------------ light
    def sunlight(self, x: int, y: int, z: int) -> int:
        """Sun level 0..15 at (x, y, z)."""
        return _cell(self, "light", x, y, z) >> 4

    def blocklight(self, x: int, y: int, z: int) -> int:
        """Block (torch) light level 0..15 at (x, y, z)."""
        return _cell(self, "light", x, y, z) & 15

    def get_light_region(self, lo: Iterable[int], hi: Iterable[int]) -> tuple[np.ndarray, np.ndarray]:
        """(sun, block light) of the box [lo, hi), each a uint8 array indexed [x, y, z]."""
        lo, hi = _box(lo, hi)
        _check_y(lo[1], hi[1])
        self.columns.ensure(lo, hi)
        light = self.grid.gather(lo, hi, "light")
        return light >> 4, light & 15

    # ------------------------------------------------ meshing (voxedit.world.snapshots)
    def mesh_chunk(self, cx: int, cy: int, cz: int, method: str = "greedy") -> np.ndarray:
        """Quads of one chunk in chunk-local coordinates, with per-corner light.

        The records are those of `voxedit.meshing.mesh_voxels` plus `sun` and
        `blocklight` (4 corners each): the smooth light of the corner, the
        rounded mean of the open cells among the four around it in front of
        the face (the diagonal only when one of the two sides is open).
        Neighbouring chunks are read for culling, AO and light.
        """
        return snapshots.mesh_chunk(self, cx, cy, cz, method)

    def padded_chunk(self, cx: int, cy: int, cz: int) -> tuple[np.ndarray, np.ndarray]:
        """Blocks and light of a chunk plus its one-cell border (`voxedit.world.snapshots.padded_chunk`)."""
        return snapshots.padded_chunk(self, cx, cy, cz)

    def surely_empty(self, key: ChunkKey) -> bool:
        """True when a chunk is air throughout (`voxedit.world.snapshots.surely_empty`): it has no quad."""
        return snapshots.surely_empty(self, key)

    # ---------------- searches, memory, subscribing: one-line calls into their homes
    def chunks_holding(self, ids) -> set[ChunkKey]:
        """Keys of the chunks in memory whose blocks hold any of `ids` (`palette_effects.chunks_holding`)."""
        return palette_effects.chunks_holding(self, ids)

    def memory_stats(self) -> dict[str, int]:
        """Chunks in memory, their array layers and bytes, and chunks the source holds (`ChunkCache.memory_stats`)."""
        return self.cache.memory_stats()

    def add_listener(self, listener) -> None:
        """Call `listener(change)` with each WorldChange: the same as `world.events.changed.connect(listener)`
        (held as psygnal holds it: a bound method only while its object lives)."""
        self.events.changed.connect(listener)


def _chunk_source(world: World, generator, store: ChunkFile | None) -> ChunkSource:
    """The one source a world asks for what it lacks: by whether it generates terrain and has a file."""
    if generator is None:
        return NoChunks() if store is None else FileChunks(world, store)
    return GeneratedColumns(world, generator) if store is None else EditedColumns(world, generator, store)


def _cell(world: World, layer: str, x, y, z) -> int:
    """One cell's byte of `layer` ("blocks" or "light"), its column made first where the world generates it."""
    if type(x) is not int or type(y) is not int or type(z) is not int:
        x, y, z = _coordinates(x, y, z)
    _check_y(y, y + 1)
    world.columns.ensure((x, 0, z), (x + 1, 1, z + 1))
    return int(world.grid.view(chunk_of(x, y, z), layer)[x % CHUNK_SIZE, y % CHUNK_SIZE, z % CHUNK_SIZE])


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


def _box(lo, hi) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    lo, hi = _corner("lo", lo), _corner("hi", hi)
    if any(b < a for a, b in zip(lo, hi)):
        raise ValueError(f"bad box {lo} .. {hi}")
    return lo, hi


def _check_y(y0: int, y1: int) -> None:
    if y0 < 0 or y1 > WORLD_HEIGHT:
        raise ValueError(f"y range [{y0}, {y1}) leaves the world [0, {WORLD_HEIGHT})")
