"""The block registry: every kind of voxel the world can hold.

A voxel stores a block id in one byte, so the registry holds at most 256
blocks. Kernels never see `Block` objects: they read the flat lookup tables
`OPAQUE` and `EMISSION`, indexed by block id, which this module keeps in step
with the registry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MAX_BLOCKS = 256
MAX_LIGHT = 15


@dataclass(frozen=True)
class Block:
    """One kind of voxel.

    Attributes
    ----------
    id : the value stored in voxel arrays (0 is air).
    name : the registry key, lower case.
    color : display colour as (r, g, b), each 0..255.
    opaque : whether it blocks light and hides the faces of its neighbours.
    emission : the block light it gives off, 0..15.
    alpha : display opacity; below 1 the block is drawn blended, after everything opaque.
    """

    id: int
    name: str
    color: tuple[int, int, int]
    opaque: bool
    emission: int = 0
    alpha: float = 1.0


_BY_NAME: dict[str, Block] = {}
_BY_ID: list[Block] = []

#: OPAQUE[id] is 1 where that block is opaque. Unused ids count as opaque (voxels never
#: hold them), so the see-through ids are exactly those of registered blocks, and the
#: mesher can test a voxel against that short list instead of looking each one up.
OPAQUE = np.ones(MAX_BLOCKS, dtype=np.uint8)
#: EMISSION[id] is the block light the block emits.
EMISSION = np.zeros(MAX_BLOCKS, dtype=np.uint8)
#: COLORS[id] is the display colour as RGB bytes.
COLORS = np.zeros((MAX_BLOCKS, 3), dtype=np.uint8)
#: ALPHA[id] is the display opacity (1 for all but blended blocks such as water).
ALPHA = np.ones(MAX_BLOCKS, dtype=np.float32)


def register_block(
    name: str, color: tuple[int, int, int], opaque: bool, emission: int = 0, alpha: float = 1.0
) -> Block:
    """Add a block to the registry and return it; ids are handed out in order."""
    if name in _BY_NAME:
        raise ValueError(f"block {name!r} is already registered")
    if len(_BY_ID) >= MAX_BLOCKS:
        raise ValueError(f"the registry is full ({MAX_BLOCKS} blocks)")
    if not 0 <= emission <= MAX_LIGHT:
        raise ValueError(f"emission must be 0..{MAX_LIGHT}, got {emission}")
    if not 0 < alpha <= 1 or (opaque and alpha < 1):
        raise ValueError(f"alpha must be in (0, 1], and 1 for an opaque block; got {alpha}")
    block = Block(len(_BY_ID), name, tuple(int(c) for c in color), bool(opaque), int(emission), float(alpha))
    _BY_ID.append(block)
    _BY_NAME[name] = block
    OPAQUE[block.id] = block.opaque
    EMISSION[block.id] = block.emission
    COLORS[block.id] = block.color
    ALPHA[block.id] = block.alpha
    return block


def block_id(name: str) -> int:
    """The id of the block called `name`; ValueError if there is none."""
    try:
        return _BY_NAME[name].id
    except (KeyError, TypeError):
        raise ValueError(f"unknown block name {name!r}") from None


def get_block(key: int | str) -> Block:
    """The block with this id or name; ValueError if there is none."""
    if isinstance(key, str):
        return _BY_ID[block_id(key)]
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool) and 0 <= key < len(_BY_ID):
        return _BY_ID[int(key)]
    raise ValueError(f"unknown block id {key!r}")


def all_blocks() -> tuple[Block, ...]:
    """Every registered block, in id order."""
    return tuple(_BY_ID)


def block_count() -> int:
    """How many ids are in use; voxel values must be below this."""
    return len(_BY_ID)


def resolve(block: int | str) -> int:
    """An id from an id or a name, validated; ValueError for anything unknown."""
    return get_block(block).id


AIR = register_block("air", (0, 0, 0), opaque=False).id
STONE = register_block("stone", (125, 125, 125), opaque=True).id
DIRT = register_block("dirt", (134, 96, 67), opaque=True).id
GRASS = register_block("grass", (95, 159, 53), opaque=True).id
SAND = register_block("sand", (219, 207, 163), opaque=True).id
SNOW = register_block("snow", (240, 246, 250), opaque=True).id
WATER = register_block("water", (48, 96, 200), opaque=False, alpha=0.62).id
WOOD = register_block("wood", (102, 76, 48), opaque=True).id
LEAVES = register_block("leaves", (58, 120, 40), opaque=False).id
TORCH = register_block("torch", (255, 200, 80), opaque=False, emission=14).id
GLOWSTONE = register_block("glowstone", (250, 215, 120), opaque=True, emission=15).id
GRAVEL = register_block("gravel", (136, 126, 126), opaque=True).id
PLANKS = register_block("planks", (180, 144, 90), opaque=True).id
BRICK = register_block("brick", (150, 74, 58), opaque=True).id
GLASS = register_block("glass", (200, 230, 240), opaque=False, alpha=0.35).id
LAVA = register_block("lava", (230, 90, 20), opaque=True, emission=15).id
