"""The GPU quad format: one 12-byte record per quad, expanded to two triangles
in the vertex shader (3 bytes per vertex).

Bit layout, three little-endian u32 words per quad:

=====  =======  ===========================================================
word   bits     field
=====  =======  ===========================================================
0      0-4      x, chunk-local 0..31
0      5-9      y
0      10-14    z
0      15-17    face 0..5 (+X, -X, +Y, -Y, +Z, -Z)
0      18-22    du - 1 (extent along U, 1..32)
0      23-27    dv - 1
0      28       flip: split along the (u0+du, v0)-(u0, v0+dv) diagonal
0      29-31    bit 5 of x, y, z: zero in chunks; the GPU mesher's boxes of up to 64
1      0-7      block id
1      8-15     AO of corners 0..3, 2 bits each (0 dark .. 3 open)
2      0-15     sun of corners 0..3, 4 bits each
2      16-31    block light of corners 0..3, 4 bits each
=====  =======  ===========================================================

Corners are numbered as in `voxedit.meshing.quads`: (u0, v0), (u0+du, v0),
(u0+du, v0+dv), (u0, v0+dv). The quad is split along the diagonal whose two
corners are darker in sum (corners 0-2 unless ao0 + ao2 > ao1 + ao3), so
interpolation never draws a bright crease through an occluded corner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from voxedit.blocks import SEE_THROUGH
from voxedit.kernels.visibility import ALL_CONNECTED
from voxedit.meshing.quads import LIT_QUAD_DTYPE, SnapshotMesh

WORDS_PER_QUAD = 3


@dataclass(frozen=True)
class PackedMesh:
    """A mesh as the GPU takes it: packed opaque quads, packed see-through quads (drawn blended, after
    everything opaque), the face counts the stats panel compares the quads with, and for a chunk of the
    world which of its faces see each other through its non-opaque cells (`voxedit.kernels.visibility`;
    everything, unless the mesh says otherwise), which the renderer's occlusion walk follows."""

    opaque: np.ndarray
    translucent: np.ndarray
    naive_faces: int = 0
    culled_faces: int = 0
    connectivity: int = ALL_CONNECTED

    @property
    def quads(self) -> int:
        return len(self.opaque) + len(self.translucent)


def empty_mesh() -> PackedMesh:
    """A mesh with nothing to draw (an air chunk)."""
    none = np.zeros((0, WORDS_PER_QUAD), np.uint32)
    return PackedMesh(none, none)


def pack_mesh(
    mesh: SnapshotMesh, see_through: np.ndarray | None = None, connectivity: int = ALL_CONNECTED
) -> PackedMesh:
    """Split lit quads into the opaque and the see-through pass (by the palette's `see_through` table, the
    built-in one by default) and pack both."""
    quads = mesh.quads
    see_through = (SEE_THROUGH if see_through is None else see_through)[quads["block"]]
    opaque, translucent = pack_quads(quads[~see_through]), pack_quads(quads[see_through])
    return PackedMesh(opaque, translucent, mesh.naive_faces, mesh.culled_faces, connectivity)


def flip_diagonal(ao: np.ndarray) -> np.ndarray:
    """True where a quad (rows of 4 AO values) is split along corners 1-3."""
    ao = ao.astype(np.int32)
    return ao[:, 0] + ao[:, 2] > ao[:, 1] + ao[:, 3]


def pack_quads(quads: np.ndarray) -> np.ndarray:
    """Pack lit quads (as from `World.mesh_chunk`) into an (n, 3) uint32 array."""
    q = {name: quads[name].astype(np.uint32) for name in LIT_QUAD_DTYPE.names}
    if len(quads) and (q["du"].min() < 1 or q["du"].max() > 32 or q["dv"].min() < 1 or q["dv"].max() > 32):
        raise ValueError("quad extents must be 1..32 to pack")
    out = np.empty((len(quads), WORDS_PER_QUAD), np.uint32)
    out[:, 0] = (
        q["x"]
        | (q["y"] << 5)
        | (q["z"] << 10)
        | (q["face"] << 15)
        | ((q["du"] - 1) << 18)
        | ((q["dv"] - 1) << 23)
        | (flip_diagonal(quads["ao"]).astype(np.uint32) << 28)
    )
    out[:, 1] = q["block"] | _nibbles(q["ao"], 2) << 8
    out[:, 2] = _nibbles(q["sun"], 4) | (_nibbles(q["blocklight"], 4) << 16)
    return out


def _nibbles(values: np.ndarray, bits: int) -> np.ndarray:
    return sum(values[:, i] << (bits * i) for i in range(4)).astype(np.uint32)
