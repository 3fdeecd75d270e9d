"""The editing docks: brush settings, the palette (palette_panel.py) and light placement, views of the session.

Each panel writes what the user changes into the session and shows what the
session holds: a change that comes from elsewhere (preferences, a script, a
shortcut) is shown with the widgets' own signals blocked, so it is not sent
back.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import replace

from PySide6 import QtCore, QtWidgets

from voxedit.edit import MAX_RADIUS, MODES, SHAPES
from voxedit.session import BrushSettings, EditorSession, LightSettings
from voxedit.ui.history_view import HistoryMirror, HistoryPanel
from voxedit.ui.palette_panel import PalettePanel, swatch


def _dock(title: str, name: str, body: QtWidgets.QWidget, parent) -> QtWidgets.QDockWidget:
    dock = QtWidgets.QDockWidget(title, parent)
    dock.setObjectName(name)
    dock.setWidget(body)
    return dock


@contextmanager
def quiet(*widgets):
    """Set widget values without their change signals firing."""
    blocked = [w.blockSignals(True) for w in widgets]
    try:
        yield
    finally:
        for widget, was in zip(widgets, blocked):
            widget.blockSignals(was)


class BrushPanel(QtWidgets.QWidget):
    """Shape, mode, radius (slider and number) and mirror planes of the brush."""

    def __init__(self, session: EditorSession):
        super().__init__()
        self.session = session
        form = QtWidgets.QFormLayout(self)
        self.shape = QtWidgets.QComboBox()
        self.shape.addItems(SHAPES)
        self.shape.setToolTip("Brush shape")
        self.mode = QtWidgets.QComboBox()
        self.mode.addItems(MODES)
        self.mode.setToolTip("add fills air, remove carves, paint recolours visible solid cells")
        self.radius_slider = QtWidgets.QSlider(QtCore.Qt.Orientation.Horizontal)
        self.radius = QtWidgets.QSpinBox()
        for widget in (self.radius_slider, self.radius):
            widget.setRange(0, MAX_RADIUS)
            widget.setToolTip("Brush radius in voxels ([ and ] change it)")
        radius_row = QtWidgets.QHBoxLayout()
        radius_row.addWidget(self.radius_slider)
        radius_row.addWidget(self.radius)
        form.addRow("Shape", self.shape)
        form.addRow("Mode", self.mode)
        form.addRow("Radius", radius_row)
        self.mirror_x, self.mirror_x_at = self._mirror_row(form, "Mirror X at x =")
        self.mirror_z, self.mirror_z_at = self._mirror_row(form, "Mirror Z at z =")
        self._widgets = (self.shape, self.mode, self.radius_slider, self.radius, *self._mirrors())
        self._on_brush_changed(session.tools.brush)
        self.shape.currentTextChanged.connect(self._on_widget_changed)
        self.mode.currentTextChanged.connect(self._on_widget_changed)
        self.radius_slider.valueChanged.connect(self.radius.setValue)
        self.radius.valueChanged.connect(self._on_widget_changed)
        for widget in (self.mirror_x, self.mirror_z):
            widget.toggled.connect(self._on_widget_changed)
        for widget in (self.mirror_x_at, self.mirror_z_at):
            widget.valueChanged.connect(self._on_widget_changed)
        session.tools.events.brush.connect(self._on_brush_changed)

    def _mirrors(self):
        return (self.mirror_x, self.mirror_x_at, self.mirror_z, self.mirror_z_at)

    def _mirror_row(self, form, title):
        check = QtWidgets.QCheckBox()
        check.setToolTip("Every dab is repeated mirrored across this plane")
        at = QtWidgets.QSpinBox()
        at.setRange(-100_000, 100_000)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(check)
        row.addWidget(at)
        form.addRow(title, row)
        return check, at

    def _on_widget_changed(self, *_) -> None:
        self.session.tools.brush = replace(
            self.session.tools.brush,
            shape=self.shape.currentText(),
            mode=self.mode.currentText(),
            radius=self.radius.value(),
            mirror_x=self.mirror_x_at.value() if self.mirror_x.isChecked() else None,
            mirror_z=self.mirror_z_at.value() if self.mirror_z.isChecked() else None,
        )
        self.session.tools.name = "brush"

    def _on_brush_changed(self, brush: BrushSettings) -> None:
        with quiet(*self._widgets):
            self.shape.setCurrentText(brush.shape)
            self.mode.setCurrentText(brush.mode)
            self.radius.setValue(brush.radius)
            self.radius_slider.setValue(brush.radius)
            for check, at, plane in (
                (self.mirror_x, self.mirror_x_at, brush.mirror_x),
                (self.mirror_z, self.mirror_z_at, brush.mirror_z),
            ):
                check.setChecked(plane is not None)
                if plane is not None:
                    at.setValue(plane)


class LightPanel(QtWidgets.QWidget):
    """Choose an emitter and whether clicks place or remove lights; picking one selects the light tool."""

    def __init__(self, session: EditorSession):
        super().__init__()
        self.session = session
        layout = QtWidgets.QVBoxLayout(self)
        self.emitter = QtWidgets.QComboBox()
        self.emitter.setToolTip("The light-emitting block to place (any colour of the palette with a light level)")
        self.place = QtWidgets.QRadioButton("Place")
        self.remove = QtWidgets.QRadioButton("Remove")
        self.use = QtWidgets.QPushButton("Use light tool (T)")
        self.use.setToolTip("Left click places or removes a light; the light spreads and recedes at once")
        for widget in (self.emitter, self.place, self.remove, self.use):
            layout.addWidget(widget)
        layout.addStretch()
        self.emitter.currentIndexChanged.connect(self._on_widget_changed)
        self.place.toggled.connect(self._on_widget_changed)
        self.use.clicked.connect(self._on_widget_changed)
        session.tools.events.light.connect(self._on_light_changed)
        session.events.palette_changed.connect(lambda _change: self._list_emitters())
        self._list_emitters()

    def _list_emitters(self) -> None:
        """The palette's light-giving entries, the light tool's one chosen."""
        with quiet(self.emitter):
            self.emitter.clear()
            for block in self.session.colours.emitters():
                self.emitter.addItem(swatch(block.color), f"{block.name} (light {block.emission})", block.id)
            if not self.emitter.count():
                self.emitter.addItem("no colour gives off light", None)
        self.emitter.setEnabled(self.emitter.itemData(0) is not None)
        self._on_light_changed(self.session.tools.light)

    def _on_widget_changed(self, *_) -> None:
        self.session.tools.light = replace(
            self.session.tools.light,
            block=self.emitter.currentData(),
            mode="place" if self.place.isChecked() else "remove",
        )
        self.session.tools.name = "light"

    def _on_light_changed(self, light: LightSettings) -> None:
        with quiet(self.emitter, self.place, self.remove):
            self.emitter.setCurrentIndex(max(0, self.emitter.findData(light.block)))
            (self.place if light.mode == "place" else self.remove).setChecked(True)


def editing_docks(session: EditorSession, history: HistoryMirror, parent) -> dict[str, QtWidgets.QDockWidget]:
    """The brush, palette, light and history docks of the main window."""
    return {
        "brush": _dock("Brush", "brush", BrushPanel(session), parent),
        "palette": _dock("Palette", "palette", PalettePanel(session), parent),
        "light": _dock("Lights", "light", LightPanel(session), parent),
        "history": _dock("History", "history", HistoryPanel(history), parent),
    }
