"""Preferences: what the editor remembers between runs, read into the session and written from it.

The store is anything with QSettings' `value(key)` and `setValue(key,
value)`: the window passes its QSettings, scripts and tests a `MemoryStore`.
Values come back as the store keeps them (QSettings' INI files give
strings), so each field is converted to its type, and one that is missing,
unreadable or out of range falls back to its default.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from voxedit.blocks import get_block
from voxedit.edit import MAX_RADIUS, MODES, SHAPES
from voxedit.render_settings import OVERLAYS
from voxedit.session.colours import PALETTE_SORTS
from voxedit.session.settings import MAX_RENDER_DISTANCE

#: where chunks are meshed: on worker threads, or by the renderer's compute shader
MESHERS = ("cpu", "gpu")


@dataclass(frozen=True)
class Preferences:
    render_distance: int = 8  # chunks of full detail around the camera
    mouse_sensitivity: float = 0.25  # degrees per pixel
    invert_y: bool = False
    fov: float = 70.0
    ao: bool = True
    overlay: str = "none"
    wireframe: bool = False
    chunk_borders: bool = False
    brush_shape: str = "sphere"
    brush_mode: str = "add"
    brush_radius: int = 2
    block: str = "stone"
    history_budget_mib: int = 512  # undo steps past this much memory are dropped, oldest first
    horizontal_flight: bool = True  # W and S fly along the ground, as in Minecraft's creative flight
    memory_budget_mib: int = 2048  # a lazily opened world's clean chunks past this much memory are dropped
    palette_sort: str = "id"  # the palette dock's order: "id" (as added) or "hue"
    mesher: str = "cpu"  # "gpu": mesh chunks with the renderer's compute shader (culled quads)

    @classmethod
    def load(cls, store) -> Preferences:
        """Read each field from `store`, falling back to its default when missing, unreadable or out of range."""
        values = {}
        for f in fields(cls):
            raw = store.value(f"prefs/{f.name}")
            if raw is None:
                continue
            try:
                values[f.name] = _convert(type(getattr(cls, f.name)), raw)
            except (TypeError, ValueError):
                pass
        return cls(**values).validated()

    def save(self, store) -> None:
        for name, value in asdict(self).items():
            store.setValue(f"prefs/{name}", value)

    def validated(self) -> Preferences:
        """These preferences with every out-of-range value (an edited settings file) back at its default."""
        checks = {
            "render_distance": 1 <= self.render_distance <= MAX_RENDER_DISTANCE,
            "mouse_sensitivity": 0.01 <= self.mouse_sensitivity <= 5,
            "fov": 30 <= self.fov <= 120,
            "overlay": self.overlay in OVERLAYS,
            "brush_shape": self.brush_shape in SHAPES,
            "brush_mode": self.brush_mode in MODES,
            "brush_radius": 0 <= self.brush_radius <= MAX_RADIUS,
            "block": _known_block(self.block),
            "history_budget_mib": 16 <= self.history_budget_mib <= 65536,
            "memory_budget_mib": 64 <= self.memory_budget_mib <= 1 << 20,
            "palette_sort": self.palette_sort in PALETTE_SORTS,
            "mesher": self.mesher in MESHERS,
        }
        defaults = Preferences()
        bad = {name: getattr(defaults, name) for name, ok in checks.items() if not ok}
        return Preferences(**{**asdict(self), **bad})


class MemoryStore(dict):
    """A preferences store in memory, with the two methods of QSettings that Preferences uses."""

    def value(self, key: str, default=None):
        return self.get(key, default)

    def setValue(self, key: str, value) -> None:  # noqa: N802 - QSettings' name
        self[key] = value


def _convert(kind, value):
    if kind is bool:
        if isinstance(value, str):
            return value.lower() in ("true", "1")
        return bool(value)
    return kind(value)


def _known_block(name: str) -> bool:
    try:
        return get_block(name).id != 0
    except ValueError:
        return False
