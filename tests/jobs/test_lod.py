"""Far terrain: coarse tiles lit by the sky their heights imply, with trees as coarse blobs."""

import numpy as np

from voxedit.blocks import block_id
from voxedit.jobs.lod import LOD_SCALE, build_lod_meshes, sky_light
from voxedit.kernels.meshing import padded_shape
from voxedit.terrain import TerrainGenerator
from voxedit.world import CHUNK_SIZE

LEAVES, WOOD = block_id("leaves"), block_id("wood")
TILE = (0, 0)  # land with trees at seed 1


def test_coarse_trees_stand_where_the_fine_ones_do():
    generator = TerrainGenerator(seed=1)
    coarse = generator.lod_tile(*TILE, LOD_SCALE)
    side = CHUNK_SIZE * LOD_SCALE
    fine = np.concatenate(
        [np.concatenate([generator.column(cx, cz) for cz in range(2)], axis=2) for cx in range(2)], axis=0
    )  # the tile's 2 x 2 columns, (64, 256, 64)
    fine_leaves = (fine == LEAVES).any(axis=1).reshape(CHUNK_SIZE, LOD_SCALE, CHUNK_SIZE, LOD_SCALE).any(axis=(1, 3))
    coarse_leaves = (coarse == LEAVES).any(axis=1)
    assert fine.shape == (side, 256, side) and coarse_leaves.sum() > 20 and (coarse == WOOD).any()
    overlap = (fine_leaves & coarse_leaves).sum() / (fine_leaves | coarse_leaves).sum()
    assert overlap > 0.5, overlap


def test_sky_light_is_full_above_the_surface_and_none_below():
    padded = np.zeros(padded_shape((CHUNK_SIZE,) * 3), np.uint8)
    padded[:, :10, :34] = block_id("stone")
    surface = np.full((34, 34), 10)
    surface[0] = 20  # the column ring on the -x side is higher ground, beyond the tile
    light = sky_light(padded, surface, y0=1)  # padded row 0 is coarse height 0
    assert (light[1:33, 10:, 1:33] == 0xF0).all() and (light[1:33, :10, 1:33] == 0).all()
    assert (light[0, 10:20, 1:33] == 0).all() and (light[0, 20:, 1:33] == 0xF0).all()


def test_tiles_are_lit_by_their_heights_not_full_sun():
    """Top faces open to the sky are in full sun; side walls facing into higher ground beside the tile are
    dark (as that ground is in the detailed world)."""
    generator = TerrainGenerator(seed=1)
    packed = np.concatenate(
        [q for m in build_lod_meshes(generator, *TILE) for q in (m.mesh.opaque, m.mesh.translucent)]
    )
    face = (packed[:, 0] >> 15) & 7  # the bit layout of `voxedit.meshing.packing`
    sun = np.stack([(packed[:, 2] >> (4 * corner)) & 15 for corner in range(4)], axis=1)
    tops = sun[face == 2]
    assert (tops == 15).mean() > 0.95
    walls = sun[(face < 2) | (face > 3)]
    assert (walls == 0).any() and (walls == 15).any()
