"""The clipboard's operations: copy a selection into a clip, turn it, paste it, move a selection.

A `Clip` is a box of block ids copied out of a world, with the world cell its
[0, 0, 0] came from and the palette entry (colour, opacity, emission) of
each id it holds. A paste maps those entries into the target world's
palette: an id whose entry there is the same stays, another takes an equal
entry of the target's, or a new one, or, when the target's palette is full,
the nearest colour there. Pastes and moves go through `commit`, the one edit
path, as one undoable edit over the box they touch, so a move whose source
and target overlap comes out right. (Entries a paste adds stay in the
palette when the paste is undone.)

A clip travels between windows as bytes on the system clipboard, where any
program may have put anything: `Clip.from_bytes` raises ClipFormatError,
and only that, for every input that is not a clip `to_bytes` wrote. A clip
holds at most MAX_CLIP_CELLS cells and is at most WORLD_HEIGHT high, which
its header declares and which is checked before anything is decompressed
(and then at most that many bytes are): a paste records 10 bytes for each
cell it changes (its index, the old and the new block), so 2^25 cells keep
one paste within the undo history's default budget (512 MiB) with room to
spare for the copies a paste makes on the way.
"""

from __future__ import annotations

import json
import math
import reprlib
from dataclasses import dataclass

import numpy as np
import zstandard

from voxedit.blocks import MAX_BLOCKS, Block, Palette
from voxedit.edit.edits import Edit, commit
from voxedit.edit.selection import Box, Selection
from voxedit.kernels.gather import present_ids
from voxedit.world import WORLD_HEIGHT, World

PASTE_MODES = ("replace", "merge")
#: what a clip is called on a system clipboard
CLIP_MIME = "application/x-voxedit-clip"
#: the most cells a clip read from bytes may hold (see the module docstring)
MAX_CLIP_CELLS = 2**25
_MAGIC = b"voxedit-clip\n"
_MAX_HEADER = 2**20  # bytes of a clip's JSON header: 255 block records take some 25 KB
_HEADER_KEYS = {"shape", "origin", "blocks"}
_MAX_COORDINATE = 2**63  # an origin within what a world file keys its chunks by (64-bit integers)


class ClipFormatError(ValueError):
    """Bytes that are not a clip `Clip.to_bytes` wrote, or declare one past MAX_CLIP_CELLS; the message
    says what is wrong."""


@dataclass(frozen=True, eq=False)
class Clip:
    """Copied blocks, uint8 [x, y, z] (0 is air), the world cell its [0, 0, 0] was copied from, and
    `blocks`: id -> the Block that id was in the world it came from (None or missing ids: pasted as they
    are). Read-only."""

    voxels: np.ndarray
    origin: tuple[int, int, int] = (0, 0, 0)
    blocks: dict[int, Block] | None = None

    def __post_init__(self):
        voxels = np.ascontiguousarray(self.voxels, np.uint8)
        if voxels.ndim != 3:
            raise ValueError(f"a clip's voxels are 3-D [x, y, z], got shape {voxels.shape}")
        voxels.flags.writeable = False
        object.__setattr__(self, "voxels", voxels)
        object.__setattr__(self, "origin", tuple(int(v) for v in self.origin))
        if self.blocks is not None:
            blocks = dict(self.blocks)
            if not all(isinstance(b, Block) and b.id == i and 0 < i < MAX_BLOCKS for i, b in blocks.items()):
                raise ValueError("a clip's blocks map each non-air id to the Block of that id")
            object.__setattr__(self, "blocks", blocks)

    @property
    def shape(self) -> tuple[int, int, int]:
        return self.voxels.shape

    def rotated(self, k: int) -> Clip:
        """The clip turned k quarter turns about the vertical axis: np.rot90(voxels, k, axes=(0, 2))."""
        return Clip(np.rot90(self.voxels, int(k), axes=(0, 2)), self.origin, self.blocks)

    def flipped(self, axis: int) -> Clip:
        """The clip mirrored along `axis` (0, 1 or 2): np.flip(voxels, axis)."""
        if axis not in (0, 1, 2):
            raise ValueError(f"a clip flips along axis 0, 1 or 2, got {axis!r}")
        return Clip(np.flip(self.voxels, axis), self.origin, self.blocks)

    def to_bytes(self) -> bytes:
        """The clip as bytes, for a system clipboard: a JSON header line, then the zstd-compressed cells."""
        meta = {"shape": list(self.shape), "origin": list(self.origin)}
        if self.blocks is not None:
            meta["blocks"] = {str(i): block.to_record() for i, block in self.blocks.items()}
        header = json.dumps(meta).encode()
        return _MAGIC + header + b"\n" + zstandard.ZstdCompressor(level=3).compress(self.voxels.tobytes())

    @classmethod
    def from_bytes(cls, data: bytes) -> Clip:
        """The clip `to_bytes` wrote. ClipFormatError for anything else (see the module docstring): a
        clip past MAX_CLIP_CELLS cells or the world's height is refused from its header, before its
        cells are decompressed."""
        meta, body = _header(data)
        shape = _shape(meta["shape"])
        origin = _integers("origin", meta["origin"], -_MAX_COORDINATE, _MAX_COORDINATE)
        blocks = None if meta.get("blocks") is None else _blocks_of(meta["blocks"])
        voxels = np.frombuffer(_cells(body, math.prod(shape)), np.uint8).reshape(shape)
        if blocks is not None:
            unknown = [int(i) for i in np.flatnonzero(present_ids(voxels)) if i and i not in blocks]
            if unknown:
                raise ClipFormatError(f"damaged clip: its cells hold ids {unknown} that its blocks do not list")
        return cls(voxels, origin, blocks)


def copy(world: World, selection: Selection) -> Clip:
    """The selected blocks, with the palette entry of each id they hold; cells outside the selection's
    mask come out as air."""
    box = selection.box
    voxels = world.get_region(box.lo, box.hi)
    if selection.mask is not None:
        voxels[~selection.mask] = 0
    held = np.flatnonzero(present_ids(voxels))
    return Clip(voxels, box.lo, {int(i): world.palette[int(i)] for i in held if i})


def paste(world: World, clip: Clip, at, mode: str = "replace") -> Edit:
    """Put the clip's [0, 0, 0] at cell `at`: "replace" writes every cell of its box, air included; "merge"
    writes only its non-air cells. The clip's entries are mapped into the world's palette first (see the
    module docstring). ValueError (and nothing changed) when it would leave y in [0, 256)."""
    if mode not in PASTE_MODES:
        raise ValueError(f"unknown paste mode {mode!r}; use one of {PASTE_MODES}")
    box = _target(at, clip.shape)
    voxels = clip.voxels
    table = map_blocks(world.palette, clip.blocks or {})
    if table is not None:
        voxels = table[voxels]
    old = world.get_region(box.lo, box.hi)
    new = voxels.copy() if mode == "replace" else np.where(voxels != 0, voxels, old)
    return commit(world, box.lo, old, new)


def map_blocks(palette: Palette, blocks: dict[int, Block], add: bool = True) -> np.ndarray | None:
    """An id table (256 ids) that takes `blocks` (id -> Block of another palette) into `palette`, adding
    entries where it has no equal one (with `add`) and taking the nearest colour once it is full (or
    without `add`); None when every id already means the same there."""
    table = np.arange(MAX_BLOCKS, dtype=np.uint8)
    for i, block in sorted(blocks.items()):
        if i in palette and palette[i].material == block.material:
            continue
        found = palette.find(block.rgba, opaque=block.opaque, emission=block.emission)
        if found is None and add and palette.free:
            name = None if block.name in palette else block.name
            found = palette.add(block.rgba, name, block.emission, opaque=block.opaque)
        table[i] = palette.nearest(block.rgba) if found is None else found
    return None if (table == np.arange(MAX_BLOCKS)).all() else table


def preview_voxels(clip: Clip, palette: Palette) -> np.ndarray:
    """The clip's voxels in the ids of `palette`, for a preview drawn in that palette's colours before the
    paste: equal entries as the paste takes them, and the nearest colour for those it would add (the
    palette is left alone until the paste)."""
    table = map_blocks(palette, clip.blocks or {}, add=False)
    return clip.voxels if table is None else table[clip.voxels]


def _header(data: bytes) -> tuple[dict, bytes]:
    """The JSON header of a clip's bytes (an object of shape, origin and maybe blocks) and the bytes after
    it. The header line is at most _MAX_HEADER bytes, and any JSON error is a ClipFormatError: a bad
    character, `Infinity`, a nesting too deep for the parser."""
    if not data.startswith(_MAGIC):
        raise ClipFormatError("not a voxedit clip: it does not start with 'voxedit-clip'")
    end = data.find(b"\n", len(_MAGIC), len(_MAGIC) + _MAX_HEADER + 1)
    if end < 0:
        raise ClipFormatError(f"damaged clip: no header line of at most {_MAX_HEADER:,} bytes")
    try:
        meta = json.loads(data[len(_MAGIC) : end])
    except (ValueError, RecursionError) as error:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        raise ClipFormatError(f"damaged clip: its header is not JSON ({error})") from None
    if not isinstance(meta, dict) or not {"shape", "origin"} <= meta.keys() <= _HEADER_KEYS:
        raise ClipFormatError("damaged clip: its header is not an object of shape, origin and blocks")
    return meta, data[end + 1 :]


def _integers(name: str, value, low: int, high: int) -> tuple[int, int, int]:
    """A header field that must be three integers (JSON integers: not reals, not booleans) in [low, high)."""
    if not (isinstance(value, list) and len(value) == 3 and all(type(v) is int and low <= v < high for v in value)):
        raise ClipFormatError(f"damaged clip: its {name} {reprlib.repr(value)} is not three integers in range")
    return tuple(value)


def _shape(value) -> tuple[int, int, int]:
    """The declared shape, refused past the world's height or MAX_CLIP_CELLS before any cell is read."""
    shape = _integers("shape", value, 0, MAX_CLIP_CELLS + 1)
    cells = math.prod(shape)
    if shape[1] > WORLD_HEIGHT or cells > MAX_CLIP_CELLS:
        raise ClipFormatError(
            f"a clip of {' × '.join(map(str, shape))} cells is too large to paste: at most {WORLD_HEIGHT} high "
            f"and {MAX_CLIP_CELLS:,} cells"
        )
    return shape


def _cells(body: bytes, size: int) -> bytes:
    """The clip's `size` cells from its zstd stream, never decompressing more than size + 1 bytes (a frame
    may declare any size, and an empty clip has no limit at all for `decompress`)."""
    try:
        with zstandard.ZstdDecompressor().stream_reader(body) as reader:
            raw = reader.read(size + 1)
    except zstandard.ZstdError as error:
        raise ClipFormatError(f"damaged clip: its cells do not decompress ({error})") from None
    if len(raw) != size:
        raise ClipFormatError(f"damaged clip: its cells are {len(raw):,} bytes, not the {size:,} of its shape")
    return raw


def _blocks_of(records) -> dict[int, Block]:
    """The blocks of a clip's header: an object of id (decimal, 1..255) -> block record."""
    if not isinstance(records, dict):
        raise ClipFormatError("damaged clip: its blocks are not an object of id -> block")
    blocks = {}
    for key, record in records.items():
        if not (len(key) <= 3 and key.isdecimal() and key == str(int(key)) and 0 < int(key) < MAX_BLOCKS):
            raise ClipFormatError(f"damaged clip: block id {reprlib.repr(key)}")
        try:
            blocks[int(key)] = Block.from_record(int(key), record)
        except ValueError as error:
            raise ClipFormatError(f"damaged clip: {error}") from None
    return blocks


def move(world: World, selection: Selection, offset) -> Edit:
    """Move the selected cells by `offset` as one edit: the cells they leave become air, and an overlap of
    source and target comes out right. ValueError (and nothing changed) when the target leaves y in [0, 256)."""
    source = selection.box
    try:
        target = source.moved(offset)
    except ValueError:
        raise ValueError(f"moving {source.lo}..{source.hi} by {tuple(offset)} leaves the world's height") from None
    if source.empty:
        nothing = np.zeros((0, 0, 0), np.uint8)
        return commit(world, source.lo, nothing, nothing)
    both = source.union(target)
    old = world.get_region(both.lo, both.hi)
    new = old.copy()
    cells = selection.cells()
    moving = old[source.slices(both)][cells]
    new[source.slices(both)][cells] = 0
    new[target.slices(both)][cells] = moving
    return commit(world, both.lo, old, new)


def _target(at, shape) -> Box:
    lo = tuple(int(v) for v in at)
    hi = tuple(a + s for a, s in zip(lo, shape))
    if lo[1] < 0 or hi[1] > WORLD_HEIGHT:
        raise ValueError(f"a paste at {lo} of {tuple(shape)} cells leaves the world's height [0, {WORLD_HEIGHT})")
    return Box(lo, hi)
