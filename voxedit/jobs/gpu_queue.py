"""Chunks waiting for a renderer's GPU mesher: the queue, its order, its staleness rule and its share of a frame.

The GPU meshes on the thread that owns the device, between frames, so its
work cannot go to the pool as the CPU's mesh jobs do; it waits here, in the
core, as vengi's MeshState keeps `scheduleRegionExtraction` and
`runScheduledExtractions(maxExtraction)` while its renderer only takes
finished meshes. The scheduler's culled requests (`MeshScheduler.snapshots`)
wait oldest first; a newer request of a waiting chunk takes the older one's
place, so an edited chunk keeps its turn. A request is stale, and skipped,
once its chunk's version (the world's generation counter of a chunk) moved
on since the snapshot; the feed drops the requests of chunks whose mesh was
delivered meanwhile, or removed, and all of them when another world is shown.

Each frame the window asks `frame_budget_ms` how long to spend and `run`
meshes that long, one chunk at least, through every attached renderer's
`gpu_mesher` (`voxedit.meshing.ChunkMesher`), so a remesh of the whole world
shows chunk by chunk while the window answers.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from time import perf_counter as clock

from voxedit.jobs.mesh_jobs import MeshRequest
from voxedit.meshing import ChunkMesher, Snapshot
from voxedit.world import ChunkKey

#: of each frame, at least, for the chunks waiting for the GPU mesher
MESH_BUDGET_MS = 8.0


class GpuMeshQueue:
    """Chunks to mesh on the GPU, in order, until each renderer's mesher has shown them."""

    def __init__(self, current_version: Callable[[ChunkKey], int]):
        #: the attached renderers' GPU meshers: each waiting chunk is meshed by all of them
        self.meshers: list[ChunkMesher] = []
        self._current_version = current_version
        self._waiting: dict[ChunkKey, MeshRequest] = {}  # in the order asked; a dict keeps a key's place

    @property
    def pending(self) -> int:
        """Chunks waiting for the GPU mesher."""
        return len(self._waiting)

    def schedule(self, requests: Iterable[MeshRequest]) -> None:
        """Mesh these snapshots on the GPU; a newer request of a waiting chunk replaces the older in its place."""
        for request in requests:
            self._waiting[request.key] = request

    def discard(self, keys: Iterable[ChunkKey]) -> None:
        """Drop the waiting work of these chunks: a mesh delivered is current, a chunk removed is not shown."""
        for key in keys:
            self._waiting.pop(key, None)

    def clear(self) -> None:
        """Drop every waiting chunk (another world is shown)."""
        self._waiting.clear()

    @staticmethod
    def frame_budget_ms(last_frame_ms: float) -> float:
        """The slice of a frame for the waiting chunks: a fixed 8 ms, or half the last frame's time where frames
        are slow anyway (a software adapter), so a full remesh still moves on."""
        return max(MESH_BUDGET_MS, 0.5 * last_frame_ms)

    def run(self, budget_ms: float | None = None) -> int:
        """Mesh waiting chunks, oldest first, until `budget_ms` is spent (one chunk at least; None: all of them);
        returns how many are left. Call it on the thread that owns the renderers."""
        started = clock()
        while self._waiting:
            request = self._waiting.pop(next(iter(self._waiting)))
            if self._current_version(request.key) != request.version:
                continue  # the chunk changed since, and its newer mesh came another way (an empty one, say)
            snapshot = Snapshot(request.blocks, request.light)
            for mesher in self.meshers:
                mesher.mesh_chunk(request.key, snapshot, request.tables)
            if budget_ms is not None and (clock() - started) * 1000 >= budget_ms:
                break
        return len(self._waiting)
