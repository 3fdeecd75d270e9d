"""The World: an unbounded grid of chunks with blocks, light and a sky heightmap.

Every write goes through `set_region`, which stores the blocks, updates the
heightmap, relights only the window the change can reach (see
`voxedit.world.lighting`), bumps the version of every chunk whose mesh is now
out of date and tells the listeners which ones they are.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from voxedit.blocks import OPAQUE, resolve
from voxedit.kernels.gather import gather_padded
from voxedit.kernels.meshing import mesh_padded, padded_shape
from voxedit.meshing import as_quads, method_code, validate_voxels
from voxedit.world import lighting
from voxedit.world.chunk import (
    CHUNK_SIZE,
    CHUNKS_HIGH,
    DARK,
    SKY_LIGHT,
    WORLD_HEIGHT,
    Chunk,
    ChunkPool,
    chunk_of,
    chunk_range,
    uniform_array,
)

ChunkKey = tuple[int, int, int]
ChangeListener = Callable[[set[ChunkKey]], None]


@dataclass(frozen=True)
class ChunkMesh:
    """A chunk's quads and, for comparison, how many faces the naive and the
    culled methods would draw (`culled_faces` counts faces before merging)."""

    quads: np.ndarray
    naive_faces: int
    culled_faces: int


@dataclass
class ColumnPlan:
    """A generated column on its way in: its blocks, the light job, and the versions it was planned against."""

    cx: int
    cz: int
    blocks: np.ndarray
    job: object  # lighting.RelightJob or None
    versions: dict
    light: object = None  # a RelightResult to write as it is (a dropped column coming back)


_NEIGHBOUR_OFFSETS = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]


class World:
    """All voxels of a world: 256 high (y in [0, 256)), unbounded in x and z.

    A chunk that was never written is air under open sky and is not stored.
    """

    height = WORLD_HEIGHT

    def __init__(self, generator=None) -> None:
        #: makes the blocks of a chunk column the first time it is needed (None: an empty world)
        self.generator = generator
        #: False while a streamer generates columns itself, in the background
        self.auto_generate = True
        self._generated: set[tuple[int, int]] = set()
        self._generating = False
        #: stored blocks of edited chunks, laid over the generated column when it is made
        self._overrides: dict[tuple[int, int], dict[int, np.ndarray]] = {}
        #: the light of dropped columns, compressed: it comes back with them, so neighbours stay consistent
        self._dropped_light: dict[tuple[int, int], bytes] = {}
        #: chunks a person changed (ever, including ones read from the file): what a world file keeps
        self.edited_chunks: set[ChunkKey] = set()
        #: the file this world was last saved to or opened from (None: never saved)
        self.path: str | None = None
        #: what the world file keeps beside the chunks: seed, generator settings, camera, render settings
        self.metadata: dict = {}
        #: chunks whose blocks or light changed since the last save
        self.unsaved_chunks: set[ChunkKey] = set()
        self._chunks: dict[ChunkKey, Chunk] = {}
        self._block_pool = ChunkPool()
        self._light_pool = ChunkPool()
        self._heights: dict[tuple[int, int], np.ndarray] = {}
        self._listeners: list[ChangeListener] = []

    # ----------------------------------------------------------------- chunks
    def chunk(self, key: ChunkKey) -> Chunk | None:
        """The stored chunk at `key`, or None where it is still untouched air."""
        return self._chunks.get(key)

    def chunk_keys(self) -> list[ChunkKey]:
        """Keys of every stored chunk."""
        return list(self._chunks)

    def chunk_version(self, key: ChunkKey) -> int:
        """How many times the chunk's mesh went out of date; 0 for an untouched one."""
        chunk = self._chunks.get(key)
        return 0 if chunk is None else chunk.version

    def _chunk_for_write(self, key: ChunkKey) -> Chunk:
        chunk = self._chunks.get(key)
        if chunk is None:
            chunk = self._chunks[key] = Chunk(self._block_pool, self._light_pool)
        return chunk

    def _layer_view(self, key: ChunkKey, layer: str) -> np.ndarray:
        """The 32³ cells of a chunk's layer, with the virtual ones outside the world."""
        cy = key[1]
        if cy < 0:
            return uniform_array(0 if layer == "blocks" else DARK)
        if cy * CHUNK_SIZE >= WORLD_HEIGHT:
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        chunk = self._chunks.get(key)
        if chunk is None:
            return uniform_array(0 if layer == "blocks" else SKY_LIGHT)
        return getattr(chunk, layer).view()

    # -------------------------------------------------------------- listeners
    def add_listener(self, listener: ChangeListener) -> None:
        """Call `listener(chunks)` after each change with the keys whose meshes changed."""
        self._listeners.append(listener)

    def remove_listener(self, listener: ChangeListener) -> None:
        self._listeners.remove(listener)

    # ----------------------------------------------------------------- voxels
    def get_voxel(self, x: int, y: int, z: int) -> int:
        """The block id at (x, y, z); ValueError for y outside [0, 256)."""
        _check_y(y, y + 1)
        self.ensure_columns((x, 0, z), (x + 1, 1, z + 1))
        key = chunk_of(x, y, z)
        return int(self._layer_view(key, "blocks")[x % CHUNK_SIZE, y % CHUNK_SIZE, z % CHUNK_SIZE])

    def set_voxel(self, x: int, y: int, z: int, block: int | str) -> set[ChunkKey]:
        """Put `block` (an id or a name) at (x, y, z); returns the chunks to remesh."""
        block_id = resolve(block)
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
        Nothing changes when the box leaves the world or holds unknown ids.
        """
        blocks = validate_voxels(blocks, max_side=1 << 20)
        lo, hi = _box(lo, tuple(a + s for a, s in zip(lo, blocks.shape)))
        _check_y(lo[1], hi[1])
        if blocks.size == 0:
            return set()
        reach = lighting.REACH
        self.ensure_columns((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach))
        if not self.auto_generate:
            # while a streamer makes columns in the background, an edit still lands on made
            # terrain, so the column arriving later cannot overwrite it
            self._generate_columns(lo, hi)
        old = self.gather(lo, hi, "blocks")
        self.scatter(lo, blocks, "blocks")
        if not self._generating:
            self.edited_chunks.update(_keys_of(lo, hi))
        written = lighting.relight_after_edit(self, lo, hi, old, blocks)
        return self._mark_changed(lo, hi, written)

    def _mark_changed(self, lo, hi, light_box) -> set[ChunkKey]:
        """Bump and report every chunk whose cells or one-cell border changed."""
        boxes = [(lo, hi)] + ([light_box] if light_box is not None else [])
        keys: set[ChunkKey] = set()
        for a, b in boxes:
            grown_lo = (a[0] - 1, max(0, a[1] - 1), a[2] - 1)
            grown_hi = (b[0] + 1, min(WORLD_HEIGHT, b[1] + 1), b[2] + 1)
            rx, ry, rz = chunk_range(grown_lo, grown_hi)
            keys.update((cx, cy, cz) for cx in rx for cy in ry for cz in rz)
        for key in keys:
            self._chunk_for_write(key).version += 1
        for listener in list(self._listeners):
            listener(keys)
        return keys

    # ------------------------------------------------------------------ light
    def sunlight(self, x: int, y: int, z: int) -> int:
        """Sun level 0..15 at (x, y, z)."""
        return self._light_byte(x, y, z) >> 4

    def blocklight(self, x: int, y: int, z: int) -> int:
        """Block (torch) light level 0..15 at (x, y, z)."""
        return self._light_byte(x, y, z) & 15

    def _light_byte(self, x: int, y: int, z: int) -> int:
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
                if not self._generating:
                    self.unsaved_chunks.add(key)

    # ------------------------------------------------------------ generation
    def ensure_columns(self, lo, hi) -> None:
        """Generate every chunk column the box [lo, hi) touches in x and z that is
        not there yet, unless a streamer makes them (`auto_generate` off)."""
        if self.auto_generate:
            self._generate_columns(lo, hi)

    def _generate_columns(self, lo, hi) -> None:
        if self.generator is None or self._generating:
            return
        for cx in range(lo[0] // CHUNK_SIZE, (hi[0] - 1) // CHUNK_SIZE + 1):
            for cz in range(lo[2] // CHUNK_SIZE, (hi[2] - 1) // CHUNK_SIZE + 1):
                if (cx, cz) not in self._generated:
                    self.install_column(cx, cz, self.generator.column(cx, cz))

    def is_generated(self, cx: int, cz: int) -> bool:
        return self.generator is None or (cx, cz) in self._generated

    def install_column(self, cx: int, cz: int, blocks: np.ndarray) -> set[ChunkKey]:
        """Put a generated column (32 x 256 x 32) in place, with any stored edits laid over it, and light it.

        The same three steps as a streamer takes, on this thread: plan (snapshot the
        window), relight the snapshot, finish (write it back).
        """
        plan = self.plan_column(cx, cz, blocks)
        return self.finish_column(plan, None if plan.job is None else lighting.run_relight(plan.job))

    def plan_column(self, cx: int, cz: int, blocks: np.ndarray) -> ColumnPlan:
        """Snapshot what lighting a new column needs; `lighting.run_relight(plan.job)` may run on a worker.

        The column was air until now, so the incremental relight makes its
        light, and its neighbours', exactly what a full relight would: the
        result is the same whichever order columns arrive in.
        """
        for cy, stored in self._overrides.get((cx, cz), {}).items():
            blocks[:, cy * CHUNK_SIZE : (cy + 1) * CHUNK_SIZE, :] = stored
        lo, hi = (cx * CHUNK_SIZE, 0, cz * CHUNK_SIZE), ((cx + 1) * CHUNK_SIZE, WORLD_HEIGHT, (cz + 1) * CHUNK_SIZE)
        if (cx, cz) in self._dropped_light:  # coming back: its light is known, and its neighbours expect it
            return ColumnPlan(cx, cz, blocks, None, {}, _decompress_light(self._dropped_light[(cx, cz)], lo))
        job = lighting.plan_fresh_column(self, lo, hi, blocks)
        win_lo, win_hi = lighting.window(lo, hi, 0)
        versions = {key: self.chunk_version(key) for key in _keys_of(win_lo, win_hi) if 0 <= key[1] < CHUNKS_HIGH}
        return ColumnPlan(cx, cz, blocks, job, versions)

    def finish_column(self, plan: ColumnPlan, light) -> set[ChunkKey] | None:
        """Write a planned column and its light; None (and nothing written) if its window changed meanwhile.

        Generated cells are not edits: nothing here is marked unsaved.
        """
        key = (plan.cx, plan.cz)
        if key in self._generated or any(self.chunk_version(k) != v for k, v in plan.versions.items()):
            return None
        self._generated.add(key)
        self._overrides.pop(key, None)
        self._dropped_light.pop(key, None)
        light = plan.light if light is None else light
        lo = (plan.cx * CHUNK_SIZE, 0, plan.cz * CHUNK_SIZE)
        hi = (lo[0] + CHUNK_SIZE, WORLD_HEIGHT, lo[2] + CHUNK_SIZE)
        self._generating = True
        try:
            self.scatter(lo, plan.blocks, "blocks")
            lighting.update_heights(self, lo, hi, np.zeros_like(plan.blocks), plan.blocks)
            if light is not None:
                self.scatter(light.lo, light.light, "light")
        finally:
            self._generating = False
        return self._mark_changed(lo, hi, None if light is None else (light.lo, light.hi))

    def generated_columns(self) -> list[tuple[int, int]]:
        return list(self._generated)

    def drop_column(self, cx: int, cz: int) -> bool:
        """Forget a far column (its blocks come back from the seed, its light from a compressed copy);
        an edited column is kept. Returns whether it was dropped."""
        keys = [(cx, cy, cz) for cy in range(CHUNKS_HIGH)]
        if (cx, cz) not in self._generated or any(k in self.edited_chunks for k in keys):
            return False
        lo = (cx * CHUNK_SIZE, 0, cz * CHUNK_SIZE)
        light = self.gather(lo, (lo[0] + CHUNK_SIZE, WORLD_HEIGHT, lo[2] + CHUNK_SIZE), "light")
        self._dropped_light[(cx, cz)] = _compress_light(light)
        for key in keys:
            chunk = self._chunks.pop(key, None)
            if chunk is not None:
                chunk.release()
        self._heights.pop((cx, cz), None)
        self._generated.discard((cx, cz))
        return True

    def set_override(self, key: ChunkKey, blocks: np.ndarray) -> None:
        """Stored blocks of an edited chunk of a generated world, used when its column is made."""
        self._overrides.setdefault((key[0], key[2]), {})[key[1]] = blocks
        self.edited_chunks.add(key)

    # ---------------------------------------------------------------- saving
    @property
    def modified(self) -> bool:
        """Whether anything changed since the last save."""
        return bool(self.unsaved_chunks)

    def mark_saved(self, path) -> None:
        self.path = str(path)
        self.unsaved_chunks.clear()

    def load_chunk(self, key: ChunkKey, blocks: np.ndarray | int, light: np.ndarray | int) -> None:
        """Put a stored chunk in place as it was saved: no relight, no change events
        (call `rebuild_heights` once every chunk is in)."""
        self.edited_chunks.add(key)
        chunk = self._chunk_for_write(key)
        for layer, value in ((chunk.blocks, blocks), (chunk.light, light)):
            if isinstance(value, np.ndarray):
                layer.writable()[:] = value
                layer.compact()
            else:
                layer.value = int(value)

    def rebuild_heights(self) -> None:
        """Recompute every column's sky height from the stored blocks."""
        self._heights.clear()
        for cx, cz in {(k[0], k[2]) for k in self._chunks}:
            column = self.gather(
                (cx * CHUNK_SIZE, 0, cz * CHUNK_SIZE),
                ((cx + 1) * CHUNK_SIZE, WORLD_HEIGHT, (cz + 1) * CHUNK_SIZE),
                "blocks",
            )
            solid = OPAQUE[column].astype(bool)
            tops = np.where(solid.any(axis=1), WORLD_HEIGHT - np.argmax(solid[:, ::-1, :], axis=1), 0)
            if tops.any():
                self._heights[(cx, cz)] = tops.astype(np.int16)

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
        chunk = self._chunks.get(key)
        return chunk is None or (chunk.blocks.uniform and chunk.blocks.value == 0)

    def padded_chunk(self, cx: int, cy: int, cz: int) -> tuple[np.ndarray, np.ndarray]:
        """Blocks and light of a chunk plus its one-cell border, laid out by
        `padded_shape` (the chunk at [1, 33) on each axis)."""
        get = self._chunks.get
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
        return self.mesh_chunk_counted(cx, cy, cz, method).quads

    def mesh_chunk_counted(self, cx: int, cy: int, cz: int, method: str = "greedy") -> ChunkMesh:
        """`mesh_chunk` plus the face counts the stats panel compares it with."""
        code = method_code(method)
        if not 0 <= cy < CHUNKS_HIGH:
            raise ValueError(f"chunk y {cy} is outside the world (0..{CHUNKS_HIGH - 1})")
        self.ensure_columns(
            ((cx - 1) * CHUNK_SIZE, 0, (cz - 1) * CHUNK_SIZE), ((cx + 2) * CHUNK_SIZE, 1, (cz + 2) * CHUNK_SIZE)
        )
        blocks, light = self.padded_chunk(cx, cy, cz)
        rows, faces, filled = mesh_padded(blocks, light, CHUNK_SIZE, OPAQUE, code, True)
        return ChunkMesh(as_quads(rows), naive_faces=6 * int(filled), culled_faces=int(faces))

    # ------------------------------------------------------------ statistics
    def memory_stats(self) -> dict[str, int]:
        """Chunks stored, how many hold arrays, and bytes of cell data."""
        chunks = self._chunks.values()
        return {
            "chunks": len(self._chunks),
            "array_layers": sum((not c.blocks.uniform) + (not c.light.uniform) for c in chunks),
            "bytes": sum(c.nbytes for c in chunks),
        }


def _box(lo, hi) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    try:
        lo = tuple(int(v) for v in lo)
        hi = tuple(int(v) for v in hi)
    except (TypeError, ValueError):
        raise ValueError(f"a box corner must be three integers, got {lo!r}, {hi!r}") from None
    if len(lo) != 3 or len(hi) != 3 or any(b < a for a, b in zip(lo, hi)):
        raise ValueError(f"bad box {lo} .. {hi}")
    return lo, hi


def _check_y(y0: int, y1: int) -> None:
    if y0 < 0 or y1 > WORLD_HEIGHT:
        raise ValueError(f"y range [{y0}, {y1}) leaves the world [0, {WORLD_HEIGHT})")


def _compress_light(light: np.ndarray) -> bytes:
    return zlib.compress(light.tobytes(), 1)


def _decompress_light(data: bytes, lo) -> lighting.RelightResult:
    light = np.frombuffer(zlib.decompress(data), np.uint8).reshape(CHUNK_SIZE, WORLD_HEIGHT, CHUNK_SIZE)
    return lighting.RelightResult(tuple(lo), light.copy())


def _keys_of(lo, hi):
    rx, ry, rz = chunk_range(lo, hi)
    return {(cx, cy, cz) for cx in rx for cy in ry for cz in rz}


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
