"""The editing tools as small state machines: press, drag, release (one stroke, one undo step), hover, abort.

They take rays (origin, direction) rather than pixels, so the window, a
script or a test drive them alike; the view turns a pointer into a ray.
Every dab goes through the core's commit path (`voxedit.edit`), so
relighting, chunk versions and remeshing follow by themselves, and the
session's history collects a stroke's dabs into one step.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from voxedit.edit import Brush, Fill, Hit, pick
from voxedit.edit.fill import FILL_LIMIT, FILL_REACH
from voxedit.session.settings import BrushSettings
from voxedit.session.tool_registry import ToolHost, register_tool

PICK_DISTANCE = 400.0
#: how the preview shows what a click would do: add, remove, and the rest (paint takes the block's colour)
PREVIEW_TINTS = {"add": (0.35, 0.95, 0.45), "remove": (1.0, 0.3, 0.25), "other": (1.0, 1.0, 0.85)}


class Tool:
    """What the left button does. Rays are (origin, direction) pairs in world space; `modifiers` names the
    keys held at a press ("ctrl")."""

    name = "tool"

    def press(self, ray, modifiers=()) -> None: ...
    def drag(self, ray) -> None: ...
    def release(self) -> None: ...
    def hover(self, ray) -> None: ...
    def abort(self) -> None: ...

    def leave(self) -> None:
        """Another tool takes over: finish or drop what this one was doing."""
        self.abort()


def aim(session: ToolHost, ray) -> Hit | None:
    """What a ray points at: the first voxel it meets, or on an empty canvas the ground grid (as if the
    grid were the top of solid cells), so the first click can add a voxel there."""
    hit = pick(session.world, *ray, PICK_DISTANCE)
    canvas = session.canvas
    if hit is not None or canvas is None:
        return hit
    cell = cell_on_plane(ray, 1, canvas.ground, canvas.ground)
    if cell is None:
        return None
    distance = float(np.linalg.norm(np.add(cell, 0.5) - np.asarray(ray[0], float)))
    return Hit((cell[0], canvas.ground - 1, cell[2]), 2, distance, grid=True) if distance <= PICK_DISTANCE else None


class StrokeTool(Tool):
    """Shared press / drag / release handling; subclasses say where a dab goes and what it does."""

    def __init__(self, session: ToolHost):
        self.session = session
        self._last: np.ndarray | None = None

    def _hit(self, ray) -> Hit | None:
        return aim(self.session, ray)

    def press(self, ray, modifiers=()) -> None:
        self.session.history.begin_stroke(self.describe())
        self._last = None
        hit = self._hit(ray)
        if hit is not None:
            self.begin(hit)
            self._dab_at(self.target(hit), hit)

    def drag(self, ray) -> None:
        if self.session.history.in_stroke:
            target = self.drag_target(ray)
            if target is not None:
                self._dab_at(*target)
        self.hover(ray)

    def release(self) -> None:
        self.session.history.end_stroke()

    def abort(self) -> None:
        self.session.history.abort_stroke()

    def _dab_at(self, target, hit: Hit) -> None:
        target = np.array(target)
        if self._last is not None and np.abs(target - self._last).max() < self.spacing():
            return
        self._last = target
        self.dab(hit, tuple(int(v) for v in target))

    def begin(self, hit: Hit) -> None:
        """A stroke starts on `hit`."""

    def drag_target(self, ray) -> tuple | None:
        """(target, hit) of a dab while dragging, or None; by default what the ray meets."""
        hit = self._hit(ray)
        return None if hit is None else (self.target(hit), hit)

    def spacing(self) -> float:
        return 1.0

    def hover(self, ray) -> None:
        """Tint the one voxel a click would act on."""
        hit = self._hit(ray)
        self.session.view.render = replace(
            self.session.view.render,
            preview=None if hit is None else (*self.target(hit), 0, "cube", PREVIEW_TINTS["other"]),
        )

    def target(self, hit: Hit): ...
    def dab(self, hit: Hit, target) -> None: ...
    def describe(self) -> str: ...


@register_tool(
    "brush",
    "&Brush",
    "B",
    "Brush: click or drag to add, remove or paint; Tab changes the mode, [ and ] the size",
    order=10,
)
class BrushTool(StrokeTool):
    """Brush strokes. An add stroke keeps the surface it started on: its dabs land on the plane of the first
    face, as in MagicaVoxel's and Goxel's drag, instead of each on the last one (climbing to the camera)."""

    def __init__(self, session: ToolHost):
        super().__init__(session)
        self._plane: tuple[int, int, int] | None = None  # the add stroke's (axis, layer of cells, face plane)

    @property
    def settings(self) -> BrushSettings:
        return self.session.tools.brush

    def target(self, hit: Hit):
        return hit.outside if self.settings.mode == "add" else hit.voxel

    def begin(self, hit: Hit) -> None:
        axis, layer = hit.face // 2, hit.outside[hit.face // 2]
        face_plane = layer if hit.face % 2 == 0 else layer + 1  # the face between the hit voxel and the layer
        self._plane = (axis, layer, face_plane) if self.settings.mode == "add" else None

    def drag_target(self, ray):
        if self._plane is None:
            return super().drag_target(ray)
        cell = cell_on_plane(ray, *self._plane)
        return None if cell is None else (cell, None)

    def spacing(self) -> float:
        return max(1.0, self.settings.radius * 0.75)

    def dab(self, hit: Hit, target) -> None:
        brush = self.settings.brush()
        for centre in self.settings.mirrored(target):
            self.session.history.add(brush.apply(self.session.world, centre))

    def hover(self, ray) -> None:
        hit = self._hit(ray)
        preview = None
        if hit is not None:
            preview = (*self.target(hit), self.settings.radius, self.settings.shape, self.tint())
        self.session.view.render = replace(self.session.view.render, preview=preview)

    def tint(self) -> tuple[float, float, float]:
        """The preview's colour by mode: paint shows the block's own colour."""
        mode = self.settings.mode
        if mode == "paint":
            return tuple(c / 255 for c in self.session.world.palette[self.settings.block].color)
        return PREVIEW_TINTS[mode]

    def describe(self) -> str:
        return self.settings.brush().label


@register_tool(
    "light", "&Light", "T", "Light: click to place or remove a light source (the Lights dock says which)", order=30
)
class LightTool(StrokeTool):
    """Places or removes light-emitting blocks (torches, glowstone, lava), one per click."""

    def target(self, hit: Hit):
        return hit.outside if self.session.tools.light.mode == "place" else hit.voxel

    def spacing(self) -> float:
        return math.inf  # one light per press

    def dab(self, hit: Hit, target) -> None:
        world = self.session.world
        if self.session.tools.light.mode == "place":
            if self.session.tools.light.block is None:
                self.session.events.message.emit("No colour of the palette gives off light: give one a light level")
                return
            brush = Brush("cube", 0, "add", self.session.tools.light.block)
        elif world.palette.emission[world.get_voxel(*target)] > 0:
            brush = Brush("cube", 0, "remove")
        else:
            return
        self.session.history.add(brush.apply(world, target))

    def describe(self) -> str:
        return "Place light" if self.session.tools.light.mode == "place" else "Remove light"


@register_tool("fill", "&Fill", "G", "Fill: click a voxel to give its connected body the chosen block", order=20)
class FillTool(StrokeTool):
    """The paint bucket: a click gives the chosen block to the face-connected body of the voxel under the cursor."""

    def target(self, hit: Hit):
        return hit.voxel

    def spacing(self) -> float:
        return math.inf  # one fill per press

    def dab(self, hit: Hit, target) -> None:
        if hit.grid:  # the ground grid of an empty canvas: nothing to fill
            return
        fill = Fill(self.session.tools.brush.block)
        results = [fill.apply(self.session.world, centre) for centre in self.session.tools.brush.mirrored(target)]
        for result in results:
            self.session.history.add(result.edit)
        filled = f"Filled {sum(r.edit.changed for r in results):,} voxels"
        if any(r.stopped_early for r in results):
            filled += f" and stopped: a fill reaches {FILL_REACH} voxels out and fills at most {FILL_LIMIT:,}"
        self.session.events.message.emit(filled)

    def describe(self) -> str:
        return "Fill"


@register_tool("eyedropper", "&Eyedropper", "I", "Eyedropper: click a voxel to take its block", order=50)
class EyedropperTool(Tool):
    """A click takes the block under the cursor as the current block (I), then hands back to the tool it
    was chosen from; Alt+click does the same with any tool."""

    def __init__(self, session: ToolHost):
        self.session = session
        self.returning = "brush"

    def press(self, ray, modifiers=()) -> None:
        if self.session.colours.pick(ray) is not None:
            self.session.tools.name = self.returning

    def hover(self, ray) -> None:
        hit = aim(self.session, ray)
        if hit is None or hit.grid:
            self.session.view.render = replace(
                self.session.view.render, preview=None
            )  # nothing to take: the sky, or an empty canvas's ground grid
            return
        self.session.view.render = replace(
            self.session.view.render, preview=(*hit.voxel, 0, "cube", PREVIEW_TINTS["other"])
        )


def cell_on_plane(ray, axis: int, layer: int, plane: float) -> tuple[int, int, int] | None:
    """The cell of layer `layer` along `axis` in front of the point where the ray crosses the plane
    (axis = `plane`), or None when it never does (parallel, or behind the origin)."""
    origin, direction = (np.asarray(v, float) for v in ray)
    if abs(direction[axis]) < 1e-9:
        return None
    t = (plane - origin[axis]) / direction[axis]
    if t <= 0:
        return None
    point = origin + t * direction
    cell = [math.floor(v) for v in point]
    cell[axis] = layer
    return tuple(cell)
