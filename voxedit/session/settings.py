"""The session's settings as evented models, as napari's Camera is one: fields only, each emitting
`model.events.<field>` with (new, old) when it is set to a new value, and refusing a bad value.

`ToolSettings` (`session.tools`) holds what the tools do: the active tool's
name, the brush, the light tool's block and mode, how a drawn selection
combines and what it selects, and whether a paste replaces. `ViewSettings`
(`session.view`) holds how the world is looked at: the camera and its mode,
the render settings, the render distance, the flying speed and whether
culling is frozen. The
window's docks, menus and viewport read and write these fields and follow
their events; no setting lives only in a widget, and setting one from a
script is all it takes (`session.tools.brush = replace(session.tools.brush,
radius=4)`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from psygnal import evented

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.edit import Brush
from voxedit.render_settings import RenderSettings
from voxedit.session.tool_registry import tool_info

SELECTION_MODES = ("new", "add", "subtract")
SELECTION_SHAPES = ("box", "wand")
CAMERA_MODES = ("fly", "orbit")
#: the flying speed's range, blocks per second (the wheel steps through it)
SPEED_RANGE = (1.0, 400.0)
#: the most chunks of full detail around the camera
MAX_RENDER_DISTANCE = 64


@dataclass(frozen=True)
class BrushSettings:
    shape: str = "sphere"
    radius: int = 2
    mode: str = "add"
    block: int = block_id("stone")
    mirror_x: int | None = None  # mirror across the plane x = value + 0.5 (a voxel's centre)
    mirror_z: int | None = None

    def brush(self) -> Brush:
        return Brush(self.shape, self.radius, self.mode, None if self.mode == "remove" else self.block)

    def mirrored(self, centre) -> list[tuple[int, int, int]]:
        """The centre and its mirror images across the enabled mirror planes."""
        centres = {tuple(centre)}
        if self.mirror_x is not None:
            centres |= {(2 * self.mirror_x - x, y, z) for x, y, z in centres}
        if self.mirror_z is not None:
            centres |= {(x, y, 2 * self.mirror_z - z) for x, y, z in centres}
        return sorted(centres)


@dataclass(frozen=True)
class LightSettings:
    block: int | None = block_id("torch")  # None: no entry of the palette gives off light
    mode: str = "place"  # or "remove"


def _choice(name: str, choices: tuple):
    def check(value) -> None:
        if value not in choices:
            raise ValueError(f"unknown {name} {value!r}; use one of {choices}")

    return check


def _kind(name: str, kind: type):
    def check(value) -> None:
        if not isinstance(value, kind):
            raise TypeError(f"{name} must be a {kind.__name__}, got {value!r}")

    return check


def _brush(value) -> None:
    _kind("brush", BrushSettings)(value)
    if type(value.block) is not int:
        raise TypeError(f"the brush's block is an id (session.set_block takes names), got {value.block!r}")
    value.brush()  # the Brush checks shape, mode, radius and block


def _light(value) -> None:
    _kind("light", LightSettings)(value)
    _choice("light mode", ("place", "remove"))(value.mode)


def _distance(value) -> None:
    if type(value) is not int or not 1 <= value <= MAX_RENDER_DISTANCE:
        raise ValueError(f"the render distance is 1 to {MAX_RENDER_DISTANCE} chunks, got {value!r}")


def _speed(value) -> None:
    if type(value) not in (int, float) or not math.isfinite(value) or not value > 0:
        raise ValueError(f"the flying speed is a positive number of blocks per second, got {value!r}")


class _Checked:
    """Refuses a bad value before the field changes (and so before its event): `_CHECKS[name](value)`."""

    _CHECKS: dict = {}

    def __setattr__(self, name: str, value) -> None:
        check = self._CHECKS.get(name)
        if check is not None:
            check(value)
        super().__setattr__(name, value)


@evented
@dataclass
class ToolSettings(_Checked):
    """What the tools do; `name` is the active tool's (one registered in `voxedit.session.tool_registry`)."""

    name: str = "brush"
    brush: BrushSettings = field(default_factory=BrushSettings)
    light: LightSettings = field(default_factory=LightSettings)
    #: what a drawn selection does to the current one
    selection_mode: str = "new"
    #: how the selection tool selects: a drawn box, or the wand (a connected body)
    selection_shape: str = "box"
    #: whether a paste puts the clip's air down too (the toolbar's Paste Replaces), or leaves the world there
    paste_replaces: bool = False

    _CHECKS = {
        "name": tool_info,
        "brush": _brush,
        "light": _light,
        "selection_mode": _choice("selection mode", SELECTION_MODES),
        "selection_shape": _choice("selection shape", SELECTION_SHAPES),
        "paste_replaces": _kind("paste_replaces", bool),
    }

    def next_brush_mode(self) -> None:
        """Add, then remove, then paint, then add again (Tab)."""
        modes = ("add", "remove", "paint")
        self.brush = replace(self.brush, mode=modes[(modes.index(self.brush.mode) + 1) % len(modes)])

    @property
    def paste_mode(self) -> str:
        """The paste mode `voxedit.edit.paste` takes for `paste_replaces`."""
        return "replace" if self.paste_replaces else "merge"


@evented
@dataclass
class ViewSettings(_Checked):
    """How the world is looked at."""

    camera: Camera = field(default_factory=Camera)
    #: "fly" (keys move the camera, right-drag looks around) or "orbit" (right-drag turns the view about what
    #: is under the cursor, middle-drag pans, the wheel zooms)
    camera_mode: str = "fly"
    render: RenderSettings = field(default_factory=RenderSettings)
    #: chunks of full detail around the camera (far terrain reaches three times further)
    render_distance: int = 8
    #: blocks per second while flying (the wheel changes it)
    fly_speed: float = 20.0
    #: the culling camera stays where it was while the view flies on (F7)
    frozen_culling: bool = False

    _CHECKS = {
        "camera": _kind("camera", Camera),
        "camera_mode": _choice("camera mode", CAMERA_MODES),
        "render": _kind("render", RenderSettings),
        "render_distance": _distance,
        "fly_speed": _speed,
        "frozen_culling": _kind("frozen_culling", bool),
    }
