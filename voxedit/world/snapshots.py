"""What meshing reads from a world: one chunk plus its one-cell border, copied out of the grid.

Meshing runs on copies, so workers never touch the world: a snapshot holds
a chunk's blocks and light with the border its faces, ambient occlusion and
corner light need, laid out by `padded_shape` (the chunk at [1, 33) on each
axis). Neighbour chunks that are not stored read as air, dark below the
world and open sky elsewhere. The 27 chunks are copied by one kernel call
over the grid's pools. `mesh_chunk` meshes such a snapshot on this thread:
what the World offers as `World.mesh_chunk`.
"""

from __future__ import annotations

import numpy as np

from voxedit.kernels.gather import gather_padded
from voxedit.kernels.meshing import padded_shape
from voxedit.meshing import mesh_snapshot, method_code
from voxedit.world.chunk import CHUNK_SIZE, CHUNKS_HIGH, DARK, SKY_LIGHT

_NEIGHBOUR_OFFSETS = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]


def padded_chunk(world, cx: int, cy: int, cz: int) -> tuple[np.ndarray, np.ndarray]:
    """Blocks and light of chunk (cx, cy, cz) of `world` plus its one-cell border, laid out by `padded_shape`
    (the chunk at [1, 33) on each axis)."""
    grid = world.grid
    get = grid.get
    layers = []  # block slot, block value, light slot, light value of each neighbour
    for dx, dy, dz in _NEIGHBOUR_OFFSETS:
        y = cy + dy
        chunk = get((cx + dx, y, cz + dz)) if 0 <= y < CHUNKS_HIGH else None
        if chunk is None:
            layers += (-1, 0, -1, DARK if y < 0 else SKY_LIGHT)
        else:
            blocks, light = chunk.blocks, chunk.light
            layers += (blocks.slot, blocks.value, light.slot, light.value)
    table = np.array(layers, np.int64).reshape(27, 4).T
    shape = padded_shape((CHUNK_SIZE,) * 3)
    blocks = gather_padded(grid.block_pool.data, table[0], table[1], np.empty(shape, np.uint8))
    light = gather_padded(grid.light_pool.data, table[2], table[3], np.empty(shape, np.uint8))
    return blocks, light


def surely_empty(world, key) -> bool:
    """True when a chunk is air throughout: faces belong to the cells that show them, so it has no quad."""
    chunk = world.grid.get(key)
    return chunk is None or (chunk.blocks.uniform and chunk.blocks.value == 0)


def mesh_chunk(world, cx: int, cy: int, cz: int, method: str = "greedy") -> np.ndarray:
    """Quads of one chunk in chunk-local coordinates, with per-corner light (see `World.mesh_chunk`); the
    columns around it are made first where the world generates them."""
    method_code(method)
    if not 0 <= cy < CHUNKS_HIGH:
        raise ValueError(f"chunk y {cy} is outside the world (0..{CHUNKS_HIGH - 1})")
    world.columns.ensure(
        ((cx - 1) * CHUNK_SIZE, 0, (cz - 1) * CHUNK_SIZE), ((cx + 2) * CHUNK_SIZE, 1, (cz + 2) * CHUNK_SIZE)
    )
    return mesh_snapshot(*padded_chunk(world, cx, cy, cz), method, opaque=world.palette.opaque).quads
