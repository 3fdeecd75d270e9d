"""The session's feed to its renderers: the world meshed, and streamed around the camera.

Whoever shows the session attaches a renderer (`attach`); from then on the
feed keeps the world meshed for it. A mesh scheduler follows the world's
changes, and finished meshes go out through `feed.events` (`meshes_ready`,
`meshes_removed`, `cleared`, `colors_changed`), which each attached renderer
follows: the feed hands meshes over and asks a renderer nothing but what it
declares (`voxedit.meshing.ChunkRenderer`, whose `gpu_mesher` is None where
it cannot mesh). With the mesher set to "gpu" the scheduler's snapshots wait
in the core's queue (`gpu_queue`), which the window runs a slice of each
frame. While asked to stream, a column streamer generates and lights the
terrain around the camera, coarse far terrain beyond it; a world read lazily
from a file is meshed near the camera only, and its far clean chunks leave
memory past `memory_budget`. The view's fog ends where drawn terrain ends.

The session builds one feed, tells it of each world (`replace_world`) and
of its end (`close`); the feed reads the view's camera and sets its fog.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection
from dataclasses import replace

from psygnal import Signal, SignalGroup

from voxedit.jobs import ColumnStreamer, Executor, GpuMeshQueue, MeshScheduler, StoredChunkStreamer
from voxedit.meshing import ChunkRenderer
from voxedit.session.preferences import MESHERS, Preferences
from voxedit.session.settings import ViewSettings
from voxedit.world import ChunkKey, World, WorldChange

#: far terrain is drawn coarse out to this many times the render distance
FAR_TERRAIN_FACTOR = 3


class FeedEvents(SignalGroup):
    """What the attached renderers follow."""

    meshes_ready = Signal(object)  # list of (key, PackedMesh, origin or None, cell scale)
    meshes_removed = Signal(object)  # list of keys
    snapshots_ready = Signal(object)  # list of MeshRequest: chunks now waiting for the GPU mesher
    cleared = Signal()  # every mesh shown is of a world no longer shown
    colors_changed = Signal(object)  # the palette's colours, (256, 4) RGBA by block id


class MeshFeed:
    """Keeps every attached renderer showing the world around the camera."""

    def __init__(
        self,
        view: ViewSettings,
        executor: Executor,
        pinned: Callable[[], Collection[ChunkKey]],
        stream: bool = False,
        stream_jobs: int = 4,
    ):
        self.events = FeedEvents()
        self.view = view
        view.events.render_distance.connect(self._on_render_distance)
        self.executor = executor
        self.streaming = stream
        self.stream_jobs = stream_jobs
        self.mesh_method = "greedy"
        self.mesher = "cpu"  # or "gpu": renderers that can mesh chunks on the GPU do (culled quads)
        #: a lazily opened world's clean chunks past this many bytes are dropped from memory (evicted)
        self.memory_budget = Preferences.memory_budget_mib * 2**20
        self.world: World | None = None
        self.scheduler: MeshScheduler | None = None
        self.streamer: ColumnStreamer | None = None
        #: meshes the stored chunks near the camera, for a world read lazily from a file (no generator)
        self.stored_streamer: StoredChunkStreamer | None = None
        self.gpu_queue = GpuMeshQueue(lambda key: self.world.chunk_version(key))
        self._pinned = pinned  # chunks that must stay in memory: the document's unsaved ones
        self._renderers: list[ChunkRenderer] = []
        self._followed: World | None = None

    # ---------------------------------------------------------------- world
    def replace_world(self, world: World) -> None:
        """Show `world` from now on: the renderers drop what they showed, and the new world is meshed for them
        (and streamed, if asked to)."""
        self.close()
        self.world = world
        world.events.changed.connect(self._on_world_changed)
        self._followed = world
        self.events.cleared.emit()
        self.events.colors_changed.emit(world.palette.packed_colors())
        if self._renderers:
            self._start_meshing()
        if self.streaming and world.generator is not None:
            self._start_streaming()
        self._update_fog()

    def close(self) -> None:
        """Stop meshing and streaming the world shown (it is being replaced, or the session is going away)."""
        if self.scheduler is not None:
            self.scheduler.close()
            self.scheduler = None
        if self.streamer is not None:
            self.streamer.close()
            self.streamer = None
        self.stored_streamer = None
        self.gpu_queue.clear()
        if self._followed is not None:
            self._followed.events.changed.disconnect(self._on_world_changed)
            self._followed = None

    def _on_world_changed(self, change: WorldChange) -> None:
        # a colour shows from the next frame, with no remesh
        if change.palette and self._renderers:
            self.events.colors_changed.emit(self.world.palette.packed_colors())

    # -------------------------------------------------------------- meshing
    def attach(self, renderer: ChunkRenderer) -> None:
        """Show the world in `renderer` (the Renderer, the NullRenderer): its meshes are made and handed over
        from now on, and it follows world replacements. A renderer already attached is left as it is
        (attached twice, it would get everything twice)."""
        if any(r is renderer for r in self._renderers):
            return
        self._renderers.append(renderer)
        events = self.events
        events.meshes_ready.connect(lambda batch: [renderer.upload(*item) for item in batch])
        events.meshes_removed.connect(renderer.remove)
        events.cleared.connect(renderer.clear)
        events.colors_changed.connect(renderer.set_palette)
        renderer.set_palette(self.world.palette.packed_colors())
        if renderer.gpu_mesher is not None:
            self.gpu_queue.meshers.append(renderer.gpu_mesher)
        if self.scheduler is None:
            self._start_meshing()
        else:
            self._mesh_all()

    def set_mesh_method(self, method: str) -> None:
        """Mesh with "greedy" or "culled" from now on (remeshing everything), e.g. to compare them."""
        self.mesh_method = method
        if self.scheduler is not None:
            self.scheduler.method = method
            self._mesh_all()

    def set_mesher(self, mesher: str) -> None:
        """Mesh on the "cpu" (worker threads, greedy or culled by `mesh_method`) or on the "gpu" (the
        renderers' own meshers, on the main thread a slice of each frame, culled quads; light as on the
        CPU). Remeshes everything. ValueError for another name, or for "gpu" when no attached renderer
        can mesh on the GPU."""
        if mesher not in MESHERS:
            raise ValueError(f"unknown mesher {mesher!r}; use one of {MESHERS}")
        if mesher == "gpu" and self._renderers and all(r.gpu_mesher is None for r in self._renderers):
            raise ValueError("no attached renderer can mesh on the GPU")
        self.mesher = mesher
        if self.scheduler is not None:
            self._route_snapshots()
            self._mesh_all()

    @property
    def meshes_pending(self) -> int:
        """Chunks still being meshed: by the mesh jobs, or waiting for the GPU mesher."""
        return self.gpu_queue.pending + (0 if self.scheduler is None else self.scheduler.pending)

    def _start_meshing(self) -> None:
        self.scheduler = MeshScheduler(self.world, self.executor, self._on_meshes, self.mesh_method)
        self._route_snapshots()
        if self.world.source is not None and self.world.generator is None:
            # read lazily from a file: mesh what is near the camera, not every stored chunk
            self.stored_streamer = StoredChunkStreamer(
                self.world, self.scheduler, self.render_distance, on_drop=self._remove
            )
            self.stored_streamer.update(self.view.camera.x, self.view.camera.z, limit=None)
        else:
            self.scheduler.request(self.world.chunk_keys())

    def _mesh_all(self) -> None:
        if self.stored_streamer is not None:
            self.stored_streamer.reshow()
        else:
            self.scheduler.request(self.world.chunk_keys())

    def _route_snapshots(self) -> None:
        """Where the mesher preference says "gpu", the scheduler's snapshots go to the GPU's queue."""
        self.scheduler.snapshots = self._queue_for_gpu if self.mesher == "gpu" else None

    def _queue_for_gpu(self, requests: list) -> None:
        if self.gpu_queue.meshers:  # without a mesher to run them they would wait for ever
            self.gpu_queue.schedule(requests)
        self.events.snapshots_ready.emit(requests)

    def _on_meshes(self, results: dict) -> None:
        shown = self.stored_streamer.shows if self.stored_streamer is not None else None
        batch = [(key, result.mesh, None, 1) for key, result in results.items() if shown is None or shown(key)]
        if batch:
            self._show(batch)

    def _show(self, batch: list) -> None:
        """Hand meshes over; a chunk's GPU work still waiting is moot now (a mesh delivered is current)."""
        self.gpu_queue.discard(key for key, *_ in batch)
        self.events.meshes_ready.emit(batch)

    def _remove(self, keys: list) -> None:
        """Chunks or far tiles no longer shown: their meshes go, and so does their GPU work still waiting."""
        self.gpu_queue.discard(keys)
        self.events.meshes_removed.emit(keys)

    # ------------------------------------------------------------ streaming
    def _start_streaming(self) -> None:
        # load the compiled kernels on this thread first: numba's first call from two pool threads at once
        # can stall (seen with the cave noise), and a column is a few milliseconds once they are loaded
        self.world.generator.column(0, 0)
        self.streamer = ColumnStreamer(
            self.world,
            self.executor,
            self.render_distance,
            max_jobs=self.stream_jobs,
            on_drop=self._remove,
            lod_distance=FAR_TERRAIN_FACTOR * self.render_distance,
            on_lod=lambda meshes: self._show([(m.key, m.mesh, m.origin, m.scale) for m in meshes]),
        )

    def update(self) -> None:
        """Bring in the terrain (or a file's stored chunks) around the camera and keep the world within its
        memory budget (call a few times a second)."""
        camera = self.view.camera
        if self.streamer is not None:
            yaw = math.radians(camera.yaw)
            self.streamer.update(camera.x, camera.z, (math.sin(yaw), -math.cos(yaw)))
        if self.stored_streamer is not None:
            self.stored_streamer.update(camera.x, camera.z)
        if self.world.source is not None:
            self.world.cache.evict(self.memory_budget, keep=self._pinned())

    @property
    def render_distance(self) -> int:
        """Chunks of full detail around the camera (`view.render_distance`, which the feed follows)."""
        return self.view.render_distance

    def _on_render_distance(self, distance: int) -> None:
        """The streamers are told the new distance; far terrain reaches FAR_TERRAIN_FACTOR times further."""
        if self.stored_streamer is not None:
            self.stored_streamer.set_distance(self.render_distance)
        if self.streamer is not None:
            self.streamer.set_distance(self.render_distance, FAR_TERRAIN_FACTOR * self.render_distance)
        self._update_fog()

    def _update_fog(self) -> None:
        far = self.streamer.lod_distance if self.streamer is not None else self.render_distance
        self.view.render = replace(self.view.render, fog_chunks=float(far))
