"""Between .vox models and a world's palette: file colours to palette ids, and a box of the world back to
a model with each voxel's exact colour.

A .vox file keeps one palette of 255 RGBA colours for all its models, and
MATL chunks that make some of them glass (see-through) or emitters. Here a
file colour is the colour a reader sees: its RGBA, where an alpha of 255
on a `_glass` material stands for the material's transparency (`_trans`,
or `_alpha`: 0 clear .. 1 fully transparent), and its emission from an
`_emit` material (`_emit` 0..1 times 15). An alpha of 0, which MagicaVoxel
ignores, reads as 255. The other way, an export writes each
entry's exact RGBA (its alpha byte included) and a MATL chunk for each
emissive or see-through entry, which these rules read back unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from voxedit.blocks import MAX_LIGHT, Palette
from voxedit.storage.vox import MAX_CELLS, MAX_SIDE, VoxFormatError, VoxModel
from voxedit.world import World

COLOUR_MODES = ("exact", "nearest")


@dataclass(frozen=True)
class FileColour:
    """What one palette index of a file shows: its RGBA and the block light it gives off."""

    rgba: tuple[int, int, int, int]
    emission: int = 0


@dataclass
class ColourTable:
    """Palette index of a file -> world id, and what making it did to the world's palette."""

    ids: np.ndarray  # uint8, 256 entries; 0 stays 0
    added: list[int] = field(default_factory=list)
    #: file colours that found no free entry, each with the id of the nearest colour it took instead
    merged: dict[tuple[int, int, int, int], int] = field(default_factory=dict)


def file_colours(palette: np.ndarray, materials: dict) -> list[FileColour]:
    """The colour of each palette index (0 is empty) of a file with this RGBA palette and MATL chunks."""
    colours = [FileColour((0, 0, 0, 0))]
    for index in range(1, 256):
        rgba = tuple(int(v) for v in palette[index])
        material = materials.get(index, {})
        kind = material.get("_type")
        if kind == "_glass" and rgba[3] == 255:
            transparency = _number(material.get("_trans", material.get("_alpha")), 0.5)
            rgba = (*rgba[:3], min(254, max(1, round((1 - transparency) * 255))))
        emission = 0
        if kind == "_emit":
            emission = min(MAX_LIGHT, max(0, round(_number(material.get("_emit", material.get("_weight")), 1) * 15)))
        colours.append(FileColour((*rgba[:3], rgba[3] or 255), emission))
    return colours


def _number(text, default: float) -> float:
    """A material property as a number in 0..1 (the default where it is missing or not a number)."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return default
    return min(1.0, max(0.0, value)) if np.isfinite(value) else default


def exact_table(palette: Palette, colours: list[FileColour], counts: np.ndarray) -> ColourTable:
    """Give every used file colour (counts[index] > 0) an id of its own in `palette`: an entry of equal
    RGBA and emission where there is one, else a new entry; once the palette is full, the most used
    colours have had theirs and the rest take the nearest entry (listed in `merged`)."""
    table = ColourTable(np.zeros(256, np.uint8))
    used = sorted((i for i in range(1, 256) if counts[i]), key=lambda i: (-int(counts[i]), i))
    waiting = []
    for index in used:
        colour = colours[index]
        found = palette.find(colour.rgba, emission=colour.emission)
        if found is None and palette.free:
            found = palette.add(colour.rgba, emission=colour.emission)
            table.added.append(found)
        if found is None:
            waiting.append(index)
        else:
            table.ids[index] = found
    for index in waiting:  # after every addition, so a merged colour may take one that was just added
        rgba = colours[index].rgba
        table.ids[index] = table.merged.setdefault(rgba, palette.nearest(rgba))
    return table


def nearest_table(palette: Palette, colours: list[FileColour]) -> ColourTable:
    """For each palette index, the entry of exactly its RGB, else the nearest plain solid one: the
    palette is not changed. Exact matches may be any entry (so our own exports come back as they were);
    a near colour never turns into water, glass or a light source."""
    blocks = [b for b in palette if b.id != 0]
    solid = np.array([b.opaque and not b.emission for b in blocks])
    ids = np.array([b.id for b in blocks])
    entries = np.array([b.color for b in blocks], np.int32)
    wanted = np.array([c.rgba[:3] for c in colours], np.int32)
    distance = ((wanted[:, None, :] - entries[None, :, :]) ** 2).sum(axis=2)
    exact = distance == 0
    nearest_solid = np.where(solid[None, :], distance, np.iinfo(np.int32).max).argmin(axis=1)
    table = np.where(exact.any(axis=1), ids[exact.argmax(axis=1)], ids[nearest_solid]).astype(np.uint8)
    table[0] = 0
    return ColourTable(table)


def nearest_blocks(palette: np.ndarray, world_palette: Palette | None = None) -> np.ndarray:
    """For each index of a file's RGBA `palette`, the id of `nearest_table` in `world_palette` (by default
    a fresh world's)."""
    colours = [FileColour(tuple(int(v) for v in rgba)) for rgba in palette]
    return nearest_table(Palette() if world_palette is None else world_palette, colours).ids


def merge_indices(models: list[VoxModel]) -> tuple[tuple[int, int, int], np.ndarray]:
    """All models in one array of palette indices at their scene positions: (position of [0, 0, 0],
    indices). A model placed later covers an earlier one where both have a voxel. The box around a scene
    may be far larger than what it holds (two voxels far apart), so VoxFormatError past MAX_CELLS cells;
    an import places a scene without this box (`voxedit.storage.vox_import`)."""
    if not models:
        return (0, 0, 0), np.zeros((0, 0, 0), np.uint8)
    lo = [min(m.position[a] for m in models) for a in range(3)]
    hi = [max(m.position[a] + m.voxels.shape[a] for m in models) for a in range(3)]
    shape = tuple(b - a for a, b in zip(lo, hi))
    if math.prod(shape) > MAX_CELLS:
        raise VoxFormatError(f"the scene's box {shape} holds more than {MAX_CELLS:,} cells, past what is merged")
    indices = np.zeros(shape, np.uint8)
    for model in models:
        at = tuple(slice(p - low, p - low + s) for p, low, s in zip(model.position, lo, model.voxels.shape))
        target = indices[at]
        filled = model.voxels != 0
        target[filled] = model.voxels[filled]
    return tuple(lo), indices


def box_to_model(world: World, lo, hi, mask: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, dict]:
    """(voxels, RGBA palette, materials) of a box of the world, ready for `write_vox`: palette index =
    block id, coloured with the entry's exact RGBA, and a MATL record for every emissive or see-through
    entry. Cells where `mask` (of the box's shape) is False are written empty."""
    size = tuple(b - a for a, b in zip(lo, hi))
    if not all(s > 0 for s in size) or size[1] > MAX_SIDE or int(np.prod(size)) > MAX_CELLS:
        raise ValueError(
            f"a .vox export is at least 1 a side, at most {MAX_SIDE} high and {MAX_CELLS:,} cells; the box is {size}"
        )
    voxels = world.get_region(lo, hi)
    if mask is not None:
        mask = np.asarray(mask, bool)
        if mask.shape != voxels.shape:
            raise ValueError(f"the mask's shape {mask.shape} is not the box's {voxels.shape}")
        voxels[~mask] = 0
    palette = np.zeros((256, 4), np.uint8)
    materials = {}
    for block in world.palette:
        if block.id == 0:
            continue
        palette[block.id] = block.rgba
        material = _material(block)
        if material:
            materials[block.id] = material
    return voxels, palette, materials


def _material(block) -> dict:
    """The MATL properties of an entry that needs them: an emitter, or a see-through colour."""
    if block.emission:
        return {"_type": "_emit", "_emit": f"{block.emission / MAX_LIGHT:.6g}", "_flux": "0"}
    if block.see_through:
        transparency = f"{1 - block.rgba[3] / 255:.6g}"
        return {"_type": "_glass", "_trans": transparency, "_alpha": transparency}
    return {}
