"""The editing tools of the window: brush strokes, the paint bucket and light placement, recorded on a QUndoStack.

A tool is a small state machine: press starts a stroke, drags add dabs no
closer than the spacing, release ends it. Every dab goes through the core's
commit path (`voxedit.edit`), so relighting, chunk versions and background
remeshing follow by themselves; the whole stroke becomes one undo command.
Esc while dragging aborts the stroke and undoes it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PySide6 import QtCore, QtGui

from voxedit.blocks import EMISSION, block_id
from voxedit.edit import Brush, EditGroup, Fill, Hit, pick
from voxedit.edit.fill import FILL_LIMIT, FILL_REACH
from voxedit.ui.viewport import Tool, Viewport

PICK_DISTANCE = 400.0


class StrokeCommand(QtGui.QUndoCommand):
    """A finished stroke: it was applied while drawing, so the first redo does nothing."""

    def __init__(self, viewport: Viewport, group: EditGroup, text: str):
        super().__init__(text)
        self._viewport = viewport
        self._group = group
        self._applied = True

    def redo(self) -> None:
        if self._applied:
            self._applied = False
            return
        self._group.redo(self._viewport.world)

    def undo(self) -> None:
        self._group.undo(self._viewport.world)


@dataclass
class BrushSettings:
    shape: str = "sphere"
    radius: int = 2
    mode: str = "add"
    block: int = block_id("stone")
    mirror_x: int | None = None  # mirror across the plane x = value + 0.5 (a voxel's centre)
    mirror_z: int | None = None


class _StrokeTool(Tool):
    """Shared press / drag / release handling; subclasses say what one dab does."""

    name = "stroke"

    def __init__(self, controller: EditController):
        self.controller = controller
        self._group: EditGroup | None = None
        self._last: np.ndarray | None = None

    @property
    def viewport(self) -> Viewport:
        return self.controller.viewport

    def _hit(self, x, y) -> Hit | None:
        origin, direction = self.viewport.ray(x, y)
        return pick(self.viewport.world, origin, direction, PICK_DISTANCE)

    def press(self, x, y) -> None:
        self._group = EditGroup()
        self._last = None
        self._dab_at(x, y)

    def drag(self, x, y) -> None:
        if self._group is not None:
            self._dab_at(x, y)
        self.hover(x, y)

    def release(self) -> None:
        group, self._group = self._group, None
        if group is not None and group.changed:
            self.controller.undo_stack.push(StrokeCommand(self.viewport, group, self.describe()))

    def abort(self) -> None:
        group, self._group = self._group, None
        if group is not None:
            group.undo(self.viewport.world)

    def _dab_at(self, x, y) -> None:
        hit = self._hit(x, y)
        if hit is None:
            return
        target = np.array(self.target(hit))
        if self._last is not None and np.abs(target - self._last).max() < self.spacing():
            return
        self._last = target
        self.dab(hit, tuple(int(v) for v in target))

    def spacing(self) -> float:
        return 1.0

    def mirrored(self, centre) -> list[tuple[int, int, int]]:
        """The centre and its mirror images across the mirror planes the Brush dock enables."""
        centres = {tuple(centre)}
        s = self.controller.brush
        if s.mirror_x is not None:
            centres |= {(2 * s.mirror_x - x, y, z) for x, y, z in centres}
        if s.mirror_z is not None:
            centres |= {(x, y, 2 * s.mirror_z - z) for x, y, z in centres}
        return sorted(centres)

    def hover(self, x, y) -> None:
        """Tint the one voxel a click would act on."""
        hit = self._hit(x, y)
        self.viewport.set_setting("preview", None if hit is None else (*self.target(hit), 0, "cube"))

    def target(self, hit: Hit): ...
    def dab(self, hit: Hit, target) -> None: ...
    def describe(self) -> str: ...


class BrushTool(_StrokeTool):
    name = "brush"

    @property
    def settings(self) -> BrushSettings:
        return self.controller.brush

    def brush(self) -> Brush:
        s = self.settings
        return Brush(s.shape, s.radius, s.mode, None if s.mode == "remove" else s.block)

    def target(self, hit: Hit):
        return hit.outside if self.settings.mode == "add" else hit.voxel

    def spacing(self) -> float:
        return max(1.0, self.settings.radius * 0.75)

    def dab(self, hit: Hit, target) -> None:
        brush = self.brush()
        for centre in self.mirrored(target):
            self._group.add(brush.apply(self.viewport.world, centre))

    def hover(self, x, y) -> None:
        hit = self._hit(x, y)
        preview = None
        if hit is not None:
            cx, cy, cz = self.target(hit)
            preview = (cx, cy, cz, self.settings.radius, self.settings.shape)
        self.viewport.set_setting("preview", preview)

    def describe(self) -> str:
        s = self.settings
        return f"{s.mode.capitalize()} {s.shape} r{s.radius}"


class LightTool(_StrokeTool):
    """Places or removes light-emitting blocks (torches, glowstone, lava), one per click."""

    name = "light"

    def target(self, hit: Hit):
        return hit.outside if self.controller.light_mode == "place" else hit.voxel

    def spacing(self) -> float:
        return 1.0e9  # one light per press

    def dab(self, hit: Hit, target) -> None:
        world = self.viewport.world
        if self.controller.light_mode == "place":
            brush = Brush("cube", 0, "add", self.controller.light_block)
        elif EMISSION[world.get_voxel(*target)] > 0:
            brush = Brush("cube", 0, "remove")
        else:
            return
        self._group.add(brush.apply(world, target))

    def describe(self) -> str:
        return "Place light" if self.controller.light_mode == "place" else "Remove light"


class FillTool(_StrokeTool):
    """The paint bucket: a click gives the chosen block to the face-connected body of the voxel under the cursor."""

    name = "fill"

    def target(self, hit: Hit):
        return hit.voxel

    def spacing(self) -> float:
        return 1.0e9  # one fill per press

    def dab(self, hit: Hit, target) -> None:
        fill = Fill(self.controller.brush.block)
        results = [fill.apply(self.viewport.world, centre) for centre in self.mirrored(target)]
        for result in results:
            self._group.add(result.edit)
        filled = f"Filled {sum(r.edit.changed for r in results):,} voxels"
        if any(r.stopped_early for r in results):
            filled += f" and stopped: a fill reaches {FILL_REACH} voxels out and fills at most {FILL_LIMIT:,}"
        self.controller.message.emit(filled)

    def describe(self) -> str:
        return "Fill"


class EditController(QtCore.QObject):
    """The window's editing state: the active tool, brush settings, chosen block, undo stack."""

    block_changed = QtCore.Signal(int)
    tool_changed = QtCore.Signal(str)
    #: a line for the status bar about what a tool just did
    message = QtCore.Signal(str)

    def __init__(self, viewport: Viewport, parent=None):
        super().__init__(parent)
        self.viewport = viewport
        self.undo_stack = QtGui.QUndoStack(self)
        self.brush = BrushSettings()
        self.light_block = block_id("torch")
        self.light_mode = "place"
        self.tools = {"brush": BrushTool(self), "fill": FillTool(self), "light": LightTool(self)}
        self.set_tool("brush")

    def set_tool(self, name: str) -> None:
        self.viewport.tool = self.tools[name]
        self.viewport.set_setting("preview", None)
        self.tool_changed.emit(name)

    def set_block(self, block: int) -> None:
        self.brush.block = block
        self.block_changed.emit(block)

    def push_done(self, group: EditGroup, text: str) -> None:
        """Record an edit that has already been applied (an import) as one undo step."""
        if group.changed:
            self.undo_stack.push(StrokeCommand(self.viewport, group, text))

    def abort_stroke(self) -> None:
        self.viewport.tool.abort()
