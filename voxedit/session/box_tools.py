"""The tools that work on boxes: the selection tool (a box drawn on a face, then a height; or the wand)
and the paste preview (a clip that follows the cursor, resting on the face under it).

As the brush tools, they take rays, so the window, scripts and tests drive them alike.
"""

from __future__ import annotations

import numpy as np

from voxedit.edit import Box, Clip, Hit, Selection, select_connected
from voxedit.session.tool_registry import ToolHost, register_tool
from voxedit.session.tools import Tool, aim, cell_on_plane
from voxedit.world import WORLD_HEIGHT


@register_tool(
    "select",
    "&Select",
    "M",
    "Select: drag on a face for the base, then drag again for the height; Ctrl+drag adds",
    order=40,
)
class SelectTool(Tool):
    """MagicaVoxel's box tool: a drag on a face draws the base rectangle on that face's plane, then a second
    drag sets the height along the face's normal. The wand selects the connected body of a block instead.
    The result replaces, adds to (Ctrl, or the mode "add") or takes from ("subtract") the selection."""

    def __init__(self, session: ToolHost):
        self.session = session
        self._stage = "idle"  # idle, base (dragging it), height (base done, waiting for or in the height drag)
        self._before: Selection | None = None  # the selection the operation started from
        self._mode = "new"
        self._face: tuple[int, int, int] | None = None  # (axis, layer of cells, face plane) of the base
        self._start = None
        self._base: Box | None = None
        self._anchor = 0.0

    @property
    def drawing(self) -> bool:
        """Whether a box is being drawn (its base, or the height after it)."""
        return self._stage != "idle"

    def press(self, ray, modifiers=()) -> None:
        if self._stage == "height":
            self._anchor = self._height_at(ray)
            self._stage = "raising"
            return
        hit = aim(self.session, ray)
        if hit is None:
            return
        self._before = self.session.selection
        self._mode = "add" if "ctrl" in modifiers else self.session.tools.selection_mode
        if self.session.tools.selection_shape == "wand":
            if not hit.grid:
                self._show(select_connected(self.session.world, hit.voxel))
            return
        axis = hit.face // 2
        # on a face, its cells; on an empty canvas's grid, the layer of cells the grid holds up
        start = hit.outside if hit.grid else hit.voxel
        layer = start[axis]
        self._face = (axis, layer, hit.outside[axis] if hit.face % 2 == 0 else layer)
        self._start = start
        self._stage = "base"
        self._show_box(Box.around(start, start))

    def drag(self, ray) -> None:
        if self._stage == "base":
            cell = cell_on_plane(ray, *self._face)
            if cell is not None:  # a base drawn on a side face stops at the top and bottom of the world
                x, y, z = cell
                self._show_box(Box.around(self._start, (x, min(max(y, 0), WORLD_HEIGHT - 1), z)))
        elif self._stage == "raising":
            self._show_box(self._raised(round(self._height_at(ray) - self._anchor)))

    def release(self) -> None:
        if self._stage == "base":
            self._base = self._last_box
            self._stage = "height"  # the next drag sets the height; a plain click keeps one layer
        elif self._stage == "raising":
            self._stage = "idle"

    def abort(self) -> None:
        """Esc while drawing: back to the selection from before."""
        if self._stage != "idle":
            self._stage = "idle"
            self.session.select(self._before)

    def leave(self) -> None:
        self._stage = "idle"  # a box being drawn is kept as it is

    def _height_at(self, ray) -> float:
        """Where along the base's normal the ray passes closest to the line through the base's centre."""
        axis = self._face[0]
        normal = np.zeros(3)
        normal[axis] = 1.0
        centre = np.asarray(self._base.centre)
        origin, direction = (np.asarray(v, float) for v in ray)
        b = float(normal @ direction)
        w = centre - origin
        denominator = 1.0 - b * b
        if denominator < 1e-9:
            return self._anchor
        return float((b * (direction @ w) - normal @ w) / denominator)

    def _raised(self, height: int) -> Box:
        """The base grown `height` cells along its normal (the other way when negative)."""
        axis = self._face[0]
        lo, hi = list(self._base.lo), list(self._base.hi)
        if height >= 0:
            hi[axis] += height
        else:
            lo[axis] += height
        lo[1], hi[1] = max(0, lo[1]), min(WORLD_HEIGHT, hi[1])
        return Box(tuple(lo), tuple(hi))

    def _show_box(self, box: Box) -> None:
        self._last_box = box
        self._show(Selection(box))

    def _show(self, drawn: Selection) -> None:
        before = self._before
        self.session.select(drawn if before is None else before.combined(drawn, self._mode))


@register_tool(
    "paste", None, None, "Paste: click to place the clip; R turns it, X and Z flip it, Esc cancels", order=60
)
class PasteTool(Tool):
    """A clip shown where a click would paste it, resting on the face under the cursor; R turns it, X and Z
    flip it, a click places it (in the session's paste mode), Esc puts it away."""

    def __init__(self, session: ToolHost):
        self.session = session
        self.clip: Clip | None = None
        self.at: tuple[int, int, int] | None = None
        self.label = "Paste"
        self._return_to = "brush"

    def begin(self, clip: Clip, return_to: str, label: str = "Paste") -> None:
        self.clip, self.at, self._return_to, self.label = clip, None, return_to, label

    def hover(self, ray) -> None:
        hit = aim(self.session, ray)
        if hit is not None and self.clip is not None:
            self.at = resting_place(hit, self.clip.shape)
            self.session.events.paste_preview_changed.emit(self.clip, self.at)

    def press(self, ray, modifiers=()) -> None:
        self.hover(ray)
        if self.at is not None:
            self.session.paste(self.clip, self.at, self.session.tools.paste_mode, label=self.label)
            self.abort()

    def turn(self, k: int = 1) -> None:
        self._change(self.clip.rotated(k))

    def flip(self, axis: int) -> None:
        self._change(self.clip.flipped(axis))

    def _change(self, clip: Clip) -> None:
        self.clip = clip
        self.session.events.paste_preview_changed.emit(clip, self.at)

    def abort(self) -> None:
        """Put the clip away and go back to the tool from before."""
        self.session.tools.name = self._return_to

    def leave(self) -> None:
        self.clip, self.at = None, None
        self.session.events.paste_preview_changed.emit(None, None)


def resting_place(hit: Hit, shape) -> tuple[int, int, int]:
    """Where a box of `shape` rests against the face of `hit`, on its outside, centred on the cell there
    (and kept inside the world's height)."""
    axis, positive = hit.face // 2, hit.face % 2 == 0
    at = [c - s // 2 for c, s in zip(hit.outside, shape)]
    at[axis] = hit.outside[axis] if positive else hit.outside[axis] - shape[axis] + 1
    at[1] = max(0, min(at[1], WORLD_HEIGHT - shape[1]))
    return tuple(int(v) for v in at)
