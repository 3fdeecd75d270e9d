"""Chunk meshes on the GPU: one shared quad buffer and one shared origin buffer, both storage buffers.

Every mesh's packed quads (opaque first, then see-through) sit in one range
of a single storage buffer, and its world origin and style in one 32-byte
slot of a second. The vertex shader pulls a quad by its vertex index (six
vertices per quad) and its origin by its instance index, so drawing a mesh
is one draw record, [6 x quads, 1, 6 x first quad, slot], and every record
of a pass fits one indirect buffer. Remeshing a chunk frees its range for
reuse; when nothing fits, the buffer doubles and its contents are copied on
the GPU. The rows of `table` are what frames cull and sort.
"""

from __future__ import annotations

import numpy as np
import wgpu

from voxedit.meshing import WORDS_PER_QUAD, PackedMesh
from voxedit.render.allocator import RangeAllocator
from voxedit.render.frame import MeshEntry, MeshTable

QUAD_BYTES = WORDS_PER_QUAD * 4
SLOT_BYTES = 32  # struct Chunk in voxel.wgsl: origin and cell size, ghost style


class ChunkStore:
    """The GPU side of every mesh, keyed by chunk key (or a far tile's or a ghost's key)."""

    def __init__(self, device: wgpu.GPUDevice, layout: wgpu.GPUBindGroupLayout, capacity: int = 1 << 16):
        self._device = device
        self._layout = layout
        self.table = MeshTable()
        self._quads = RangeAllocator(capacity)
        self.quad_buffer = self._make_buffer(capacity * QUAD_BYTES, "chunk quads")
        self._free_slots: list[int] = []
        self._slot_capacity = 0
        self.origin_buffer: wgpu.GPUBuffer | None = None
        self.group: wgpu.GPUBindGroup | None = None
        self.slot_group: wgpu.GPUBindGroup | None = None
        self._grow_slots(256)

    @property
    def entries(self) -> dict:
        return self.table.entries

    # ------------------------------------------------------------- uploads
    def upload(self, key, mesh: PackedMesh, origin=None, scale: int = 1, ghost=None) -> None:
        """Put a mesh's packed quads on the GPU, replacing any old one under `key`.

        A chunk's mesh sits at its chunk's corner; a coarse far-terrain mesh
        passes its own `origin` and the `scale` of its cells (2: each cell is 2
        blocks a side). A ghost (r, g, b, opacity) is drawn tinted and see-through
        over the world: a selection's highlight, a paste preview.
        """
        start = self.reserve(key, mesh.quads)
        if start is None:
            return
        data = np.concatenate([mesh.opaque, mesh.translucent]).astype(np.uint32, copy=False)
        self._device.queue.write_buffer(self.quad_buffer, start * QUAD_BYTES, data)
        self.commit(key, MeshEntry.of(key, mesh, start, self._alloc_slot(), origin, scale, ghost), scale)

    def reserve(self, key, quads: int) -> int | None:
        """Forget `key`'s mesh and find room for `quads` quads (None for none); fill it, then `commit`."""
        self.remove(key)
        if quads == 0:
            return None
        start = self._quads.alloc(quads)
        if start is None:
            self._grow_quads(max(2 * self._quads.capacity, self._quads.used + quads))
            start = self._quads.alloc(quads)
        return start

    def copy_mesh(self, key, opaque: tuple, blended: tuple, naive_faces: int) -> None:
        """Show a mesh made on the GPU under `key`: `opaque` and `blended` are (buffer, quads) holding packed
        quads from byte 0, copied into the key's new range on the GPU (nothing is read back)."""
        start = self.reserve(key, opaque[1] + blended[1])
        if start is None:
            return
        encoder = self._device.create_command_encoder()
        at = start
        for buffer, count in (opaque, blended):
            if count:
                encoder.copy_buffer_to_buffer(buffer, 0, self.quad_buffer, at * QUAD_BYTES, count * QUAD_BYTES)
            at += count
        self._device.queue.submit([encoder.finish()])
        quads = opaque[1] + blended[1]
        self.commit(key, MeshEntry.sized(key, opaque[1], blended[1], naive_faces, quads, start, self._alloc_slot()))

    def commit(self, key, entry: MeshEntry, scale: int = 1) -> None:
        """Show `entry`, whose quads are in place in its reserved range, under `key`."""
        origin = np.array([*entry.lo, scale, *(entry.ghost or (0, 0, 0, 0))], np.float32)
        self._device.queue.write_buffer(self.origin_buffer, entry.slot * SLOT_BYTES, origin)
        self.table.put(key, entry)

    def remove(self, key) -> None:
        entry = self.table.pop(key)
        if entry is not None:
            self._quads.free(entry.start, entry.quads)
            self._free_slots.append(entry.slot)

    @property
    def gpu_bytes(self) -> int:
        """Bytes of mesh data in use on the GPU."""
        return self._quads.used * QUAD_BYTES

    @property
    def gpu_capacity_bytes(self) -> int:
        return self._quads.capacity * QUAD_BYTES

    # -------------------------------------------------------------- growth
    def _make_buffer(self, size: int, label: str) -> wgpu.GPUBuffer:
        usage = (
            wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.VERTEX | wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.COPY_SRC
        )
        return self._device.create_buffer(size=size, usage=usage, label=label)

    def _grow_quads(self, capacity: int) -> None:
        bigger = self._make_buffer(capacity * QUAD_BYTES, "chunk quads")
        self._copy(self.quad_buffer, bigger, self._quads.capacity * QUAD_BYTES)
        self.quad_buffer = bigger
        self._quads.grow(capacity)
        self._bind()

    def _alloc_slot(self) -> int:
        if not self._free_slots:
            self._grow_slots(2 * self._slot_capacity)
        return self._free_slots.pop()

    def _grow_slots(self, capacity: int) -> None:
        bigger = self._make_buffer(capacity * SLOT_BYTES, "chunk origins")
        if self.origin_buffer is not None:
            self._copy(self.origin_buffer, bigger, self._slot_capacity * SLOT_BYTES)
        self.origin_buffer = bigger
        self._free_slots.extend(range(capacity - 1, self._slot_capacity - 1, -1))
        self._slot_capacity = capacity
        self._bind()

    def _copy(self, source: wgpu.GPUBuffer, target: wgpu.GPUBuffer, size: int) -> None:
        encoder = self._device.create_command_encoder()
        encoder.copy_buffer_to_buffer(source, 0, target, 0, size)
        self._device.queue.submit([encoder.finish()])

    def _bind(self) -> None:
        """The bind groups of the origin buffer, made again whenever it is replaced by a bigger one: all of it
        (bound at offset 0), and one slot (bound at the slot's offset, one mesh per draw)."""
        if self.origin_buffer is None:
            return
        self.group, self.slot_group = (
            self._device.create_bind_group(
                layout=self._layout,
                entries=[{"binding": 0, "resource": {"buffer": self.origin_buffer, "offset": 0, "size": size}}],
            )
            for size in (self.origin_buffer.size, SLOT_BYTES)
        )
