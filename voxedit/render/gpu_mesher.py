"""Culled meshing in a compute shader: `shaders/mesh_culled.wgsl`.

`GpuMesher` holds the pipeline and its buffers, made once per device and
reused (creating buffers per call costs more than meshing a chunk on the
CPU). `GpuMesher.mesh_padded` takes a padded box as `pad_box` or
`World.padded_chunk` lay it out, border cells included (air or the real
neighbours), and leaves packed quads on the GPU in two streams, the opaque
pass and the blended pass, each with a draw-indirect record holding its
count; the renderer can draw them where they are. `mesh_voxels_gpu` is the
GPU twin of `voxedit.meshing.mesh_voxels(voxels, "culled")`: the same records
(in another order), read back and unpacked.

The quads are those of `voxedit.meshing.packing` (12 bytes, light in word 2), with
bit 5 of x, y and z in bits 29, 30 and 31 of word 0 so that boxes of up to
64 a side fit; in a 32-cell chunk those bits are zero and the words are
exactly what `pack_quads` makes. Given the box's padded light (the world's
flood-filled light, uploaded with the blocks), the pass works out each
corner's smooth light as the CPU mesher does; without, word 2 holds a
constant (full sun by default).

Three passes: one meshes every cell, its opaque quads written wherever an
atomic counter says (their order does not matter), and counts each blended
cell's faces; one turns those counts into offsets; one writes the blended
quads there, so that they come out in cell order, the same every run (they
blend in the order they are drawn). Lit and unlit meshing are two pipelines
(a pipeline constant): on llvmpipe an untaken branch costs as if taken.

The mesher is not thread-safe and its output buffers are overwritten by the
next call: use it on the thread that owns the device, and copy what must last.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import wgpu

from voxedit.blocks import BUILTIN, PaletteTables
from voxedit.meshing import MAX_SIDE, QUAD_DTYPE, WORDS_PER_QUAD, method_code, padded_voxels
from voxedit.render.gpu import get_device
from voxedit.resources import load_shader

WORKGROUP = 64  # @workgroup_size of mesh_culled.wgsl
QUAD_BYTES = 4 * WORDS_PER_QUAD
FULL_SUN = 0xFFFF  # light word: sun 15 at all four corners, no block light
ARGS_BYTES = 32  # two draw-indirect records: [6, count, 0, 0] for the opaque pass, then the blended one
_PARAMS_BYTES = 112
_MIN_QUADS = 1 << 12


@dataclass(frozen=True)
class GpuMesh:
    """Where one meshed box lies on the GPU (the mesher's buffers, valid until its next call).

    `opaque` and `blended` hold packed quads from byte 0, bound as storage and
    usable as vertex buffers; `args` holds the draw-indirect records of both
    (`draw_indirect(args, 0)` and `draw_indirect(args, 16)`).
    """

    opaque: wgpu.GPUBuffer
    blended: wgpu.GPUBuffer
    args: wgpu.GPUBuffer
    opaque_count: int
    blended_count: int


class GpuMesher:
    """The culled compute mesher of one device."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        module = device.create_shader_module(code=load_shader("mesh_culled"), label="mesh_culled.wgsl")
        self._layout = device.create_bind_group_layout(entries=_layout_entries())
        layout = device.create_pipeline_layout(bind_group_layouts=[self._layout])

        def passes(lit: bool) -> list:
            stage = {"module": module, "constants": {"LIT": int(lit)}}
            return [
                device.create_compute_pipeline(layout=layout, compute={**stage, "entry_point": name}, label=name)
                for name in ("mesh_cells", "scan_counts", "emit_blended")
            ]

        self._passes = {False: passes(False), True: passes(True)}  # unlit, lit from the uploaded light
        usage = wgpu.BufferUsage
        self._params = device.create_buffer(size=_PARAMS_BYTES, usage=usage.UNIFORM | usage.COPY_DST)
        self._args = device.create_buffer(
            size=ARGS_BYTES, usage=usage.STORAGE | usage.INDIRECT | usage.COPY_SRC | usage.COPY_DST, label="mesh args"
        )
        self._args_read = device.create_buffer(size=ARGS_BYTES, usage=usage.MAP_READ | usage.COPY_DST)
        self._args_reset = device.create_buffer_with_data(
            data=np.array([6, 0, 0, 0, 6, 0, 0, 0], np.uint32), usage=usage.COPY_SRC
        )
        self._voxels: wgpu.GPUBuffer | None = None
        self._lights: wgpu.GPUBuffer | None = None
        self._counts: wgpu.GPUBuffer | None = None  # per cell: blended faces, then their offsets
        self._streams: tuple[wgpu.GPUBuffer, wgpu.GPUBuffer] | None = None
        self._capacity = 0  # quads per stream
        self._staging: wgpu.GPUBuffer | None = None
        self._group: wgpu.GPUBindGroup | None = None

    # ------------------------------------------------------------- meshing
    def mesh_padded(
        self,
        padded: np.ndarray,
        nz: int,
        light: np.ndarray | None = None,
        light_word: int = FULL_SUN,
        tables: PaletteTables | None = None,
    ) -> GpuMesh:
        """Mesh the box inside `padded` (uint8 [x, y, z], laid out by `padded_shape`,
        the box at [1, n + 1) on each axis, `nz` its real depth) into the mesher's
        output buffers, and read back the two quad counts (32 bytes). With `light`
        (the same layout, sun << 4 | block light: `World.padded_chunk`'s second
        array) each corner gets its smooth light as `voxedit.meshing.mesh_snapshot`
        gives it; without, word 2 of every quad is `light_word`. Opacity and the blended pass come from
        `tables`, the world's palette's (the built-in one's by default)."""
        nx, ny = _check_padded(padded, nz)
        if light is not None and light.shape != padded.shape:
            raise ValueError(f"light of shape {light.shape} does not match the padded box {padded.shape}")
        cells = nx * ny * nz
        self._reserve(padded.nbytes, 6 * cells)
        queue = self.device.queue
        queue.write_buffer(self._voxels, 0, _word_aligned(padded))
        if light is not None:
            queue.write_buffer(self._lights, 0, _word_aligned(light))
        tables = BUILTIN.tables if tables is None else tables
        params = self._params_bytes(padded.shape, nz, light_word, tables)
        queue.write_buffer(self._params, 0, params)
        encoder = self.device.create_command_encoder()
        encoder.copy_buffer_to_buffer(self._args_reset, 0, self._args, 0, ARGS_BYTES)
        if cells:
            compute = encoder.begin_compute_pass()
            compute.set_bind_group(0, self._group)
            per_cell = -(-cells // WORKGROUP)
            for pipeline, groups in zip(self._passes[light is not None], (per_cell, 1, per_cell)):
                compute.set_pipeline(pipeline)
                compute.dispatch_workgroups(groups)
            compute.end()
        encoder.copy_buffer_to_buffer(self._args, 0, self._args_read, 0, ARGS_BYTES)
        queue.submit([encoder.finish()])
        args = self._read(self._args_read, ARGS_BYTES)
        opaque, blended = int(args[1]), int(args[5])
        if max(opaque, blended) > self._capacity:  # cannot happen: a cell has at most 6 faces
            raise RuntimeError(f"GPU mesher overflow: {opaque} + {blended} quads, room for {self._capacity} each")
        return GpuMesh(*self._streams, self._args, opaque, blended)

    def read_quads(self, mesh: GpuMesh) -> np.ndarray:
        """The packed quads of `mesh` as an (n, 3) uint32 array, the opaque stream first."""
        sizes = (mesh.opaque_count * QUAD_BYTES, mesh.blended_count * QUAD_BYTES)
        total = sum(sizes)
        if total == 0:
            return np.zeros((0, WORDS_PER_QUAD), np.uint32)
        if self._staging is None or self._staging.size < total:
            self._staging = self.device.create_buffer(
                size=_grown(total, _MIN_QUADS * QUAD_BYTES), usage=wgpu.BufferUsage.MAP_READ | wgpu.BufferUsage.COPY_DST
            )
        encoder = self.device.create_command_encoder()
        if sizes[0]:
            encoder.copy_buffer_to_buffer(mesh.opaque, 0, self._staging, 0, sizes[0])
        if sizes[1]:
            encoder.copy_buffer_to_buffer(mesh.blended, 0, self._staging, sizes[0], sizes[1])
        self.device.queue.submit([encoder.finish()])
        return self._read(self._staging, total).reshape(-1, WORDS_PER_QUAD)

    def mesh_box(self, padded: np.ndarray, nz: int) -> np.ndarray:
        """`mesh_padded`, read back and unpacked into QUAD_DTYPE records."""
        return unpack_culled(self.read_quads(self.mesh_padded(padded, nz)))

    # ------------------------------------------------------------- buffers
    def _reserve(self, voxel_bytes: int, quads: int) -> None:
        """Grow the input and output buffers to fit (never shrink), and rebind them if they changed."""
        usage = wgpu.BufferUsage
        changed = False
        voxel_bytes = -(-voxel_bytes // 4) * 4
        if self._voxels is None or self._voxels.size < voxel_bytes:
            size = _grown(voxel_bytes, 4 * WORKGROUP)
            self._voxels = self.device.create_buffer(size=size, usage=usage.STORAGE | usage.COPY_DST, label="voxels")
            self._lights = self.device.create_buffer(size=size, usage=usage.STORAGE | usage.COPY_DST, label="light")
            self._counts = self.device.create_buffer(size=4 * size, usage=usage.STORAGE, label="face counts")
            changed = True
        if quads > self._capacity:
            self._capacity = max(quads, _MIN_QUADS)  # a cell shows at most 6 faces: never overflows
            out = usage.STORAGE | usage.VERTEX | usage.COPY_SRC
            size = self._capacity * QUAD_BYTES
            self._streams = tuple(
                self.device.create_buffer(size=size, usage=out, label=f"{name} quads") for name in ("opaque", "blended")
            )
            changed = True
        if changed or self._group is None:
            buffers = (self._params, self._voxels, *self._streams, self._args, self._lights, self._counts)
            entries = [{"binding": i, "resource": {"buffer": b}} for i, b in enumerate(buffers)]
            self._group = self.device.create_bind_group(layout=self._layout, entries=entries)

    def _params_bytes(self, shape, nz: int, light_word: int, tables: PaletteTables) -> np.ndarray:
        nx, ny, row = shape[0] - 2, shape[1] - 2, shape[2]
        sizes = [nx, ny, nz, nx * ny * nz, (ny + 2) * row, row, self._capacity, light_word]
        head = np.array([*sizes, 0, 0, 0, 0], np.uint32)  # then Params.options, unused (LIT decides)
        opaque = np.packbits(tables.opaque.astype(bool), bitorder="little")
        see_through = np.packbits(tables.see_through, bitorder="little")  # the pass `voxedit.meshing` packs
        return np.concatenate([head.view(np.uint8), opaque, see_through])

    def _read(self, buffer: wgpu.GPUBuffer, size: int) -> np.ndarray:
        buffer.map_sync(wgpu.MapMode.READ, 0, size)
        try:
            return np.frombuffer(buffer.read_mapped(0, size), np.uint32).copy()
        finally:
            buffer.unmap()


def _layout_entries() -> list[dict]:
    kind = wgpu.BufferBindingType
    kinds = (
        kind.uniform,
        kind.read_only_storage,
        kind.storage,
        kind.storage,
        kind.storage,
        kind.read_only_storage,
        kind.storage,
    )
    return [{"binding": i, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": {"type": k}} for i, k in enumerate(kinds)]


def _grown(needed: int, least: int) -> int:
    """A size for a buffer that must hold `needed`: the next power of two, at least `least`."""
    return max(least, 1 << max(0, needed - 1).bit_length())


def _check_padded(padded: np.ndarray, nz: int) -> tuple[int, int]:
    if not isinstance(padded, np.ndarray) or padded.dtype != np.uint8 or padded.ndim != 3:
        raise ValueError("padded must be a 3-D uint8 array of block ids [x, y, z]")
    nx, ny = padded.shape[0] - 2, padded.shape[1] - 2
    if not (0 <= nx <= MAX_SIDE and 0 <= ny <= MAX_SIDE and 1 <= nz <= MAX_SIDE and padded.shape[2] >= nz + 2):
        raise ValueError(f"padded shape {padded.shape} does not hold a box of depth {nz} with its border")
    return nx, ny


def _word_aligned(padded: np.ndarray) -> np.ndarray:
    """The padded bytes, contiguous and a whole number of u32 words long (write_buffer needs both)."""
    flat = np.ascontiguousarray(padded).reshape(-1)
    if flat.size % 4:
        flat = np.concatenate([flat, np.zeros(4 - flat.size % 4, np.uint8)])
    return flat


def unpack_culled(packed: np.ndarray) -> np.ndarray:
    """QUAD_DTYPE records of packed quads from the GPU mesher (x, y, z up to 63)."""
    w0, w1 = packed[:, 0], packed[:, 1]
    quads = np.empty(len(packed), QUAD_DTYPE)
    quads["x"] = (w0 & 31) | ((w0 >> 29) & 1) << 5
    quads["y"] = ((w0 >> 5) & 31) | ((w0 >> 30) & 1) << 5
    quads["z"] = ((w0 >> 10) & 31) | ((w0 >> 31) & 1) << 5
    quads["face"] = (w0 >> 15) & 7
    quads["du"] = ((w0 >> 18) & 31) + 1
    quads["dv"] = ((w0 >> 23) & 31) + 1
    quads["block"] = w1 & 255
    for i in range(4):
        quads["ao"][:, i] = (w1 >> (8 + 2 * i)) & 3
    return quads


@cache
def shared_mesher() -> GpuMesher:
    """The mesher of the shared device (`voxedit.render.gpu.get_device`)."""
    return GpuMesher(get_device()[1])


def mesh_voxels_gpu(voxels: np.ndarray, method: str = "culled") -> np.ndarray:
    """`voxedit.meshing.mesh_voxels(voxels, method)` on the GPU, for method "culled".

    The records are the same, in another order; the input is checked exactly
    as `mesh_voxels` checks it, and any other known method is a ValueError.
    """
    method_code(method)
    if method != "culled":
        raise ValueError(f"the GPU mesher builds only 'culled' meshes, not {method!r}")
    voxels, padded = padded_voxels(voxels)
    return shared_mesher().mesh_box(padded, voxels.shape[2]) if voxels.size else np.zeros(0, QUAD_DTYPE)
