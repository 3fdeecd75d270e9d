"""The session's colours (`session.colours`): the world's palette edited as undo steps, its order on screen,
and the eyedropper.

It works on the session's world, history, brush and events. Every change of
the palette (from here, an undo, an import, a script's `world.palette.add`)
goes out as the session's `palette_changed`; after it, and after the world
is replaced, the brush paints with an entry the palette has (stone when its
own went) and the light tool places one that gives off light (None when no
entry does).
"""

from __future__ import annotations

import colorsys
from dataclasses import replace
from pathlib import Path

from voxedit import edit
from voxedit.blocks import Block, PaletteChange
from voxedit.session.tools import aim
from voxedit.storage import read_palette, write_palette
from voxedit.world import palette_effects

PALETTE_SORTS = ("id", "hue")


class ColourActions:
    """The palette's commands of one session, and the order its dock shows the palette in (`sort`)."""

    def __init__(self, session, sort: str = "id"):
        self.session = session
        self._sort = sort
        self._followed = None  # the palette whose changes this hears

    @property
    def palette(self):
        """The world's palette (what its voxels mean)."""
        return self.session.world.palette

    # ------------------------------------------------------------- reading
    @property
    def sort(self) -> str:
        """The dock's order: "id" (the order entries were added in) or "hue" (greys last); setting it redraws."""
        return self._sort

    @sort.setter
    def sort(self, sort: str) -> None:
        if sort not in PALETTE_SORTS:
            raise ValueError(f"unknown palette order {sort!r}; use one of {PALETTE_SORTS}")
        self._sort = sort
        self.session.events.palette_changed.emit(None)

    def swatch_ids(self) -> list[int]:
        """Every entry but air, in the order the palette dock shows them (keys 1-9 take the first nine)."""
        blocks = self.palette.blocks()[1:]
        if self._sort == "hue":
            blocks = sorted(blocks, key=_hue_order)
        return [b.id for b in blocks]

    def emitters(self) -> list[Block]:
        """The entries that give off light, for the light tool."""
        return [b for b in self.palette if b.emission]

    def in_use(self, key: int | str) -> bool:
        """Whether any voxel of the world holds this entry (chunks still in the file included)."""
        return bool(palette_effects.chunks_using(self.session.world, {self.palette.resolve(key)}))

    # ------------------------------------------------------------ changing
    def add(self, color, name: str | None = None, emission: int = 0, *, opaque: bool | None = None) -> int:
        """Add an entry to the palette as one undo step, and paint with it (undone, the brush goes back to
        the block it had); returns its id."""
        session = self.session
        block_id, palette_edit = edit.add_colour(session.world, color, name, emission, opaque=opaque)
        step = edit.EditGroup([palette_edit, _BrushBlock(session, session.tools.brush.block, block_id)])
        session.history.push(step, f"Add colour {self.palette[block_id].name}")
        session.set_block(block_id)
        return block_id

    def edit(self, key: int | str, **changes) -> Block:
        """Change an entry's colour, name, emission or opacity (see `Palette.update`) as one undo step."""
        palette_edit = edit.update_colour(self.session.world, key, **changes)
        block = next(iter(palette_edit.after.values()))
        self.session.history.push(palette_edit, f"Edit colour {block.name}")
        return block

    def delete(self, key: int | str, replacement: int | str | None = None) -> None:
        """Take an entry out of the palette as one undo step; where voxels hold it, `replacement` takes their
        place (ValueError without one: `in_use` says whether it is needed)."""
        session, block = self.session, self.palette[key]
        step = edit.EditGroup()
        if session.tools.brush.block == block.id and replacement is not None:  # undone, the brush takes it up again
            step.add(_BrushBlock(session, block.id, self.palette.resolve(replacement)))
            session.set_block(replacement)
        step.add(edit.remove_colour(session.world, key, replacement))
        session.history.push(step, f"Delete colour {block.name}")

    def import_palette(self, path) -> str:
        """Add the colours of a .gpl or palette .png file that the palette lacks, as one undo step; returns a
        sentence saying what happened. PaletteFileError for a file that cannot be read."""
        colours = read_palette(path)
        palette, added, merged = self.palette, [], 0
        present = {b.rgba for b in palette.blocks()[1:] if not b.emission}
        try:
            for rgba, name in colours:
                if rgba in present:
                    continue
                if not palette.free:
                    merged += 1
                    continue
                added.append(palette.add(rgba, None if name is None or name in palette else name))
                present.add(rgba)
        finally:  # whatever went in is one undo step, even if a later colour is refused
            step = edit.added_entries(self.session.world, added)
            self.session.history.push(step, f"Import palette {Path(path).name}")
        return _import_sentence(Path(path).name, len(colours), len(added), merged)

    def export_palette(self, path) -> None:
        """Write the palette (air left out) as a GIMP .gpl or a MagicaVoxel 256 x 1 .png, by the suffix."""
        write_palette(self.palette, path)

    def record_adding(self, added, change, text: str) -> None:
        """Record `change` and the palette entries it added (ids) as one undo step: undone, they go too."""
        group = edit.EditGroup()
        group.add(edit.added_entries(self.session.world, added))
        group.add(change)
        self.session.history.push(group, text)

    # ----------------------------------------------------------- eyedropper
    def pick(self, ray) -> int | None:
        """The eyedropper: the block under `ray` becomes the current block; returns it (None: nothing there)."""
        session = self.session
        hit = aim(session, ray)
        if hit is None or hit.grid:
            return None
        block_id = session.world.get_voxel(*hit.voxel)
        session.set_block(block_id)
        session.events.message.emit(f"Picked {self.palette[block_id].name}")
        return block_id

    # ------------------------------------------------------------ following
    def follow(self) -> None:
        """Hear the palette of the session's (new) world from now on, and no longer the one heard before."""
        if self._followed is not None:
            self._followed.events.changed.disconnect(self._on_palette_changed)
        self._followed = self.palette
        self._followed.events.changed.connect(self._on_palette_changed)
        self._keep_tools_valid()

    def _on_palette_changed(self, change: PaletteChange) -> None:
        self._keep_tools_valid()
        self.session.events.palette_changed.emit(change)

    def _keep_tools_valid(self) -> None:
        """Keep the brush and the light tool on entries the palette has (and, for the light, that glow)."""
        session = self.session
        if session.tools.brush.block not in self.palette:
            session.set_block("stone")
        light = session.tools.light.block
        if light is None or light not in self.palette or not self.palette[light].emission:
            emitters = self.emitters()
            if (emitters[0].id if emitters else None) != light:
                session.tools.light = replace(session.tools.light, block=emitters[0].id if emitters else None)


def _hue_order(block: Block) -> tuple:
    """Colours by hue, then by brightness; greys (hardly any saturation) after every colour, dark to light."""
    h, s, v = colorsys.rgb_to_hsv(*(c / 255 for c in block.color))
    return (1, v, 0) if s < 0.12 else (0, round(h * 36), v)


class _BrushBlock:
    """The current block a palette step moved the brush from and to, kept with the step so that its undo
    and redo move the brush back and forth too (undoing an added colour paints with what came before it).
    Placed in its step where the block it moves to exists when it runs (groups undo in reverse)."""

    changed = 1
    nbytes = 0

    def __init__(self, session, before: int, after: int):
        self.session, self.before, self.after, self.chunks = session, before, after, set()

    def undo(self, world) -> set:
        self._take(world, self.before)
        return set()

    def redo(self, world) -> set:
        self._take(world, self.after)
        return set()

    def _take(self, world, block: int) -> None:
        if world is self.session.world and block in world.palette:
            self.session.set_block(block)


def _import_sentence(name: str, count: int, added: int, merged: int) -> str:
    sentence = f"{name}: {added} of {count} colours added"
    if count - added - merged:
        sentence += f", {count - added - merged} already in the palette"
    if merged:
        sentence += f", {merged} left out: the palette is full"
    return sentence
