"""The voxel renderer: meshes on the GPU, culled and drawn with one indirect draw per pass.

Its interface is upload (a mesh under a key), remove (keys), draw (a frame
into a target texture) and pick (the world point under a pixel of the last
frame), the core's `voxedit.meshing.ChunkRenderer`; its `gpu_mesher` meshes
a chunk's snapshot with the compute shader straight into the chunk store,
one chunk at a time as the core's queue (`voxedit.jobs.gpu_queue`) asks.
`draw` culls meshes against the culling camera's frustum, builds
the frame's draw records (`voxedit.render.frame`) and draws, in one render
pass, the opaque quads, then blended and back to front the see-through ones,
then ghosts and overlay lines: each of the three with one
`multi_draw_indirect` over one indirect buffer of records. The records'
first instance is the mesh's origin slot, which needs the device feature
"indirect-first-instance"; without it the renderer issues the same records
as one `draw` each (`draw_mode` "direct", also the bench's baseline). It
knows no world: memory figures for the stats come in from the caller.
"""

from __future__ import annotations

import struct
from time import perf_counter as clock

import numpy as np
import wgpu
from wgpu.backends.wgpu_native.extras import multi_draw_indirect

from voxedit.blocks import PaletteTables
from voxedit.camera import Camera, frustum_planes
from voxedit.kernels.draw_lists import frame_matrices
from voxedit.meshing import ChunkMesher, PackedMesh, Snapshot, chunk_connectivity
from voxedit.render.chunk_store import QUAD_BYTES, SLOT_BYTES, ChunkStore
from voxedit.render.frame import FramePlan, FrameStats, is_chunk_key, palette_colors, per_chunk_plan, plan_frame
from voxedit.render.gpu_mesher import GpuMesher
from voxedit.render.occlusion import ChunkVisibility
from voxedit.render.pipelines import DEPTH_FORMAT, PICK_FORMAT, create_pipelines, frame_uniform
from voxedit.render_settings import OVERLAYS, PREVIEW_SHAPES, RenderSettings
from voxedit.world import CHUNK_SIZE

SKY = (0.55, 0.74, 0.95)
RECORD_BYTES = 16
#: struct Frame of voxel.wgsl: view_proj, camera, sky, fog, flags (u32), preview, preview_shape (u32), tint, rays,
#: viewport; 256 bytes with the padding at the end
_FRAME = struct.Struct("<16f4f4f4f4I4f4I4f12f4f16x")


def _pixel_window(x: float, y: float, width: int, height: int) -> np.ndarray:
    """The clip-space transform that makes pixel (x, y) of a width x height view fill the whole view."""
    cx, cy = 2 * (int(x) + 0.5) / width - 1, 1 - 2 * (int(y) + 0.5) / height
    window = np.eye(4)
    window[0, 0], window[0, 3] = width, -width * cx
    window[1, 1], window[1, 3] = height, -height * cy
    return window


def camera_matrices(camera: Camera, width: int, height: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(view projection, frustum planes, pixel rays) of `camera` drawing into a width x height target (its
    own aspect is ignored); see `voxedit.kernels.draw_lists.frame_matrices`."""
    c = camera
    return frame_matrices(c.x, c.y, c.z, c.yaw, c.pitch, c.fov, width / max(1, height), c.near, c.far, width, height)


def available_draw_modes(device: wgpu.GPUDevice) -> tuple[str, ...]:
    """The draw modes this device supports (see `Renderer`)."""
    modes = ["direct"]
    if "indirect-first-instance" in device.features:
        modes.insert(0, "indirect")
    if SLOT_BYTES % device.limits["min-storage-buffer-offset-alignment"] == 0:
        modes.append("per_chunk")
    return tuple(modes)


class _RecordBuffer:
    """The frame's indirect buffer: the records of every pass one after the other, grown to fit and written
    once a frame; each pass draws its segment with one multi-draw."""

    def __init__(self, device: wgpu.GPUDevice):
        self._device = device
        self._buffer: wgpu.GPUBuffer | None = None
        self._written: np.ndarray | None = None

    def write(self, plan: FramePlan) -> tuple[wgpu.GPUBuffer | None, list[int]]:
        """The buffer and the byte offset of each pass's records in it."""
        solid, blended, _ = plan.lengths
        offsets = [0, solid * RECORD_BYTES, (solid + blended) * RECORD_BYTES]
        data = plan.records
        if not len(data):
            return None, offsets
        if self._buffer is None or self._buffer.size < data.nbytes:
            usage = wgpu.BufferUsage.INDIRECT | wgpu.BufferUsage.COPY_DST
            size = max(1024 * RECORD_BYTES, 1 << (data.nbytes - 1).bit_length())
            self._buffer = self._device.create_buffer(size=size, usage=usage, label="draw records")
            self._written = None
        if self._written is None or not np.array_equal(self._written, data):  # a still camera: the same records
            self._device.queue.write_buffer(self._buffer, 0, data)
            self._written = data
        return self._buffer, offsets


class Renderer:
    """Draws uploaded meshes with one device; create and use it on the thread that owns the device.

    `draw_mode` is "indirect" (one multi-draw per pass; needs "indirect-first-instance"), "direct"
    (one draw call per record, the path without the feature) or "per_chunk": the path before indirect
    draws, kept as the bench's baseline, which binds each mesh's origin slot with a dynamic offset and its
    quads as a vertex-buffer range before each draw (it needs storage offsets of SLOT_BYTES).
    """

    def __init__(self, device: wgpu.GPUDevice, color_format: str, draw_mode: str | None = None):
        self.device = device
        self.color_format = color_format
        self._modes = available_draw_modes(device)
        self.draw_mode = draw_mode or self._modes[0]
        self.pipelines = create_pipelines(device, color_format)
        self.store = ChunkStore(device, self.pipelines.store_layout)
        self.visibility = ChunkVisibility()
        self._frame_buffer, self._frame_group = frame_uniform(device, self.pipelines)
        self._pick_buffer, self._pick_group = frame_uniform(device, self.pipelines)
        self._frame_records, self._pick_records = _RecordBuffer(device), _RecordBuffer(device)
        usage = wgpu.TextureUsage.RENDER_ATTACHMENT
        self._pick_target = device.create_texture(
            size=(1, 1, 1), format=PICK_FORMAT, usage=usage | wgpu.TextureUsage.COPY_SRC
        )
        self._pick_depth = device.create_texture(size=(1, 1, 1), format=DEPTH_FORMAT, usage=usage)
        self._depth: tuple | None = None  # (size, texture, view)
        self._last_frame: tuple | None = None  # (camera, settings, width, height, time): what `pick` looks at
        self._line_buffer: wgpu.GPUBuffer | None = None
        self._line_count = 0
        self._start = clock()
        self.gpu_mesher: ChunkMesher = GpuChunkMesher(device, self.store, self.visibility)
        self._recorded = 0.0  # when the last pass was recorded, before its submit
        self._written: dict = {}  # id(uniform buffer) -> the bytes last written to it
        self._target_view: tuple | None = None  # (texture, its view): off-screen targets are drawn into again

    @property
    def draw_mode(self) -> str:
        return self._draw_mode

    @draw_mode.setter
    def draw_mode(self, mode: str) -> None:
        if mode not in self._modes:
            raise ValueError(f"draw mode {mode!r} is not available here; use one of {self._modes}")
        self._draw_mode = mode

    # -------------------------------------------------------------- meshes
    def set_palette(self, colors: np.ndarray) -> None:
        """Draw block ids in these colours from the next frame on: (256, 4) float32 RGBA by id, as
        `Palette.packed_colors` gives them (alpha below 1 draws blended). No mesh changes."""
        self.device.queue.write_buffer(self.pipelines.palette, 0, palette_colors(colors))

    def upload(self, key, mesh: PackedMesh, origin=None, scale: int = 1, ghost=None) -> None:
        """Show `mesh` under `key` from the next frame on, replacing what was there (see ChunkStore.upload)."""
        self.store.upload(key, mesh, origin, scale, ghost)
        if ghost is None and origin is None and is_chunk_key(key):
            self.visibility.set(key, mesh.connectivity)

    def set_lines(self, segments: np.ndarray, colors: np.ndarray) -> None:
        """Overlay lines from the next frame on, replacing the last ones: `segments` (n, 2, 3) world points,
        `colors` (n, 4) RGBA 0..1. Where the world hides them they are drawn faint."""
        vertices = np.empty((len(segments), 2, 7), np.float32)
        vertices[:, :, :3] = segments
        vertices[:, :, 3:] = np.asarray(colors, np.float32)[:, None, :]
        self._line_count = 2 * len(segments)
        if not len(segments):
            return
        data = vertices.reshape(-1)
        if self._line_buffer is None or self._line_buffer.size < data.nbytes:
            usage = wgpu.BufferUsage.VERTEX | wgpu.BufferUsage.COPY_DST
            self._line_buffer = self.device.create_buffer(size=max(4096, 2 * data.nbytes), usage=usage)
        self.device.queue.write_buffer(self._line_buffer, 0, data)

    def remove(self, keys) -> None:
        """Forget the meshes of these keys (chunks dropped from the world, far tiles given way)."""
        for key in keys:
            self.store.remove(key)
            self.visibility.discard(key)

    def clear(self) -> None:
        """Forget every mesh (another world is about to be shown)."""
        self.remove(list(self.store.entries))
        self.visibility.clear()

    # ---------------------------------------------------------------- draw
    def draw(
        self,
        target: wgpu.GPUTexture,
        camera: Camera,
        settings: RenderSettings,
        cull_camera: Camera | None = None,
        memory: dict | None = None,
        time: float | None = None,
    ) -> FrameStats:
        """Render one frame into `target`; `cull_camera` (default `camera`) decides what is visible,
        `memory` (World.memory_stats) is reported in the stats as it comes, and `time` (seconds) sets the
        water's ripple (default: the wall clock since the renderer was made; pass one for repeatable frames)."""
        started = clock()
        width, height = target.size[0], target.size[1]
        projection, planes, rays = camera_matrices(camera, width, height)
        cull, cull_planes = camera, planes
        if cull_camera is not None:
            cull, cull_planes = cull_camera, camera_matrices(cull_camera, width, height)[1]
        table = self.store.table
        walked = clock()
        walk = self.visibility.walk((cull.x, cull.y, cull.z), cull_planes, settings)
        walk_ms = (clock() - walked) * 1000
        eye = (camera.x, camera.y, camera.z)
        if self.draw_mode == "per_chunk":
            cull_projection = projection if cull_camera is None else camera_matrices(cull_camera, width, height)[0]
            plan, stats = per_chunk_plan(table, cull_projection, settings, eye, walk)
        else:
            plan, stats = plan_frame(table, cull_planes if settings.frustum_culling else None, eye, memory, walk)
        stats.walk_ms = walk_ms
        stats.gpu_mesh_bytes = self.store.gpu_bytes
        time_now = time if time is not None else clock() - self._start
        self._write_frame_uniform(self._frame_buffer, projection, rays, camera, settings, time_now, (width, height))
        if self._target_view is None or self._target_view[0] is not target:
            self._target_view = (target, target.create_view())
        views = (self._target_view[1], self._depth_view(width, height))
        p = self.pipelines
        stats.api_draw_calls = self._draw_passes(
            views, (*SKY, 1.0), self._frame_group, (p.opaque, p.blended, p.ghost), plan, self._frame_records
        )
        self._last_frame = (camera, settings, width, height, time_now, projection, rays)
        stats.cpu_ms = (self._recorded - started) * 1000
        stats.submit_ms = (clock() - self._recorded) * 1000
        return stats

    def _draw_passes(self, views, clear, frame_group, pipelines, plan: FramePlan, record_buffers) -> int:
        """Record and submit one render pass: the opaque quads, then the see-through ones back to front, then
        the ghosts and the overlay lines (when there are ghost pipelines); returns the API draw calls."""
        indirect = self.draw_mode == "indirect"
        buffer, offsets = record_buffers.write(plan) if indirect else (None, None)
        encoder = self.device.create_command_encoder()
        pass_ = encoder.begin_render_pass(
            color_attachments=[
                {"view": views[0], "clear_value": clear, "load_op": wgpu.LoadOp.clear, "store_op": wgpu.StoreOp.store}
            ],
            depth_stencil_attachment={
                "view": views[1],
                "depth_clear_value": 1.0,
                "depth_load_op": wgpu.LoadOp.clear,
                "depth_store_op": wgpu.StoreOp.store,
            },
        )
        pass_.set_bind_group(0, frame_group)
        pass_.set_bind_group(1, self.store.group, [0])
        pass_.set_vertex_buffer(0, self.store.quad_buffer)
        calls = 0
        for i, (pipeline, count) in enumerate(zip(pipelines, plan.lengths)):
            if not count:
                continue
            pass_.set_pipeline(pipeline)
            if indirect:
                multi_draw_indirect(pass_, buffer, offset=offsets[i], count=count)
                calls += 1
            elif self.draw_mode == "direct":
                for vertices, instances, first_vertex, first_instance in plan.passes[i].tolist():
                    pass_.draw(vertices, instances, first_vertex, first_instance)
                calls += count
            else:
                self._draw_per_chunk(pass_, plan.passes[i])
                calls += count
        if len(pipelines) > 2 and self._line_count:
            pass_.set_vertex_buffer(0, self._line_buffer, 0, self._line_count * 28)
            for pipeline in (self.pipelines.lines, self.pipelines.hidden_lines):
                pass_.set_pipeline(pipeline)
                pass_.draw(self._line_count)
                calls += 1
        pass_.end()
        commands = encoder.finish()
        self._recorded = clock()
        self.device.queue.submit([commands])
        return calls

    def _draw_per_chunk(self, pass_, records: np.ndarray) -> None:
        """Today's path before indirect draws: per mesh, bind its origin slot and its quads, then draw."""
        quads, group = self.store.quad_buffer, self.store.slot_group
        for _, count, first_vertex, first in records.tolist():
            pass_.set_bind_group(1, group, [first_vertex // 6 * SLOT_BYTES])
            pass_.set_vertex_buffer(0, quads, first * QUAD_BYTES, count * QUAD_BYTES)
            pass_.draw(6, count)

    def pick(self, x: float, y: float) -> tuple[float, float, float] | None:
        """The world point of the nearest surface drawn at pixel (x, y) of the last frame; None over the sky.

        The meshes under that one pixel are drawn again through a frustum one
        pixel wide into a 1 x 1 target that keeps the world position, so it
        sees what the frame showed, far terrain included, at the cost of the
        few chunks along the ray.
        """
        if self._last_frame is None:
            return None
        camera, settings, width, height, time_now, projection, rays = self._last_frame
        if not (0 <= x < width and 0 <= y < height):
            return None
        view_projection = _pixel_window(x, y, width, height) @ projection
        table = self.store.table
        planes = frustum_planes(view_projection)
        eye = (camera.x, camera.y, camera.z)
        plan, _ = plan_frame(table, planes if settings.frustum_culling else None, eye, with_ghosts=False)
        rays = rays.copy()
        rays[2] += rays[0] * int(x) + rays[1] * int(y)  # the one-pixel target stands for pixel (x, y)
        self._write_frame_uniform(self._pick_buffer, view_projection, rays, camera, settings, time_now, (1, 1))
        views = (self._pick_target.create_view(), self._pick_depth.create_view())
        pipelines = (self.pipelines.pick_opaque, self.pipelines.pick_blended)
        self._draw_passes(views, (0.0, 0.0, 0.0, 0.0), self._pick_group, pipelines, plan, self._pick_records)
        data = self.device.queue.read_texture(
            {"texture": self._pick_target, "origin": (0, 0, 0), "mip_level": 0},
            {"offset": 0, "bytes_per_row": 16, "rows_per_image": 1},
            (1, 1, 1),
        )
        words = np.frombuffer(data, np.uint32)[:4]
        return None if words[3] == 0 else tuple(float(v) for v in words[:3].view(np.float32))

    def _write_frame_uniform(self, buffer, view_projection, rays, camera: Camera, settings, seconds, target_size):
        """The uniform of a pass (struct Frame of voxel.wgsl): its view projection and pixel rays, the target's
        size in pixels (a pixel's size sets how far quads overlap), and `seconds`, the water's phase. Packed
        with one struct.pack: a frame's CPU time is counted in microseconds."""
        fog_end = settings.fog_chunks * CHUNK_SIZE
        flags = (
            int(settings.ao),
            OVERLAYS.index(settings.overlay),
            int(settings.wireframe),
            int(settings.chunk_borders),
        )
        preview, shape, tint = (0.0, 0.0, 0.0, 0.0), 0, (0.0, 0.0, 0.0)
        if settings.preview is not None:
            x, y, z, radius, shape_name, tint = settings.preview
            preview, shape = (x, y, z, radius), PREVIEW_SHAPES.index(shape_name) + 1
        data = _FRAME.pack(
            *view_projection.T.ravel().tolist(),
            camera.x, camera.y, camera.z, seconds,
            *SKY, 1.0,
            fog_end * 0.55, fog_end, settings.daylight, 0.0,
            *flags,
            *preview,
            shape, 0, 0, 0,
            *tint, 1.0,
            *rays.ravel().tolist(),
            *target_size, 0.0, 0.0,
        )  # fmt: skip
        if self._written.get(id(buffer)) != data:  # write only what changed (a still camera, frame after frame)
            self.device.queue.write_buffer(buffer, 0, data)
            self._written[id(buffer)] = data

    def _depth_view(self, width: int, height: int):
        if self._depth is None or self._depth[0] != (width, height):
            texture = self.device.create_texture(
                size=(width, height, 1), format=DEPTH_FORMAT, usage=wgpu.TextureUsage.RENDER_ATTACHMENT
            )
            self._depth = ((width, height), texture, texture.create_view())
        return self._depth[2]


class GpuChunkMesher:
    """The renderer's meshing of world chunks on the GPU (a `voxedit.meshing.ChunkMesher`).

    The compute mesher (`voxedit.render.gpu_mesher`: culled quads with AO and
    each corner's light from the uploaded light), made when first asked,
    leaves the quads on the GPU; only their two counts come back, to size the
    chunk's range in the store, and the quads are copied there on the GPU.
    The face connectivity is worked out here on the CPU. Use it on the thread
    that owns the device.
    """

    def __init__(self, device: wgpu.GPUDevice, store: ChunkStore, visibility: ChunkVisibility):
        self._device = device
        self._store = store
        self._visibility = visibility
        self._mesher: GpuMesher | None = None

    def mesh_chunk(self, key, snapshot: Snapshot, tables: PaletteTables) -> None:
        if self._mesher is None:
            self._mesher = GpuMesher(self._device)
        blocks = snapshot.blocks
        mesh = self._mesher.mesh_padded(blocks, CHUNK_SIZE, snapshot.light, tables=tables)
        naive = 6 * int(np.count_nonzero(blocks[1:-1, 1:-1, 1 : CHUNK_SIZE + 1]))
        self._store.copy_mesh(key, (mesh.opaque, mesh.opaque_count), (mesh.blended, mesh.blended_count), naive)
        self._visibility.set(key, chunk_connectivity(blocks, tables.opaque))
