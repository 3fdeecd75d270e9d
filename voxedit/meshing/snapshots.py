"""The one mesh entry of the editor: a padded snapshot in, a mesh the GPU takes out.

Mesh jobs, far terrain, the null renderer's stand-in for the GPU mesher and
the ghosts of selections and clips all call `mesh`; it runs the kernel
(`mesh_snapshot`), puts culled quads in the GPU mesher's order, splits the
opaque from the see-through pass and packs both, and for a chunk of the
world's grid adds which of its faces see each other (the renderer's
occlusion walk follows that). It touches nothing shared, so any thread may
run it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from voxedit.blocks import OPAQUE, PaletteTables
from voxedit.kernels.meshing import padded_shape
from voxedit.kernels.visibility import ALL_CONNECTED, face_connectivity
from voxedit.meshing.packing import PackedMesh, pack_mesh
from voxedit.meshing.quads import mesh_snapshot

#: a side of the boxes `mesh` takes: a chunk's
SIDE = 32
#: a light byte of open sky, sun 15 and no block light (the world's own, `voxedit.world.chunk.SKY_LIGHT`)
OPEN_SKY = 15 << 4


@dataclass(frozen=True)
class Snapshot:
    """What meshing reads: a padded 32³ box of block ids and its light (sun << 4 | block light), both laid
    out by `padded_shape` as `World.padded_chunk` copies a chunk.

    `in_grid` says whether the box is a chunk of the world's grid, whose face
    connectivity the renderer's occlusion walk follows; far terrain's slabs
    and the ghosts' pieces are not, and skip the work.
    """

    blocks: np.ndarray
    light: np.ndarray
    in_grid: bool = True


def mesh(snapshot: Snapshot, method: str = "greedy", tables: PaletteTables | None = None) -> PackedMesh:
    """`snapshot` meshed by `method` with the `tables` of the world's palette (the built-in palette's by
    default), packed as the GPU takes it.

    Culled quads come in the GPU mesher's order (cells by x, y, z, faces in order within a cell): see-through
    quads blend in the order they are drawn, so both meshers then give the same picture.
    """
    opaque = None if tables is None else tables.opaque
    quads = mesh_snapshot(snapshot.blocks, snapshot.light, method, opaque=opaque)
    if method == "culled":
        q = quads.quads
        quads = replace(quads, quads=q[np.lexsort((q["face"], q["z"], q["y"], q["x"]))])
    connectivity = chunk_connectivity(snapshot.blocks, opaque) if snapshot.in_grid else ALL_CONNECTED
    return pack_mesh(quads, None if tables is None else tables.see_through, connectivity)


def chunk_connectivity(blocks: np.ndarray, opaque: np.ndarray | None = None) -> int:
    """Which faces of a padded 32³ snapshot's chunk see each other through its non-opaque cells (by the
    palette's `opaque` table, the built-in one by default)."""
    return int(face_connectivity(blocks, OPAQUE if opaque is None else opaque, SIDE))


def mesh_pieces(
    voxels: np.ndarray, tables: PaletteTables | None = None
) -> list[tuple[tuple[int, int, int], PackedMesh]]:
    """A box of blocks of any size (a clip, a selection's cells) as GPU meshes of 32³ pieces in full sun,
    each with the offset of its corner in the box; cells outside the box count as air."""
    padded_box = np.zeros(tuple(s + 2 for s in voxels.shape), np.uint8)
    padded_box[1:-1, 1:-1, 1:-1] = voxels
    light = np.full(padded_shape((SIDE,) * 3), OPEN_SKY, np.uint8)
    pieces = []
    for x in range(0, voxels.shape[0], SIDE):
        for y in range(0, voxels.shape[1], SIDE):
            for z in range(0, voxels.shape[2], SIDE):
                piece = padded_box[x : x + SIDE + 2, y : y + SIDE + 2, z : z + SIDE + 2]
                if not piece[1:-1, 1:-1, 1:-1].any():
                    continue
                blocks = np.zeros(padded_shape((SIDE,) * 3), np.uint8)
                blocks[: piece.shape[0], : piece.shape[1], : piece.shape[2]] = piece
                packed = mesh(Snapshot(blocks, light, in_grid=False), tables=tables)
                if packed.quads:
                    pieces.append(((x, y, z), packed))
    return pieces
