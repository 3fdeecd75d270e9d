"""The voxel renderer: chunk meshes on the GPU, culled against the frustum and drawn.

Meshes arrive from the mesh scheduler (`voxedit.jobs`) through
`apply_meshes`; `draw` culls chunks against the culling camera's frustum,
then draws the opaque quads and, blended and back to front, the see-through
ones.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np
import wgpu

from voxedit.blocks import ALPHA, COLORS
from voxedit.camera import Camera, boxes_in_frustum, frustum_planes
from voxedit.render.chunk_store import ORIGIN_STRIDE, ChunkStore
from voxedit.resources import load_shader
from voxedit.world import CHUNK_SIZE, World

DEPTH_FORMAT = wgpu.TextureFormat.depth24plus
SKY = (0.55, 0.74, 0.95)
OVERLAYS = {"none": 0, "quads": 1, "light": 2}
PREVIEW_SHAPES = {"sphere": 1, "cube": 2, "cylinder": 3}


@dataclass
class RenderSettings:
    """What a frame shows; every overlay the View menu toggles."""

    ao: bool = True
    overlay: str = "none"  # none, quads (each merged quad in its own colour), light (light levels)
    wireframe: bool = False
    chunk_borders: bool = False
    frustum_culling: bool = True
    daylight: float = 1.0
    fog_chunks: float = 8.0  # fog ends at this many chunks
    preview: tuple | None = None  # brush preview: (x, y, z, radius, shape name)


@dataclass
class FrameStats:
    chunks_loaded: int = 0
    chunks_visible: int = 0
    chunks_culled: int = 0
    draw_calls: int = 0
    triangles: int = 0
    naive_triangles: int = 0
    culled_triangles: int = 0
    greedy_triangles: int = 0
    saved_vs_culled: float = 0.0
    gpu_mesh_bytes: int = 0
    voxel_bytes: int = 0
    chunks_stored: int = 0
    array_layers: int = 0
    cpu_ms: float = 0.0  # time to record and submit the frame
    frame_ms: float = 0.0  # time since the frame before, set by the window

    def as_dict(self) -> dict:
        return asdict(self)


def _back_to_front(entries: dict, keys, position) -> list:
    """Keys ordered furthest first, so blended surfaces compose correctly."""
    centres = np.array([np.add(entries[k].lo, entries[k].hi) / 2 for k in keys], np.float64).reshape(-1, 3)
    order = np.argsort(-np.sum((centres - position) ** 2, axis=1))
    return [keys[i] for i in order]


def palette_bytes() -> bytes:
    """RGBA per block id as floats (alpha < 1 marks the blended pass)."""
    colors = np.ones((256, 4), np.float32)
    colors[:, :3] = COLORS / 255.0
    colors[:, 3] = ALPHA
    return colors.tobytes()


class Renderer:
    """Draws one World with one device; create it on the thread that owns the device."""

    def __init__(self, device: wgpu.GPUDevice, color_format: str):
        self.device = device
        self.color_format = color_format
        self.world: World | None = None
        self._create_pipelines()
        self.store = ChunkStore(device, self._origin_layout)
        self._depth: wgpu.GPUTexture | None = None
        self._start = time.perf_counter()

    # -------------------------------------------------------------- meshes
    def set_world(self, world: World) -> None:
        """Draw `world` from now on (its meshes arrive through `apply_meshes`)."""
        for key in list(self.store.entries):
            self.store.remove(key)
        self.world = world

    def remove_meshes(self, keys) -> None:
        """Forget the meshes of chunks that were dropped from the world."""
        for key in keys:
            self.store.remove(key)

    def apply_far_meshes(self, meshes) -> None:
        """Upload coarse far-terrain meshes (voxedit.jobs.lod.LodMesh)."""
        for m in meshes:
            self.store.upload(m.key, m.opaque, m.translucent, 0, 0, origin=m.origin, scale=m.scale)

    def apply_meshes(self, results: dict) -> None:
        """Upload a batch of mesh results (key -> MeshResult) together, before the next frame."""
        for key, mesh in results.items():
            self.store.upload(key, mesh.opaque, mesh.translucent, mesh.naive_faces, mesh.culled_faces)

    # ----------------------------------------------------------- pipelines
    def _create_pipelines(self) -> None:
        d = self.device
        module = d.create_shader_module(code=load_shader("voxel"), label="voxel.wgsl")
        uniform = {"type": wgpu.BufferBindingType.uniform}
        stages = wgpu.ShaderStage.VERTEX | wgpu.ShaderStage.FRAGMENT
        frame_layout = d.create_bind_group_layout(
            entries=[
                {"binding": 0, "visibility": stages, "buffer": uniform},
                {"binding": 1, "visibility": stages, "buffer": uniform},
            ]
        )
        self._origin_layout = d.create_bind_group_layout(
            entries=[
                {
                    "binding": 0,
                    "visibility": wgpu.ShaderStage.VERTEX,
                    "buffer": {"type": wgpu.BufferBindingType.uniform, "has_dynamic_offset": True},
                }
            ]
        )
        layout = d.create_pipeline_layout(bind_group_layouts=[frame_layout, self._origin_layout])
        self._frame_buffer = d.create_buffer(size=256, usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        palette = d.create_buffer_with_data(data=palette_bytes(), usage=wgpu.BufferUsage.UNIFORM)
        self._frame_group = d.create_bind_group(
            layout=frame_layout,
            entries=[
                {"binding": 0, "resource": {"buffer": self._frame_buffer, "offset": 0, "size": 256}},
                {"binding": 1, "resource": {"buffer": palette, "offset": 0, "size": 256 * 16}},
            ],
        )
        self._opaque = self._pipeline(layout, module, "fs_opaque", blend=None, depth_write=True)
        blend = {
            "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha", "operation": "add"},
            "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
        }
        self._blended = self._pipeline(layout, module, "fs_translucent", blend=blend, depth_write=False)

    def _pipeline(self, layout, module, fragment_entry, blend, depth_write):
        target = {"format": self.color_format}
        if blend is not None:
            target["blend"] = blend
        return self.device.create_render_pipeline(
            layout=layout,
            vertex={
                "module": module,
                "entry_point": "vs_main",
                "buffers": [
                    {
                        "array_stride": 12,
                        "step_mode": wgpu.VertexStepMode.instance,
                        "attributes": [{"format": wgpu.VertexFormat.uint32x3, "offset": 0, "shader_location": 0}],
                    }
                ],
            },
            primitive={
                "topology": wgpu.PrimitiveTopology.triangle_list,
                "front_face": wgpu.FrontFace.ccw,
                "cull_mode": wgpu.CullMode.back if blend is None else wgpu.CullMode.none,
            },
            depth_stencil={
                "format": DEPTH_FORMAT,
                "depth_write_enabled": depth_write,
                "depth_compare": wgpu.CompareFunction.less,
            },
            multisample=None,
            fragment={"module": module, "entry_point": fragment_entry, "targets": [target]},
        )

    # ---------------------------------------------------------------- draw
    def draw(
        self,
        target: wgpu.GPUTexture,
        camera: Camera,
        settings: RenderSettings,
        cull_camera: Camera | None = None,
    ) -> FrameStats:
        """Render one frame into `target`; `cull_camera` (default `camera`) decides what is visible."""
        started = time.perf_counter()
        width, height = target.size[0], target.size[1]
        camera.aspect = width / max(1, height)
        self._write_frame_uniform(camera, settings)
        visible, stats = self._visible_chunks(cull_camera or camera, settings)
        encoder = self.device.create_command_encoder()
        pass_ = encoder.begin_render_pass(
            color_attachments=[
                {
                    "view": target.create_view(),
                    "clear_value": (*SKY, 1.0),
                    "load_op": wgpu.LoadOp.clear,
                    "store_op": wgpu.StoreOp.store,
                }
            ],
            depth_stencil_attachment={
                "view": self._depth_view(width, height),
                "depth_clear_value": 1.0,
                "depth_load_op": wgpu.LoadOp.clear,
                "depth_store_op": wgpu.StoreOp.store,
            },
        )
        pass_.set_bind_group(0, self._frame_group)
        pass_.set_pipeline(self._opaque)
        for entry in visible.values():
            self._draw_range(pass_, entry, entry.start, entry.opaque, stats)
        pass_.set_pipeline(self._blended)
        for key in _back_to_front(visible, [k for k, e in visible.items() if e.translucent], camera.position):
            entry = visible[key]
            self._draw_range(pass_, entry, entry.start + entry.opaque, entry.translucent, stats)
        pass_.end()
        self.device.queue.submit([encoder.finish()])
        stats.cpu_ms = (time.perf_counter() - started) * 1000
        return stats

    def _draw_range(self, pass_, entry, first, count, stats) -> None:
        if count == 0:
            return
        pass_.set_bind_group(1, self.store.origin_group, [entry.slot * ORIGIN_STRIDE])
        pass_.set_vertex_buffer(0, self.store.quad_buffer, first * 12, count * 12)
        pass_.draw(6, count)
        stats.draw_calls += 1
        stats.triangles += 2 * count

    def _visible_chunks(self, camera: Camera, settings: RenderSettings):
        entries = self.store.entries
        stats = FrameStats(chunks_loaded=len(entries), gpu_mesh_bytes=self.store.gpu_bytes)
        if self.world is not None:
            memory = self.world.memory_stats()
            stats.voxel_bytes, stats.chunks_stored, stats.array_layers = (
                memory["bytes"],
                memory["chunks"],
                memory["array_layers"],
            )
        if not entries:
            return {}, stats
        if settings.frustum_culling:
            planes = frustum_planes(camera.view_projection())
            lo = np.array([e.lo for e in entries.values()], np.float64)
            hi = np.array([e.hi for e in entries.values()], np.float64)
            inside = boxes_in_frustum(planes, lo, hi)
        else:
            inside = np.ones(len(entries), bool)
        visible = {k: e for (k, e), keep in zip(entries.items(), inside) if keep}
        stats.chunks_visible = len(visible)
        stats.chunks_culled = len(entries) - len(visible)
        stats.naive_triangles = 2 * sum(e.naive_faces for e in visible.values())
        stats.culled_triangles = 2 * sum(e.culled_faces for e in visible.values())
        stats.greedy_triangles = 2 * sum(e.quads for e in visible.values())
        if stats.culled_triangles:
            stats.saved_vs_culled = 100.0 * (1 - stats.greedy_triangles / stats.culled_triangles)
        return visible, stats

    def _write_frame_uniform(self, camera: Camera, settings: RenderSettings) -> None:
        data = np.zeros(64, np.float32)
        data[0:16] = camera.view_projection().T.astype(np.float32).ravel()
        data[16:20] = (camera.x, camera.y, camera.z, time.perf_counter() - self._start)
        data[20:24] = (*SKY, 1.0)
        fog_end = settings.fog_chunks * CHUNK_SIZE
        data[24:28] = (fog_end * 0.55, fog_end, settings.daylight, 0.0)
        flags = np.array(
            [settings.ao, OVERLAYS[settings.overlay], settings.wireframe, settings.chunk_borders], np.uint32
        )
        data[28:32] = flags.view(np.float32)
        if settings.preview is not None:
            x, y, z, radius, shape = settings.preview
            data[32:36] = (x, y, z, radius)
            data[36:40] = np.array([PREVIEW_SHAPES[shape], 0, 0, 0], np.uint32).view(np.float32)
        self.device.queue.write_buffer(self._frame_buffer, 0, data)

    def _depth_view(self, width: int, height: int):
        if self._depth is None or self._depth.size[:2] != (width, height):
            self._depth = self.device.create_texture(
                size=(width, height, 1), format=DEPTH_FORMAT, usage=wgpu.TextureUsage.RENDER_ATTACHMENT
            )
        return self._depth.create_view()
