"""Far terrain: coarse meshes of whole tiles of chunk columns, made from the generator's heights and trees.

A tile of 2 x 2 columns becomes one coarse voxel box (a cell per 2³ blocks,
trees as coarse blobs of leaves on a trunk) meshed in slabs of 32 cells.
Beyond the tile's sides everything counts as air, so every tile shows its
side walls, and so do the full-detail chunks at the edge of the loaded area
(their unloaded neighbours read as air): where the two levels meet, the
higher side's wall covers the step, and no crack opens between them.

Light is the sky light the heights imply, by the world's own rule: a
non-opaque cell with nothing opaque above it has sun 15, and the ground has
none. Heights have no overhangs, so that is every open cell above its
column's surface, the tile's neighbours' columns included (a wall facing
into higher ground beside the tile is dark, as it would be in the detailed
world), and the corners are smoothed as near chunks' are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from voxedit.blocks import OPAQUE, block_id
from voxedit.kernels.meshing import padded_shape
from voxedit.meshing import PackedMesh, Snapshot, mesh
from voxedit.world import CHUNK_SIZE
from voxedit.world.chunk import SKY_LIGHT

LOD_SCALE = 2


@dataclass(frozen=True)
class LodMesh:
    key: tuple  # ("lod", tx, slab, tz)
    origin: tuple[int, int, int]
    scale: int
    mesh: PackedMesh


def build_lod_meshes(generator, tx: int, tz: int, scale: int = LOD_SCALE) -> list[LodMesh]:
    """The coarse meshes of one tile, one per slab of 32 coarse cells that shows anything."""
    blocks, surface = generator.lod_tile_and_surface(tx, tz, scale)  # surface: (34, 34), the tile and a ring
    side = CHUNK_SIZE * scale
    meshes = []
    for slab in range(blocks.shape[1] // CHUNK_SIZE):
        y0 = slab * CHUNK_SIZE
        padded = np.zeros(padded_shape((CHUNK_SIZE,) * 3), np.uint8)
        lo, hi = max(0, y0 - 1), min(blocks.shape[1], y0 + CHUNK_SIZE + 1)
        padded[1 : CHUNK_SIZE + 1, lo - y0 + 1 : hi - y0 + 1, 1 : CHUNK_SIZE + 1] = blocks[:, lo:hi, :]
        if not padded.any():
            continue  # all air: nothing to show
        _extend_water(padded)
        packed = mesh(Snapshot(padded, sky_light(padded, surface, y0), in_grid=False))
        if packed.quads:
            meshes.append(LodMesh(("lod", tx, slab, tz), (tx * side, slab * side, tz * side), scale, packed))
    return meshes


def sky_light(padded: np.ndarray, surface: np.ndarray, y0: int) -> np.ndarray:
    """The light of a padded coarse slab whose first cell row is coarse height `y0`: sun 15 in the non-opaque
    cells at or above their column's `surface` (34 x 34, the slab's border columns included), none elsewhere."""
    heights = np.arange(padded.shape[1])[None, :, None] + (y0 - 1)
    column = np.zeros(padded.shape[::2], np.int64)
    column[:, :34] = surface
    sky = (heights >= column[:, None, :]) & ~OPAQUE[padded].astype(bool)
    return np.where(sky, SKY_LIGHT, 0).astype(np.uint8)


def _extend_water(padded: np.ndarray) -> None:
    """Continue the sea past the tile's sides, so neighbouring tiles show no water walls between them
    (solid cells keep their side walls: those close the gaps between levels)."""
    water = block_id("water")
    n = CHUNK_SIZE
    for edge, border in ((1, 0), (n, n + 1)):
        for axis in (0, 2):
            inner = [slice(None)] * 3
            outer = [slice(None)] * 3
            inner[axis], outer[axis] = edge, border
            cells = padded[tuple(inner)]
            padded[tuple(outer)] = np.where(cells == water, water, padded[tuple(outer)])
