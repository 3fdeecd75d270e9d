"""What a frame draws, without the GPU: the table of uploaded meshes, culling, draw records and the figures.

The renderer and the null renderer share this, so both count a frame the
same way. Every uploaded mesh is a row of a few numpy arrays (`MeshTable`),
so a frame culls, sorts and builds its draw records with array operations,
not a Python loop over chunks. A draw record is wgpu's draw-indirect layout,
[vertex count, instance count, first vertex, first instance]: six vertices
per quad from the mesh's first quad, one instance, and the mesh's origin
slot as the instance index (the shader reads the origin from a storage
buffer with it).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from voxedit.camera import Camera, boxes_in_frustum, frustum_planes
from voxedit.kernels.draw_lists import frame_records
from voxedit.kernels.visibility import unreached_rows
from voxedit.meshing import PackedMesh
from voxedit.render_settings import RenderSettings
from voxedit.world import CHUNK_SIZE


@dataclass
class FrameStats:
    chunks_loaded: int = 0
    chunks_visible: int = 0
    chunks_culled: int = 0  # outside the frustum
    chunks_occluded: int = 0  # inside the frustum, but the occlusion walk never reached them
    draw_calls: int = 0  # draws the GPU makes: one per visible mesh and pass (records of the indirect buffers)
    api_draw_calls: int = 0  # draw calls the renderer makes: one multi-draw per pass, or one per record
    triangles: int = 0
    naive_triangles: int = 0
    culled_triangles: int = 0
    greedy_triangles: int = 0
    saved_vs_culled: float = 0.0
    gpu_mesh_bytes: int = 0
    voxel_bytes: int = 0
    chunks_stored: int = 0
    array_layers: int = 0
    cpu_ms: float = 0.0  # time to cull and record the frame (the occlusion walk included), before submitting it
    walk_ms: float = 0.0  # of which the occlusion walk
    submit_ms: float = 0.0  # time the submit took (the OpenGL backend does the frame's GL work in it)
    frame_ms: float = 0.0  # the whole frame, presenting included, set by the window
    chunks_to_mesh: int = 0  # chunks still waiting for the GPU mesher after this frame's share, set by the window

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class MeshEntry:
    """One uploaded mesh: where its quads are (the store's range and origin slot) and the box it lies in."""

    start: int  # first quad in the shared buffer
    opaque: int  # quads drawn in the opaque pass
    translucent: int  # quads drawn after it, blended
    slot: int  # origin slot
    naive_faces: int
    culled_faces: int
    lo: tuple
    hi: tuple
    ghost: tuple | None = None  # a ghost's (r, g, b, opacity): drawn tinted over the world, not part of it
    grid: bool = True  # a chunk of the world's grid (False: far terrain, ghosts), which the occlusion walk visits

    @property
    def quads(self) -> int:
        return self.opaque + self.translucent

    @classmethod
    def of(cls, key, mesh: PackedMesh, start: int, slot: int, origin=None, scale: int = 1, ghost=None) -> MeshEntry:
        """The entry of `mesh` stored at `start` and `slot`; its box is a chunk's own, or a far-terrain
        mesh's or a ghost's `origin` and cell `scale`."""
        counts = (len(mesh.opaque), len(mesh.translucent), mesh.naive_faces, mesh.culled_faces)
        return cls.sized(key, *counts, start, slot, origin, scale, ghost)

    @classmethod
    def sized(
        cls, key, opaque, translucent, naive_faces, culled_faces, start, slot, origin=None, scale=1, ghost=None
    ) -> MeshEntry:
        """`of` for a mesh known by its counts (one made on the GPU, whose quads are never read back)."""
        lo = tuple(origin) if origin is not None else tuple(c * CHUNK_SIZE for c in key)
        hi = tuple(v + CHUNK_SIZE * scale for v in lo)
        grid = ghost is None and is_chunk_key(key) and origin is None
        faces = (int(naive_faces), int(culled_faces))
        return cls(
            start, int(opaque), int(translucent), slot, *faces, lo, hi, None if ghost is None else tuple(ghost), grid
        )


def palette_colors(colors) -> np.ndarray:
    """`colors` as the palette buffer holds them: (256, 4) float32 RGBA by id, as `Palette.packed_colors`
    gives them; ValueError for any other shape."""
    colors = np.ascontiguousarray(colors, np.float32)
    if colors.shape != (256, 4):
        raise ValueError(f"a palette is (256, 4) RGBA, got {colors.shape}")
    return colors


def is_chunk_key(key) -> bool:
    """Whether `key` names a chunk of the world's grid, (cx, cy, cz) integers (far tiles are ("lod", ...))."""
    return isinstance(key, tuple) and len(key) == 3 and all(isinstance(c, (int, np.integer)) for c in key)


_INT_FIELDS = ("start", "opaque", "translucent", "slot", "naive", "culled")


class MeshTable:
    """The uploaded meshes as rows of arrays (and `entries`, key -> MeshEntry, for lookups).

    Rows are kept dense: removing one moves the last row into its place.
    """

    def __init__(self, capacity: int = 256):
        self.entries: dict = {}
        self._keys: list = []
        self._row: dict = {}
        self._arrays = self._empty(capacity)
        self.revision = 0  # grows with every change, so callers can cache what they build from the rows
        self._columns: tuple | None = None

    @staticmethod
    def _empty(capacity: int) -> dict:
        arrays = {name: np.zeros(capacity, np.int64) for name in _INT_FIELDS}
        arrays.update(lo=np.zeros((capacity, 3)), hi=np.zeros((capacity, 3)), key=np.zeros((capacity, 3), np.int64))
        arrays.update(grid=np.zeros(capacity, bool), ghost=np.zeros(capacity, bool))
        return arrays

    def __len__(self) -> int:
        return len(self._keys)

    def put(self, key, entry: MeshEntry) -> None:
        """Add `entry` under `key` (replacing any entry there)."""
        self.pop(key)
        row = len(self._keys)
        if row == len(self._arrays["start"]):
            bigger = self._empty(2 * row)
            for name, array in self._arrays.items():
                bigger[name][:row] = array
            self._arrays = bigger
        a = self._arrays
        values = (entry.start, entry.opaque, entry.translucent, entry.slot, entry.naive_faces, entry.culled_faces)
        for name, value in zip(_INT_FIELDS, values):
            a[name][row] = value
        a["lo"][row], a["hi"][row] = entry.lo, entry.hi
        a["grid"][row], a["ghost"][row] = entry.grid, entry.ghost is not None
        a["key"][row] = key if entry.grid else (0, 0, 0)
        self._keys.append(key)
        self._row[key] = row
        self.entries[key] = entry
        self.revision += 1

    def pop(self, key) -> MeshEntry | None:
        entry = self.entries.pop(key, None)
        if entry is None:
            return None
        row, last = self._row.pop(key), len(self._keys) - 1
        if row != last:
            moved = self._keys[last]
            for array in self._arrays.values():
                array[row] = array[last]
            self._keys[row] = moved
            self._row[moved] = row
        self._keys.pop()
        self.revision += 1
        return entry

    def column(self, name: str) -> np.ndarray:
        """One field of every row (a view: read it before the table changes)."""
        return self._arrays[name][: len(self._keys)]

    def keys(self) -> list:
        return list(self._keys)

    def columns(self) -> tuple:
        """The columns `voxedit.kernels.draw_lists.frame_records` takes, in its order (cached per revision)."""
        if self._columns is None or self._columns[0] != self.revision:
            names = ("start", "opaque", "translucent", "slot", "naive", "culled", "ghost", "lo", "hi", "key", "grid")
            self._columns = (self.revision, tuple(self.column(n) for n in names))
        return self._columns[1]


@dataclass
class FramePlan:
    """What one frame draws: the draw records (n, 4) uint32 of its passes, one pass after another as the
    indirect buffer holds them, and how many records each pass has (opaque, blended, ghosts)."""

    records: np.ndarray
    lengths: tuple[int, int, int]

    @classmethod
    def of_passes(cls, *passes: np.ndarray) -> FramePlan:
        return cls(np.concatenate(passes), tuple(len(p) for p in passes))

    @property
    def passes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The records of each pass, in drawing order."""
        solid, blended, _ = self.lengths
        r = self.records
        return r[:solid], r[solid : solid + blended], r[solid + blended :]


def frame_camera(camera: Camera, width: int, height: int) -> Camera:
    """The camera as it draws into a target of this size (the caller's camera is left alone)."""
    return replace(camera, aspect=width / max(1, height))


_NO_PLANES = np.zeros((0, 4))
_NOT_WALKED = (np.zeros((0, 0, 0), np.uint8), np.zeros(3, np.int64))


def plan_frame(
    table: MeshTable,
    planes: np.ndarray | None,
    eye,
    memory: dict | None = None,
    walk: tuple | None = None,
    with_ghosts: bool = True,
) -> tuple[FramePlan, FrameStats]:
    """The draw records and figures of a frame: rows inside the frustum `planes` (None: every row) that the
    occlusion `walk` reached ((grid, key of its first cell) from `ChunkVisibility.walk`; None: no occlusion)
    are drawn, opaque quads in row order, see-through ones and ghosts furthest from `eye` first."""
    reached, reached_lo = walk if walk is not None else _NOT_WALKED
    records, lengths, counts = frame_records(
        *table.columns(),
        _NO_PLANES if planes is None else planes,
        reached,
        reached_lo,
        np.array(eye, np.float64),
        with_ghosts,
    )
    loaded, visible, culled, hidden, naive, culled_faces, quads, ghost_quads = counts.tolist()
    stats = FrameStats(chunks_loaded=loaded, chunks_visible=visible, chunks_culled=culled, chunks_occluded=hidden)
    if memory:
        stats.voxel_bytes, stats.chunks_stored, stats.array_layers = (
            memory["bytes"],
            memory["chunks"],
            memory["array_layers"],
        )
    stats.naive_triangles, stats.culled_triangles, stats.greedy_triangles = 2 * naive, 2 * culled_faces, 2 * quads
    if culled_faces:
        stats.saved_vs_culled = 100.0 * (1 - quads / culled_faces)
    stats.draw_calls = len(records)
    stats.triangles = 2 * (quads + ghost_quads)
    return FramePlan(records, tuple(lengths.tolist())), stats


def per_chunk_plan(table: MeshTable, view_projection: np.ndarray, settings: RenderSettings, eye, walk=None):
    """`plan_frame` as voxedit planned frames before its draw records were built over arrays: dictionaries
    of entries filtered in Python, the frustum test on arrays made from them, sorting by key lists. Kept,
    with the "per_chunk" draw mode, as the bench's baseline of today's path (and as a second opinion on
    `plan_frame` in the tests)."""
    hidden = set()
    if walk is not None:
        reached, lo = walk
        occluded = unreached_rows(table.column("key"), table.column("grid"), reached, lo)
        hidden = {key for key, gone in zip(table.keys(), occluded) if gone}
    rows = [(k, table.entries[k]) for k in table.keys()]  # in row order, as plan_frame draws
    entries = {k: e for k, e in rows if e.ghost is None}
    stats = FrameStats(chunks_loaded=len(entries))
    if entries and settings.frustum_culling:
        planes = frustum_planes(view_projection)
        lo = np.array([e.lo for e in entries.values()], np.float64)
        hi = np.array([e.hi for e in entries.values()], np.float64)
        inside = boxes_in_frustum(planes, lo, hi)
    else:
        inside = np.ones(len(entries), bool)
    framed = {k: e for (k, e), keep in zip(entries.items(), inside) if keep}
    visible = {k: e for k, e in framed.items() if k not in hidden}
    stats.chunks_visible = len(visible)
    stats.chunks_culled = len(entries) - len(framed)
    stats.chunks_occluded = len(framed) - len(visible)
    stats.naive_triangles = 2 * sum(e.naive_faces for e in visible.values())
    stats.culled_triangles = 2 * sum(e.culled_faces for e in visible.values())
    stats.greedy_triangles = 2 * sum(e.quads for e in visible.values())
    if stats.culled_triangles:
        stats.saved_vs_culled = 100.0 * (1 - stats.greedy_triangles / stats.culled_triangles)

    def back_to_front(chosen: dict, keys: list) -> list:
        centres = np.array([np.add(chosen[k].lo, chosen[k].hi) / 2 for k in keys], np.float64).reshape(-1, 3)
        order = np.argsort(-np.sum((centres - np.asarray(eye, float)) ** 2, axis=1), kind="stable")
        return [keys[i] for i in order]

    def records(items) -> np.ndarray:
        return np.array([[6, count, 6 * e.slot, first] for e, first, count in items], np.uint32).reshape(-1, 4)

    ghosts = {k: e for k, e in rows if e.ghost is not None}
    solid = records((e, e.start, e.opaque) for e in visible.values() if e.opaque)
    see_through = [k for k, e in visible.items() if e.translucent]
    blended = records(
        (visible[k], visible[k].start + visible[k].opaque, visible[k].translucent)
        for k in back_to_front(visible, see_through)
    )
    ghost = records((ghosts[k], ghosts[k].start, ghosts[k].quads) for k in back_to_front(ghosts, list(ghosts)))
    stats.draw_calls = len(solid) + len(blended) + len(ghost)
    stats.triangles = 2 * sum(int(r[:, 1].sum()) for r in (solid, blended, ghost))
    return FramePlan.of_passes(solid, blended, ghost), stats
