"""Blocks and palettes: every kind of voxel a world can hold.

A voxel stores a block id in one byte, so a palette holds at most 256
blocks, air (id 0) included. Every world has its own `Palette`: it starts
with the built-in blocks (air, stone, ... lava, with fixed ids and names)
and takes new entries up to 255 non-air ids, each an exact colour. Kernels
never see `Block` objects: they read a palette's flat lookup tables
(`PaletteTables`: opacity, emission, colour and alpha by id), which the
palette replaces whole on every change, so a worker holding one snapshot
never sees it move under it.

A palette tells what changed (a `PaletteChange`) through its psygnal signal
`palette.events.changed`: a colour only, which the renderer shows by
rewriting its palette buffer, or the opacity, emission or see-through pass
of an entry, which changes light and meshes wherever that id is used.

The module-level names (`BUILTIN`, `OPAQUE`, `EMISSION`, `ALPHA`,
`SEE_THROUGH`, `block_id`, `get_block`) describe the built-in palette, for
code that has no world: the terrain generator, the demo, far terrain.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace

import numpy as np
from psygnal import Signal, SignalGroup

MAX_BLOCKS = 256
MAX_LIGHT = 15


@dataclass(frozen=True)
class Block:
    """One kind of voxel.

    Attributes
    ----------
    id : the value stored in voxel arrays (0 is air).
    name : the palette's key for it.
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

    @property
    def rgba(self) -> tuple[int, int, int, int]:
        """The colour with its alpha as bytes, as a .vox palette holds it."""
        return (*self.color, alpha_byte(self.alpha))

    @property
    def see_through(self) -> bool:
        """Drawn in the blended pass (alpha below 1)."""
        return self.alpha < 1

    @property
    def material(self) -> tuple:
        """What the block looks and lights like, without its id and name: equal materials are the same
        colour to every reader (pastes reuse an entry of an equal material)."""
        return (self.rgba, self.opaque, self.emission)

    def to_record(self) -> dict:
        """The block without its id, JSON-ready: what world files and clips keep."""
        return {"name": self.name, "color": list(self.rgba), "opaque": self.opaque, "emission": self.emission}

    @classmethod
    def from_record(cls, block_id: int, record) -> Block:
        """The block `to_record` wrote, with this id; ValueError for a record of a wrong type or range. A
        built-in block keeps its own alpha where the record's alpha byte is its byte (a rounding of it)."""
        if not isinstance(record, dict) or set(record) != {"name", "color", "opaque", "emission"}:
            raise ValueError(f"block record {block_id} is not a record of name, color, opaque and emission")
        name, color, opaque, emission = (record[k] for k in ("name", "color", "opaque", "emission"))
        if not isinstance(name, str) or type(opaque) is not bool or type(emission) is not int:
            raise ValueError(f"block record {block_id} holds a value of the wrong type")
        if not isinstance(color, list) or len(color) != 4 or any(type(c) is not int for c in color):
            raise ValueError(f"block record {block_id}'s colour is not four integers")
        block = _make_block(block_id, name, tuple(color), opaque, emission)
        builtin = _BUILTIN_BLOCKS[block_id] if 0 <= block_id < len(_BUILTIN_BLOCKS) else None
        if builtin is not None and builtin.name == name and builtin.rgba[3] == block.rgba[3]:
            block = replace(block, alpha=builtin.alpha)
        return block


def alpha_byte(alpha: float) -> int:
    return int(round(float(alpha) * 255))


@dataclass(frozen=True, eq=False)
class PaletteTables:
    """A palette's lookup tables by id, read-only: what kernels, packing and workers read.

    `opaque` is 1 where a block is opaque. Unused ids count as opaque
    (voxels never hold them), so the see-through ids are exactly those of
    entries, and the mesher can test a voxel against that short list
    instead of looking each one up. `emission` is the block light an id
    gives off, `colors` its RGB bytes, `alpha` its display opacity (1 for
    unused ids), `see_through` whether it is drawn in the see-through pass
    (`Block.see_through`: the one place that rule is written), `count` how
    many ids are in use, `free_ids` the ids below the highest in use that
    have no entry (removed ones).
    """

    opaque: np.ndarray
    emission: np.ndarray
    colors: np.ndarray
    alpha: np.ndarray
    see_through: np.ndarray
    count: int
    free_ids: np.ndarray

    @classmethod
    def of(cls, blocks: Iterable[Block]) -> PaletteTables:
        opaque = np.ones(MAX_BLOCKS, np.uint8)
        emission = np.zeros(MAX_BLOCKS, np.uint8)
        colors = np.zeros((MAX_BLOCKS, 3), np.uint8)
        alpha = np.ones(MAX_BLOCKS, np.float32)
        see_through = np.zeros(MAX_BLOCKS, bool)
        used = np.zeros(MAX_BLOCKS, bool)
        for block in blocks:
            opaque[block.id] = block.opaque
            emission[block.id] = block.emission
            colors[block.id] = block.color
            alpha[block.id] = block.alpha
            see_through[block.id] = block.see_through
            used[block.id] = True
        bound = int(np.flatnonzero(used).max()) + 1 if used.any() else 0
        free_ids = np.flatnonzero(~used[:bound]).astype(np.uint8)
        for table in (opaque, emission, colors, alpha, see_through, free_ids):
            table.flags.writeable = False
        return cls(opaque, emission, colors, alpha, see_through, int(used.sum()), free_ids)


@dataclass(frozen=True, eq=False)
class PaletteChange:
    """What one change of a palette did: each changed id's entry before (None for a new one) and after."""

    before: dict
    after: dict

    @property
    def ids(self) -> frozenset[int]:
        return frozenset(self.after)

    @property
    def added(self) -> frozenset[int]:
        """New entries: no voxel holds them yet."""
        return frozenset(i for i, b in self.before.items() if b is None)

    @property
    def removed(self) -> frozenset[int]:
        """Entries taken out: no voxel holds them any more."""
        return frozenset(i for i, b in self.after.items() if b is None)

    def _differ(self, attribute: str) -> frozenset[int]:
        after = self.after
        return frozenset(
            i
            for i, b in self.before.items()
            if b is not None and after[i] is not None and getattr(b, attribute) != getattr(after[i], attribute)
        )

    @property
    def opacity(self) -> frozenset[int]:
        """Ids that became opaque or stopped being so: light, sky heights and neighbours' faces change."""
        return self._differ("opaque")

    @property
    def emission(self) -> frozenset[int]:
        """Ids whose emission changed: block light changes around them."""
        return self._differ("emission")

    @property
    def passes(self) -> frozenset[int]:
        """Ids that moved between the opaque and the blended pass: their quads are packed again."""
        return self._differ("see_through")

    @property
    def relight(self) -> frozenset[int]:
        """Ids whose cells light must be recomputed around."""
        return self.opacity | self.emission

    @property
    def remesh(self) -> frozenset[int]:
        """Ids whose chunks' meshes change by themselves (light changes remesh where they reach)."""
        return self.opacity | self.passes

    @property
    def colours_only(self) -> bool:
        """Nothing but colours and names changed: a new palette buffer shows it, with no remesh."""
        return not (self.relight or self.remesh)


class PaletteEvents(SignalGroup):
    """A palette's signal: `changed` carries the PaletteChange of each change, after `tables` is replaced."""

    changed = Signal(PaletteChange)


class Palette:
    """The blocks of one world by id: the built-in ones first, then the world's own colours.

    Names are unique. The built-in entries keep their ids and names (code,
    the terrain and preferences find them by name), and air never changes;
    every other field of an entry may. An entry of the world's own may be
    removed once no voxel holds it (`remove`): its id becomes free, and
    the next `add` takes the lowest free id, so a palette never runs out
    of ids it does not use. A change replaces `tables` with new arrays,
    bumps `revision` and emits `events.changed`.
    """

    def __init__(self, blocks: Iterable[Block | None] | None = None):
        """The built-in palette, or these entries by id (None for an id that is free)."""
        self._blocks: list[Block | None] = list(_BUILTIN_BLOCKS if blocks is None else blocks)
        while self._blocks and self._blocks[-1] is None:
            self._blocks.pop()
        for i, block in enumerate(self._blocks):
            if block is None and i < len(_BUILTIN_BLOCKS):
                raise ValueError(f"palette entry {i} is a built-in block and cannot be missing")
            if block is not None and block.id != i:
                raise ValueError(f"palette entry {i} has id {block.id}")
        if len(self._blocks) > MAX_BLOCKS:
            raise ValueError(f"a palette holds at most {MAX_BLOCKS} entries, got {len(self._blocks)}")
        if not self._blocks or self._blocks[0] != _AIR:
            raise ValueError("a palette's entry 0 is air")
        self._by_name: dict[str, Block] = {}
        for block in self._entries():
            if block.name in self._by_name:
                raise ValueError(f"the palette names two entries {block.name!r}")
            self._by_name[block.name] = block
        self.events = PaletteEvents()
        self._locked = False
        self.revision = 0
        self._refresh()

    # ----------------------------------------------------------------- reading
    def __len__(self) -> int:
        """One past the highest id in use, air included: voxel values are below this (and not a free id:
        see `holds_unknown`)."""
        return len(self._blocks)

    def holds_unknown(self, voxels) -> bool:
        """Whether `voxels` (an array of ids, or one) hold an id with no entry: past the last, or removed."""
        if isinstance(voxels, int):  # a uniform layer, as most stored chunks are: no array calls
            free = self._tables.free_ids
            return not 0 <= voxels < len(self._blocks) or (free.size > 0 and voxels in free)
        voxels = np.asarray(voxels)
        if voxels.size == 0:
            return False
        if voxels.min() < 0 or voxels.max() >= len(self._blocks):
            return True
        free = self._tables.free_ids
        return bool(free.size) and bool(np.isin(voxels, free).any())

    def is_builtin(self, key: int | str) -> bool:
        """Whether this entry is one of the built-in blocks (they keep their names and stay in every palette)."""
        return self[key].id < len(_BUILTIN_BLOCKS)

    def __iter__(self) -> Iterator[Block]:
        """The entries in id order (free ids left out)."""
        return self._entries()

    def _entries(self) -> Iterator[Block]:
        return (b for b in self._blocks if b is not None)

    def __getitem__(self, key: int | str) -> Block:
        """The block with this id or name; ValueError if there is none."""
        if isinstance(key, str):
            return self._blocks[self.id_of(key)]
        if isinstance(key, (int, np.integer)) and not isinstance(key, bool) and 0 <= key < len(self._blocks):
            block = self._blocks[int(key)]
            if block is not None:
                return block
        raise ValueError(f"unknown block id {key!r}")

    def __contains__(self, key) -> bool:
        try:
            self[key]
        except ValueError:
            return False
        return True

    def id_of(self, name: str) -> int:
        """The id of the entry called `name`; ValueError if there is none."""
        try:
            return self._by_name[name].id
        except (KeyError, TypeError):
            raise ValueError(f"unknown block name {name!r}") from None

    def resolve(self, key: int | str) -> int:
        """An id from an id or a name, validated; ValueError for anything unknown."""
        return self[key].id

    def blocks(self) -> tuple[Block, ...]:
        """Every entry, in id order."""
        return tuple(self._entries())

    @property
    def free(self) -> int:
        """How many entries can still be added."""
        return MAX_BLOCKS - self._tables.count

    def _free_id(self) -> int:
        free = self._tables.free_ids
        return int(free[0]) if len(free) else len(self._blocks)

    @property
    def tables(self) -> PaletteTables:
        """The current lookup tables (replaced, never changed, by a change)."""
        return self._tables

    @property
    def opaque(self) -> np.ndarray:
        return self._tables.opaque

    @property
    def emission(self) -> np.ndarray:
        return self._tables.emission

    @property
    def colors(self) -> np.ndarray:
        return self._tables.colors

    @property
    def alpha(self) -> np.ndarray:
        return self._tables.alpha

    def packed_colors(self) -> np.ndarray:
        """RGBA per id as float32, 256 x 4, the palette buffer the shader reads (alpha < 1 marks the blended
        pass; unused ids are black). Read-only and cached until the next change: `.tobytes()` for a GPU write."""
        return self._packed

    def find(self, color, *, emission: int = 0, opaque: bool | None = None) -> int | None:
        """The first non-air id of exactly this RGB or RGBA colour (alpha 255 for RGB) and emission, and of
        this opacity unless `opaque` is None (either); None when there is none."""
        rgba = _rgba(color)
        for block in self.blocks()[1:]:
            if block.rgba == rgba and block.emission == emission and (opaque is None or block.opaque == opaque):
                return block.id
        return None

    def nearest(self, color, *, plain: bool = False, exclude=()) -> int:
        """The non-air id whose RGBA is nearest `color` (squared distance; the lowest id on a tie), leaving
        out the ids of `exclude`. With `plain`, only opaque entries that give off no light count, unless
        there are none."""
        entries = [b for b in self.blocks()[1:] if b.id not in exclude]
        candidates = [b for b in entries if not plain or (b.opaque and not b.emission)] or entries
        rgba = np.array(_rgba(color), np.int64)
        entries = np.array([b.rgba for b in candidates], np.int64)
        return candidates[int(((entries - rgba) ** 2).sum(axis=1).argmin())].id

    # ---------------------------------------------------------------- changing
    def add(self, color, name: str | None = None, emission: int = 0, *, opaque: bool | None = None) -> int:
        """Add an entry of `color` (RGB, or RGBA: an alpha below 255 makes it see-through and blended) and
        return its id (the lowest free one). The default name is the hex colour ("#rrggbb", or "#rrggbbaa"),
        numbered when taken; `opaque` defaults to "unless see-through" (False keeps light out of nothing,
        like leaves). ValueError when the palette is full, the name is taken or a value is out of range."""
        self._check_unlocked()
        if self.free == 0:
            raise ValueError(f"the palette is full ({MAX_BLOCKS - 1} colours besides air)")
        rgba = _rgba(color)
        if name is None:
            name = self._free_name(hex_colour(rgba))
        elif name in self._by_name:
            raise ValueError(f"the palette already has an entry called {name!r}")
        block = _make_block(self._free_id(), name, rgba, opaque, emission)
        self._put(block.id, block)
        self._changed({block.id: None}, {block.id: block})
        return block.id

    def update(
        self,
        key: int | str,
        *,
        color=None,
        name: str | None = None,
        emission: int | None = None,
        opaque: bool | None = None,
    ) -> Block:
        """Change an entry's colour (RGB keeps its alpha, RGBA sets it), name, emission or opacity; returns
        the new Block. An alpha below 255 makes the entry see-through, and so not opaque; an entry that
        stops being see-through becomes opaque unless `opaque` says otherwise. Air and the built-in names
        do not change (ValueError), nor does anything when the new entry equals the old."""
        self._check_unlocked()
        old = self[key]
        if old.id == 0:
            raise ValueError("air does not change")
        rgba = old.rgba if color is None else _rgba(color, default_alpha=old.rgba[3])
        if name is not None and name != old.name:
            if old.id < len(_BUILTIN_BLOCKS):
                raise ValueError(f"the built-in block {old.name!r} keeps its name")
            if name in self._by_name:
                raise ValueError(f"the palette already has an entry called {name!r}")
        if opaque is None:
            opaque = old.opaque if rgba[3] == old.rgba[3] or (rgba[3] < 255) == old.see_through else None
        new = _make_block(
            old.id,
            old.name if name is None else name,
            rgba,
            opaque,
            old.emission if emission is None else emission,
            alpha=old.alpha if rgba[3] == old.rgba[3] else None,
        )
        if new == old:
            return old
        self._put(old.id, new)
        self._changed({old.id: old}, {old.id: new})
        return new

    def remove(self, key: int | str) -> Block:
        """Take out an entry of the world's own and return it; its id is free from now on. The caller makes
        sure no voxel holds it (see `voxedit.edit.remove_colour`). ValueError for air and built-in blocks."""
        self._check_unlocked()
        old = self[key]
        if old.id < len(_BUILTIN_BLOCKS):
            raise ValueError(f"the built-in block {old.name!r} stays in every palette")
        self._put(old.id, None)
        self._changed({old.id: old}, {old.id: None})
        return old

    def restore(self, entries: dict[int, Block | None]) -> None:
        """Put these entries back by id exactly as given (None: free the id), as one change: what undo and
        redo of palette edits do. ValueError (and nothing changed) for a built-in id or a name taken."""
        self._check_unlocked()
        before = {i: self._blocks[i] if i < len(self._blocks) else None for i in entries}
        names = {b.name: i for i, b in enumerate(self._blocks) if b is not None and i not in entries}
        for i, block in entries.items():
            if i < len(_BUILTIN_BLOCKS) and (block is None or block.name != _BUILTIN_BLOCKS[i].name):
                raise ValueError(f"id {i} is the built-in block {_BUILTIN_BLOCKS[i].name!r}")
            if block is not None and (block.id != i or names.setdefault(block.name, i) != i):
                raise ValueError(f"entry {block.name!r} cannot go back to id {i}")
        for i, block in entries.items():
            self._put(i, block)
        self._changed(before, dict(entries))

    def _put(self, block_id: int, block: Block | None) -> None:
        """Set one id's entry (None: free it), keeping the name index and no free ids at the end."""
        old = self._blocks[block_id] if block_id < len(self._blocks) else None
        if old is not None:
            del self._by_name[old.name]
        self._blocks.extend([None] * (block_id + 1 - len(self._blocks)))
        self._blocks[block_id] = block
        if block is not None:
            self._by_name[block.name] = block
        while self._blocks[-1] is None:
            self._blocks.pop()

    # ------------------------------------------------------------------- files
    def to_records(self) -> list[dict]:
        """The entries as JSON-ready records (`Block.to_record`), in id order, None for a free id: what a
        world file keeps."""
        return [None if b is None else b.to_record() for b in self._blocks]

    @classmethod
    def from_records(cls, records) -> Palette:
        """The palette `to_records` wrote; ValueError for anything else (a record of a wrong type or range,
        a built-in entry renamed or missing, a name used twice, more than 256 entries)."""
        if not isinstance(records, list) or not 1 <= len(records) <= MAX_BLOCKS:
            raise ValueError(f"a palette is a list of 1..{MAX_BLOCKS} records")
        blocks = []
        for i, record in enumerate(records):
            builtin = _BUILTIN_BLOCKS[i] if i < len(_BUILTIN_BLOCKS) else None
            if record is None and builtin is None:
                blocks.append(None)  # a free id
                continue
            block = Block.from_record(i, record)
            if builtin is not None and block.name != builtin.name:
                raise ValueError(f"palette record {i} renames the built-in block {builtin.name!r} to {block.name!r}")
            blocks.append(block)
        if blocks[0] != _AIR:
            raise ValueError("palette record 0 is not air")
        return cls(blocks)

    # ----------------------------------------------------------------- private
    def _changed(self, before: dict, after: dict) -> None:
        self._refresh()
        self.revision += 1
        self.events.changed.emit(PaletteChange(before, after))

    def _refresh(self) -> None:
        self._tables = tables = PaletteTables.of(self._entries())
        packed = np.zeros((MAX_BLOCKS, 4), np.float32)
        packed[:, :3] = tables.colors / np.float32(255)
        packed[:, 3] = tables.alpha
        packed.flags.writeable = False
        self._packed = packed

    def _free_name(self, base: str) -> str:
        name, n = base, 1
        while name in self._by_name:
            n += 1
            name = f"{base} {n}"
        return name

    def _check_unlocked(self) -> None:
        if self._locked:
            raise ValueError("the built-in palette does not change; a world's own palette does (world.palette)")


def _rgba(color, default_alpha: int = 255) -> tuple[int, int, int, int]:
    """RGB or RGBA bytes as an RGBA tuple; ValueError for anything else."""
    try:
        values = [int(c) for c in color]
        exact = all(v == c for v, c in zip(values, color))
    except (TypeError, ValueError):
        raise ValueError(f"a colour is 3 or 4 integers 0..255, got {color!r}") from None
    if not exact or len(values) not in (3, 4) or not all(0 <= v <= 255 for v in values):
        raise ValueError(f"a colour is 3 or 4 integers 0..255, got {color!r}")
    return tuple(values) if len(values) == 4 else (*values, default_alpha)


def hex_colour(rgba) -> str:
    """'#rrggbb' for an opaque colour, '#rrggbbaa' for a see-through one: how colours are named and shown."""
    return "#" + "".join(f"{v:02x}" for v in (rgba if rgba[3] < 255 else rgba[:3]))


def _make_block(
    block_id: int, name: str, rgba, opaque: bool | None, emission: int, alpha: float | None = None
) -> Block:
    """A checked Block; `alpha` (a float) keeps a built-in's own value where the byte is its byte."""
    if not isinstance(name, str) or not name or name != name.strip() or _CONTROL.search(name):
        raise ValueError(f"a block's name is non-empty text without surrounding spaces, got {name!r}")
    if isinstance(emission, bool) or not isinstance(emission, (int, np.integer)) or not 0 <= emission <= MAX_LIGHT:
        raise ValueError(f"emission must be 0..{MAX_LIGHT}, got {emission!r}")
    r, g, b, a = _rgba(rgba)
    if a == 0:
        raise ValueError("a colour's alpha must be 1..255 (0 would be invisible)")
    see_through = a < 255
    opaque = not see_through if opaque is None else bool(opaque)
    if opaque and see_through:
        raise ValueError(f"a see-through colour (alpha {a}) cannot be opaque")
    alpha = a / 255 if alpha is None else float(alpha)
    return Block(int(block_id), name, (r, g, b), opaque, int(emission), alpha)


_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


def _builtin(name: str, color, opaque: bool, emission: int = 0, alpha: float = 1.0) -> Block:
    block = Block(len(_BUILTIN_LIST), name, color, opaque, emission, alpha)
    _BUILTIN_LIST.append(block)
    return block


_BUILTIN_LIST: list[Block] = []
_AIR = _builtin("air", (0, 0, 0), opaque=False)
AIR = _AIR.id
STONE = _builtin("stone", (125, 125, 125), opaque=True).id
DIRT = _builtin("dirt", (134, 96, 67), opaque=True).id
GRASS = _builtin("grass", (95, 159, 53), opaque=True).id
SAND = _builtin("sand", (219, 207, 163), opaque=True).id
SNOW = _builtin("snow", (240, 246, 250), opaque=True).id
WATER = _builtin("water", (48, 96, 200), opaque=False, alpha=0.62).id
WOOD = _builtin("wood", (102, 76, 48), opaque=True).id
LEAVES = _builtin("leaves", (58, 120, 40), opaque=False).id
TORCH = _builtin("torch", (255, 200, 80), opaque=False, emission=14).id
GLOWSTONE = _builtin("glowstone", (250, 215, 120), opaque=True, emission=15).id
GRAVEL = _builtin("gravel", (136, 126, 126), opaque=True).id
PLANKS = _builtin("planks", (180, 144, 90), opaque=True).id
BRICK = _builtin("brick", (150, 74, 58), opaque=True).id
GLASS = _builtin("glass", (200, 230, 240), opaque=False, alpha=0.35).id
LAVA = _builtin("lava", (230, 90, 20), opaque=True, emission=15).id
_BUILTIN_BLOCKS: tuple[Block, ...] = tuple(_BUILTIN_LIST)

#: the built-in palette: what a new world starts with, and what the module-level helpers describe
BUILTIN = Palette()
BUILTIN._locked = True

#: the built-in palette's tables (read-only): OPAQUE[id] is 1 where that block is opaque, and unused ids
#: count as opaque (see PaletteTables); EMISSION[id] is its block light, ALPHA[id] its display opacity
#: (1 for all but see-through blocks such as water), SEE_THROUGH[id] whether it is drawn in the see-through pass
OPAQUE = BUILTIN.opaque
EMISSION = BUILTIN.emission
ALPHA = BUILTIN.alpha
SEE_THROUGH = BUILTIN.tables.see_through


def block_id(name: str) -> int:
    """The id of the built-in block called `name`; ValueError if there is none."""
    return BUILTIN.id_of(name)


def get_block(key: int | str) -> Block:
    """The built-in block with this id or name; ValueError if there is none."""
    return BUILTIN[key]


__all__ = [
    "ALPHA",
    "BUILTIN",
    "EMISSION",
    "MAX_BLOCKS",
    "MAX_LIGHT",
    "OPAQUE",
    "SEE_THROUGH",
    "Block",
    "Palette",
    "PaletteChange",
    "PaletteTables",
    "block_id",
    "get_block",
    "hex_colour",
]
