"""A renderer without a GPU: the renderer's interface (`voxedit.meshing.ChunkRenderer`: upload, remove,
draw, pick, and a stand-in for the GPU mesher), for tests of sessions, scheduling and tools on machines with
no adapter."""

from __future__ import annotations

import numpy as np

from voxedit.blocks import BUILTIN, PaletteTables
from voxedit.camera import Camera, frustum_planes
from voxedit.meshing import ChunkMesher, PackedMesh, Snapshot, mesh
from voxedit.render.frame import (
    FrameStats,
    MeshEntry,
    MeshTable,
    frame_camera,
    is_chunk_key,
    palette_colors,
    plan_frame,
)
from voxedit.render.occlusion import ChunkVisibility
from voxedit.render_settings import RenderSettings


class NullRenderer:
    """Keeps what it is given and counts what a frame would draw, as the real renderer does (in its
    indirect draw mode: one API call per pass that draws anything)."""

    def __init__(self, size: tuple[int, int] = (640, 360)):
        self.size = size
        self.meshes: dict = {}
        self.table = MeshTable()
        self.visibility = ChunkVisibility()
        self.uploads = 0
        self.lines = (np.zeros((0, 2, 3)), np.zeros((0, 4)))
        self.palette = BUILTIN.packed_colors().copy()  # what the renderer's palette buffer would hold
        self.gpu_mesher: ChunkMesher = CpuChunkMesher(self)

    @property
    def entries(self) -> dict:
        return self.table.entries

    def upload(self, key, mesh: PackedMesh, origin=None, scale: int = 1, ghost=None) -> None:
        self.remove([key])
        self.uploads += 1
        if mesh.quads:
            self.meshes[key] = mesh
            self.table.put(key, MeshEntry.of(key, mesh, 0, 0, origin, scale, ghost))
        if ghost is None and origin is None and is_chunk_key(key):
            self.visibility.set(key, mesh.connectivity)

    def set_palette(self, colors: np.ndarray) -> None:
        self.palette = palette_colors(colors).copy()

    def set_lines(self, segments: np.ndarray, colors: np.ndarray) -> None:
        self.lines = (np.asarray(segments), np.asarray(colors))

    def remove(self, keys) -> None:
        for key in keys:
            self.meshes.pop(key, None)
            self.table.pop(key)
            self.visibility.discard(key)

    def clear(self) -> None:
        self.remove(list(self.entries))
        self.visibility.clear()

    def draw(
        self,
        target=None,
        camera: Camera | None = None,
        settings: RenderSettings | None = None,
        cull_camera: Camera | None = None,
        memory: dict | None = None,
        time: float | None = None,
    ) -> FrameStats:
        camera = frame_camera(camera or Camera(), *self.size)
        cull = camera if cull_camera is None else frame_camera(cull_camera, *self.size)
        settings = settings or RenderSettings()
        planes = frustum_planes(cull.view_projection())
        walk = self.visibility.walk((cull.x, cull.y, cull.z), planes, settings)
        plan, stats = plan_frame(
            self.table, planes if settings.frustum_culling else None, camera.position, memory, walk
        )
        stats.api_draw_calls = sum(1 for count in plan.lengths if count) + 2 * (len(self.lines[0]) > 0)
        return stats

    def pick(self, x: float, y: float):
        """Nothing is drawn, so nothing is under a pixel."""
        return None


class CpuChunkMesher:
    """The null renderer's stand-in for the GPU mesher: the same culled, lit quads, meshed on the CPU."""

    def __init__(self, renderer: NullRenderer):
        self._renderer = renderer

    def mesh_chunk(self, key, snapshot: Snapshot, tables: PaletteTables) -> None:
        self._renderer.upload(key, mesh(snapshot, "culled", tables))
