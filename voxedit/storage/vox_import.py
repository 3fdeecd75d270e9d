"""Placing a .vox file in a world, as one undoable edit, and writing a box of a world as a .vox file.

`import_vox` places the file's models with the scene graph applied. With
exact colours (the default) every colour its voxels use gets a palette
entry of its own, so `export_vox` of the imported box gives the file's
colours back: when those colours fit the palette's free entries, every
voxel comes back at its position with its RGBA.

An import costs what the file places, not the box around it: each part's
voxels are split by the chunk they land in once per alignment to the chunk
grid (and reused by every instance with that alignment), later instances
cover earlier ones chunk by chunk, and only the chunks that receive voxels
are written, through `commit`: a tile of columns, or a column, as one box
where its voxels fill it, else each chunk as the smallest box around its
voxels (see `_boxes`). Those edits undo and redo as one (`EditGroup`),
light included.
Past MAX_CHUNKS chunks, or where a voxel would land outside the world's
height (y in [0, WORLD_HEIGHT); the world has no bound in x and z), the
import is refused with VoxFormatError before the world or its palette is
touched. `read_vox_clip` makes the scene one box of cells (a clip, for the
paste preview), so it refuses a box past the clipboard's MAX_CLIP_CELLS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from voxedit.blocks import Palette
from voxedit.edit import MAX_CLIP_CELLS, Clip, Edit, EditGroup, commit
from voxedit.storage.models import (
    COLOUR_MODES,
    ColourTable,
    box_to_model,
    exact_table,
    file_colours,
    nearest_table,
)
from voxedit.storage.vox import MAX_SIDE, VoxFormatError, VoxScene, read_vox_scene, write_vox
from voxedit.world import CHUNK_SIZE, WORLD_HEIGHT, ChunkKey, World

#: chunks an import may write voxels into: a chunk on its own costs a relit commit (1 to 6 ms, the
#: deeper the shade it casts the more) and up to some 300 KiB of the world's memory (its blocks and
#: the light of the chunks it shades)
MAX_CHUNKS = 2**9
_CHUNK_SHAPE = (CHUNK_SIZE,) * 3
_SPAN = MAX_SIDE // CHUNK_SIZE + 1  # chunks a part can reach along an axis, from any alignment
_SPARSE = 4  # chunks are written apart where a box around them would hold this many times their cells
_TILE = 8  # columns a side of the tiles whose chunks may be written as one box
_MAX_BOX = 2**21  # cells of a box joining several columns (its lighting: some 120 MiB)


@dataclass(frozen=True)
class ImportResult:
    """What an import did: `edit` (undoable: the edits of every chunk it wrote, as one), `added` (ids of
    new palette entries, which stay when the edit is undone) and `merged` (file colours that took the
    nearest entry because the palette was full, RGBA -> the id they took)."""

    edit: EditGroup
    added: tuple[int, ...] = ()
    merged: dict = field(default_factory=dict)

    @property
    def message(self) -> str | None:
        """One sentence for the window when colours were merged, else None."""
        if not self.merged:
            return None
        n = len(self.merged)
        colours = "colour" if n == 1 else "colours"
        return f"The palette was full, so {n} {colours} of the file took the nearest colour in the palette."


def import_vox(world: World, path, at, colours: str = "exact") -> ImportResult:
    """Place the models of the .vox file at `path` with the lowest corner of their union at cell `at`
    (moved down when it would stick out of the top). `colours`: "exact" gives every colour the voxels use
    an entry in the world's palette (reusing equal ones), "nearest" maps each to the nearest plain solid
    entry and adds none. The file's empty cells leave the world alone. Raises VoxFormatError for a bad
    file or one past the bounds (see the module docstring), OSError for an unreadable one, ValueError
    for an unknown mode; nothing is changed then."""
    if colours not in COLOUR_MODES:
        raise ValueError(f"unknown colour mode {colours!r}; use one of {COLOUR_MODES}")
    scene = read_vox_scene(path)
    chunks = _by_chunk(scene, _positions(scene, at, path), path)
    counts = sum((np.bincount(values, minlength=256) for _, values in chunks.values()), np.zeros(256, np.intp))
    table = _table(world.palette, scene, counts, colours)
    return ImportResult(_write(world, chunks, table.ids), tuple(table.added), table.merged)


def _positions(scene: VoxScene, at, where) -> list[tuple[int, int, int]]:
    """Each instance's world cell of its part's [0, 0, 0]: the union of the parts' boxes has its lowest
    corner at `at`, moved down to stay under the top; VoxFormatError where a voxel would still leave the
    world's height."""
    if not scene.instances:
        return []
    lo, hi = _union(scene)
    corner = [int(a) for a in at]
    corner[1] = max(0, min(corner[1], WORLD_HEIGHT - (hi[1] - lo[1])))
    shift = [c - low for c, low in zip(corner, lo)]
    tops = [int(p.coords[1].max()) if len(p.values) else -1 for p in scene.parts]  # the highest voxel's y
    positions = []
    for instance in scene.instances:
        x, y, z = (p + s for p, s in zip(instance.position, shift))
        if y + tops[instance.part] >= WORLD_HEIGHT:
            raise VoxFormatError(
                f"{where}: the scene is {hi[1] - lo[1]} cells high, and a voxel would land at y = "
                f"{y + tops[instance.part]}, past the top of the world (y < {WORLD_HEIGHT})"
            )
        positions.append((x, y, z))
    return positions


def _union(scene: VoxScene) -> tuple[list[int], list[int]]:
    """The lowest and the highest corner (exclusive) of the box around all placed parts."""
    boxes = [(i.position, scene.parts[i.part].shape) for i in scene.instances]
    lo = [min(p[axis] for p, _ in boxes) for axis in range(3)]
    hi = [max(p[axis] + s[axis] for p, s in boxes) for axis in range(3)]
    return lo, hi


def _by_chunk(scene: VoxScene, positions, where) -> dict[ChunkKey, tuple[np.ndarray, np.ndarray]]:
    """The voxels each chunk receives: (cells as flat indices into the chunk, file palette indices), each
    cell once, a later instance covering an earlier one. VoxFormatError past MAX_CHUNKS chunks."""
    pieces: dict[ChunkKey, list] = {}
    splits: dict = {}  # (part, alignment to the chunk grid) -> its voxels split by chunk
    for instance, position in zip(scene.instances, positions):
        (bx, ox), (by, oy), (bz, oz) = (divmod(p, CHUNK_SIZE) for p in position)
        key = (instance.part, ox, oy, oz)
        split = splits.get(key)
        if split is None:
            split = splits[key] = _split(scene.parts[instance.part], (ox, oy, oz))
        for (kx, ky, kz), cells, values in split:
            pieces.setdefault((bx + kx, by + ky, bz + kz), []).append((cells, values))
        if len(pieces) > MAX_CHUNKS:
            raise VoxFormatError(
                f"{where}: the scene's voxels land in more than {MAX_CHUNKS:,} chunks of the world, past what "
                "an import writes"
            )
    return {key: _merged(found) for key, found in pieces.items()}


def _split(part, offset) -> list[tuple[tuple[int, int, int], np.ndarray, np.ndarray]]:
    """The part's voxels, placed `offset` cells into a chunk, by the chunk they land in: (that chunk's
    offset in chunks, flat indices of their cells in it, their values). Done in int16 (a part is at most
    256 a side, so a chunk offset is 0..8 and a flat index under 32,768), where numpy sorts in linear time."""
    chunk = np.zeros(len(part.values), np.int16)
    cells = np.zeros(len(part.values), np.int16)
    for axis, at in enumerate(offset):
        local = part.coords[axis] + np.int16(at)
        chunk = chunk * _SPAN + local // CHUNK_SIZE
        cells = cells * CHUNK_SIZE + local % CHUNK_SIZE
    if len(chunk) and chunk.min() == chunk.max():
        return [(np.unravel_index(int(chunk[0]), (_SPAN,) * 3), cells, part.values)]
    order = np.argsort(chunk, kind="stable")
    chunk, cells, values = chunk[order], cells[order], part.values[order]
    starts = np.flatnonzero(np.diff(chunk, prepend=-1))
    ends = [*starts[1:], len(chunk)]
    return [(np.unravel_index(int(chunk[a]), (_SPAN,) * 3), cells[a:b], values[a:b]) for a, b in zip(starts, ends)]


def _merged(pieces: list) -> tuple[np.ndarray, np.ndarray]:
    """One chunk's pieces (in placing order) as one set of cells, the last piece to reach a cell winning."""
    if len(pieces) == 1:
        return pieces[0]
    cells = np.concatenate([c for c, _ in pieces])[::-1]
    values = np.concatenate([v for _, v in pieces])[::-1]
    cells, last = np.unique(cells, return_index=True)
    return cells, values[last]


def _write(world: World, chunks: dict, ids: np.ndarray) -> EditGroup:
    """Write the chunks' voxels (as world ids) through `commit`, a box at a time (see `_boxes`); if one
    fails, the boxes written before it are put back."""
    group = EditGroup()
    try:
        for lo, hi, keys in _boxes(chunks):
            group.add(_write_box(world, lo, hi, [(key, *chunks[key]) for key in keys], ids))
    except BaseException:
        group.undo(world)
        raise
    return group


def _boxes(chunks: dict) -> list[tuple[tuple, tuple, list[ChunkKey]]]:
    """(lo, hi, chunk keys) of each box to write, as few as the voxels allow without wasting cells: the
    chunks of a tile of _TILE x _TILE columns as one box where that box is dense enough (see `_joined`)
    and at most _MAX_BOX cells, else those of each column alike, else each chunk alone, the smallest box
    around its voxels, top down (a voxel shades what is below it, so writing the top first leaves less to
    relight). One box relights a column's sky once where its chunks one by one relight what is under
    each again; but the lighting of a box costs some 60 bytes a cell (a 256³ box: about 1 GB), so boxes
    that join columns stay small."""
    own = {key: _cell_box(key, cells) for key, (cells, _) in chunks.items()}
    keys = sorted(own, key=lambda k: (k[0], k[2], -k[1]))
    boxes = []
    for tile in _grouped(keys, lambda k: (k[0] // _TILE, k[2] // _TILE)):
        joined = _joined(own, tile)
        if joined is not None and _volume(*joined) <= _MAX_BOX:
            boxes.append((*joined, tile))
            continue
        for column in _grouped(tile, lambda k: (k[0], k[2])):
            joined = _joined(own, column)
            boxes.extend([(*joined, column)] if joined is not None else [(*own[k], [k]) for k in column])
    return boxes


def _grouped(keys: list, by) -> list[list]:
    """`keys` in groups of equal `by(key)`, each in the order of `keys`."""
    groups: dict = {}
    for key in keys:
        groups.setdefault(by(key), []).append(key)
    return list(groups.values())


def _joined(own: dict, keys: list) -> tuple[tuple, tuple] | None:
    """The box around the chunks' own boxes, or None where it holds more than _SPARSE times their cells."""
    lo = tuple(min(own[k][0][a] for k in keys) for a in range(3))
    hi = tuple(max(own[k][1][a] for k in keys) for a in range(3))
    return (lo, hi) if _volume(lo, hi) <= _SPARSE * sum(_volume(*own[k]) for k in keys) else None


def _volume(lo, hi) -> int:
    return math.prod(b - a for a, b in zip(lo, hi))


def _cell_box(key: ChunkKey, cells: np.ndarray) -> tuple[tuple, tuple]:
    """The smallest box (world cells) around `cells`, flat indices into chunk `key`."""
    where = np.unravel_index(cells, _CHUNK_SHAPE)
    lo = tuple(k * CHUNK_SIZE + int(c.min()) for k, c in zip(key, where))
    hi = tuple(k * CHUNK_SIZE + int(c.max()) + 1 for k, c in zip(key, where))
    return lo, hi


def _write_box(world: World, lo, hi, members: list, ids: np.ndarray) -> Edit:
    """Write the voxels of `members` ((chunk key, flat cells, file indices) each) in the box [lo, hi)."""
    old = world.get_region(lo, hi)
    new = old.copy()
    for key, cells, values in members:
        where = np.unravel_index(cells, _CHUNK_SHAPE)
        new[tuple(c + k * CHUNK_SIZE - a for c, k, a in zip(where, key, lo))] = ids[values]
    return commit(world, lo, old, new)


def _table(palette: Palette, scene: VoxScene, counts: np.ndarray, mode: str) -> ColourTable:
    colours = file_colours(scene.palette, scene.materials)
    if mode == "nearest":
        return nearest_table(palette, colours)
    return exact_table(palette, colours, counts)


class ClipTooLargeError(VoxFormatError):
    """A scene too large to show as one clip before it is placed; `import_vox` may still place it."""


def read_vox_clip(path) -> Clip:
    """The models of the .vox file at `path`, placed by its scene graph, as one clip carrying each of its
    colours exactly (a palette entry per colour, which a paste maps into the target world's palette); the
    paste preview shows it before it lands. VoxFormatError for a bad file, or for a scene whose box is
    taller than the world or holds more than MAX_CLIP_CELLS cells (checked before the box is made; such a
    file may still be imported with `import_vox`), OSError for an unreadable one."""
    scene = read_vox_scene(path)
    indices = _clip_indices(scene, path)
    palette = Palette()
    table = _table(palette, scene, np.bincount(indices.reshape(-1), minlength=256), "exact")
    voxels = table.ids[indices]
    return Clip(voxels, blocks={int(i): palette[int(i)] for i in np.unique(voxels) if i})


def _clip_indices(scene: VoxScene, where) -> np.ndarray:
    """The scene's palette indices in one box, its lowest corner at [0, 0, 0]."""
    if not scene.instances:
        return np.zeros((0, 0, 0), np.uint8)
    lo, hi = _union(scene)
    shape, cells = tuple(b - a for a, b in zip(lo, hi)), _volume(lo, hi)
    if cells > MAX_CLIP_CELLS or shape[1] > WORLD_HEIGHT:
        raise ClipTooLargeError(
            f"{where}: the scene's box is {' × '.join(map(str, shape))} ({cells:,} cells): a clip is at most "
            f"{WORLD_HEIGHT} high and {MAX_CLIP_CELLS:,} cells, so it cannot be shown for pasting"
        )
    indices = np.zeros(shape, np.uint8)
    for instance in scene.instances:
        part = scene.parts[instance.part]
        at = np.subtract(instance.position, lo)
        indices[tuple(part.coords + at[:, None])] = part.values
    return indices


def export_vox(world: World, path, lo, hi, mask: np.ndarray | None = None) -> int:
    """Write the box [lo, hi) as a .vox file: each voxel with its palette entry's exact RGBA, and a MATL
    chunk for each emissive or see-through entry. A box wider than 256 becomes several models placed by a
    scene graph (see `write_vox`). Cells where `mask` (a boolean array of the box's shape) is False are
    written empty; returns how many models the file holds. ValueError for a bad box (more than 2^28 cells:
    more than a .vox reader takes) or mask."""
    lo, hi = tuple(int(v) for v in lo), tuple(int(v) for v in hi)
    return write_vox(path, *box_to_model(world, lo, hi, mask))
