"""Preferences: kept in QSettings, edited in a dialog, applied to the window.

What is remembered: window geometry and dock layout, render distance,
mouse sensitivity, invert-Y, field of view, AO and overlay toggles, recent
files (see `document`), and the last brush and block.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from PySide6 import QtCore, QtWidgets

from voxedit.blocks import block_id, get_block
from voxedit.edit import MODES, SHAPES


@dataclass
class Preferences:
    render_distance: int = 8  # chunks; the fog ends there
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

    @classmethod
    def load(cls, settings: QtCore.QSettings) -> Preferences:
        """Read each field, falling back to its default when missing or unreadable."""
        prefs = cls()
        for f in fields(cls):
            value = settings.value(f"prefs/{f.name}")
            if value is None:
                continue
            try:
                setattr(prefs, f.name, _convert(type(getattr(prefs, f.name)), value))
            except (TypeError, ValueError):
                pass
        return prefs.validated()

    def save(self, settings: QtCore.QSettings) -> None:
        for name, value in asdict(self).items():
            settings.setValue(f"prefs/{name}", value)

    def validated(self) -> Preferences:
        """Out-of-range values (an edited settings file) go back to their defaults."""
        default = Preferences()
        checks = {
            "render_distance": 1 <= self.render_distance <= 64,
            "mouse_sensitivity": 0.01 <= self.mouse_sensitivity <= 5,
            "fov": 30 <= self.fov <= 120,
            "overlay": self.overlay in ("none", "quads", "light"),
            "brush_shape": self.brush_shape in SHAPES,
            "brush_mode": self.brush_mode in MODES,
            "brush_radius": 0 <= self.brush_radius <= 32,
            "block": _known_block(self.block),
        }
        for name, ok in checks.items():
            if not ok:
                setattr(self, name, getattr(default, name))
        return self


def _convert(kind, value):
    if kind is bool:
        return value in (True, "true", "True", "1", 1)
    return kind(value)


def _known_block(name: str) -> bool:
    try:
        return get_block(name).id != 0
    except ValueError:
        return False


def apply_preferences(window, prefs: Preferences) -> None:
    """Put preferences into the window: viewport, view toggles, brush panel, chosen block."""
    viewport = window.viewport
    viewport.look_sensitivity = prefs.mouse_sensitivity
    viewport.invert_y = prefs.invert_y
    viewport.camera.fov = prefs.fov
    viewport.set_setting("fog_chunks", float(prefs.render_distance))
    toggles = window.view_actions
    toggles["ao"].setChecked(prefs.ao)
    toggles["wireframe"].setChecked(prefs.wireframe)
    toggles["borders"].setChecked(prefs.chunk_borders)
    toggles["quads"].setChecked(prefs.overlay == "quads")
    toggles["light"].setChecked(prefs.overlay == "light")
    panel = window.docks["brush"].widget()
    panel.shape.setCurrentText(prefs.brush_shape)
    panel.mode.setCurrentText(prefs.brush_mode)
    panel.radius.setValue(prefs.brush_radius)
    window.editing.set_block(block_id(prefs.block))


def current_preferences(window) -> Preferences:
    """The window's state as preferences, to be saved on close."""
    viewport, brush = window.viewport, window.editing.brush
    settings = viewport.settings
    return Preferences(
        render_distance=int(settings.fog_chunks),
        mouse_sensitivity=viewport.look_sensitivity,
        invert_y=viewport.invert_y,
        fov=viewport.camera.fov,
        ao=settings.ao,
        overlay=settings.overlay,
        wireframe=settings.wireframe,
        chunk_borders=settings.chunk_borders,
        brush_shape=brush.shape,
        brush_mode=brush.mode,
        brush_radius=brush.radius,
        block=get_block(brush.block).name,
    )


class PreferencesDialog(QtWidgets.QDialog):
    """Edits the view and input preferences; Reset to defaults fills in the defaults."""

    def __init__(self, prefs: Preferences, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Preferences")
        form = QtWidgets.QFormLayout(self)
        self.render_distance = QtWidgets.QSpinBox()
        self.render_distance.setRange(1, 64)
        self.render_distance.setSuffix(" chunks")
        self.sensitivity = QtWidgets.QDoubleSpinBox()
        self.sensitivity.setRange(0.01, 5.0)
        self.sensitivity.setSingleStep(0.05)
        self.sensitivity.setSuffix(" °/pixel")
        self.invert_y = QtWidgets.QCheckBox("Invert mouse Y")
        self.fov = QtWidgets.QDoubleSpinBox()
        self.fov.setRange(30, 120)
        self.fov.setSuffix(" °")
        form.addRow("Render distance", self.render_distance)
        form.addRow("Mouse sensitivity", self.sensitivity)
        form.addRow("", self.invert_y)
        form.addRow("Field of view", self.fov)
        buttons = QtWidgets.QDialogButtonBox(
            QtWidgets.QDialogButtonBox.StandardButton.Ok
            | QtWidgets.QDialogButtonBox.StandardButton.Cancel
            | QtWidgets.QDialogButtonBox.StandardButton.RestoreDefaults
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        buttons.button(QtWidgets.QDialogButtonBox.StandardButton.RestoreDefaults).clicked.connect(
            lambda: self.show_values(Preferences())
        )
        form.addRow(buttons)
        self._base = prefs
        self.show_values(prefs)

    def show_values(self, prefs: Preferences) -> None:
        self.render_distance.setValue(prefs.render_distance)
        self.sensitivity.setValue(prefs.mouse_sensitivity)
        self.invert_y.setChecked(prefs.invert_y)
        self.fov.setValue(prefs.fov)

    def values(self) -> Preferences:
        prefs = Preferences(**asdict(self._base))
        prefs.render_distance = self.render_distance.value()
        prefs.mouse_sensitivity = self.sensitivity.value()
        prefs.invert_y = self.invert_y.isChecked()
        prefs.fov = self.fov.value()
        return prefs
