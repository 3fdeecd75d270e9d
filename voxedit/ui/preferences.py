"""The Preferences dialog: edits a `Preferences` value (the session holds the truth, QSettings keeps it).

What is remembered between runs: window geometry and dock layout (kept by
the window), and through `voxedit.session.Preferences` the render distance,
mouse sensitivity, invert-Y, field of view, AO and overlay toggles, the
last brush and block, the undo history's memory budget and the mesher (CPU or GPU); recent files are
kept by the file actions.
"""

from __future__ import annotations

from dataclasses import replace

from PySide6 import QtWidgets

from voxedit.session import Preferences
from voxedit.session.settings import MAX_RENDER_DISTANCE
from voxedit.ui.dialogs import Buttons, add_buttons


class PreferencesDialog(QtWidgets.QDialog):
    """Edits the view, input and history preferences; Reset to defaults fills in the defaults."""

    def __init__(self, prefs: Preferences, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Preferences")
        form = QtWidgets.QFormLayout(self)
        self.render_distance = QtWidgets.QSpinBox()
        self.render_distance.setRange(1, MAX_RENDER_DISTANCE)
        self.render_distance.setSuffix(" chunks")
        self.render_distance.setToolTip(
            "Chunks of full detail around the camera; far terrain reaches three times as far"
        )
        self.sensitivity = QtWidgets.QDoubleSpinBox()
        self.sensitivity.setRange(0.01, 5.0)
        self.sensitivity.setSingleStep(0.05)
        self.sensitivity.setSuffix(" °/pixel")
        self.invert_y = QtWidgets.QCheckBox("Invert mouse Y")
        self.horizontal = QtWidgets.QCheckBox("Fly along the ground: W and S keep the height")
        self.fov = QtWidgets.QDoubleSpinBox()
        self.fov.setRange(30, 120)
        self.fov.setSuffix(" °")
        self.history_budget = QtWidgets.QSpinBox()
        self.history_budget.setRange(16, 65536)
        self.history_budget.setSuffix(" MiB")
        self.history_budget.setToolTip("Past this much memory the oldest undo steps are dropped")
        form.addRow("Render distance", self.render_distance)
        form.addRow("Mouse sensitivity", self.sensitivity)
        form.addRow("", self.invert_y)
        form.addRow("", self.horizontal)
        form.addRow("Field of view", self.fov)
        self.memory_budget = QtWidgets.QSpinBox()
        self.memory_budget.setRange(64, 1 << 20)
        self.memory_budget.setSuffix(" MiB")
        self.memory_budget.setToolTip(
            "Chunks read from a world file past this much memory are dropped (least recently used first) and "
            "read again when needed; edited chunks stay until saved"
        )
        self.gpu_mesher = QtWidgets.QCheckBox("Mesh chunks on the GPU (compute shader, culled quads)")
        self.gpu_mesher.setToolTip("Meshes are made and drawn on the GPU; on a CPU adapter this is slower")
        form.addRow("Undo history budget", self.history_budget)
        form.addRow("World memory budget", self.memory_budget)
        form.addRow("", self.gpu_mesher)
        buttons = add_buttons(self, form, Buttons.RestoreDefaults)
        buttons.button(Buttons.RestoreDefaults).clicked.connect(lambda: self.show_values(Preferences()))
        self._base = prefs
        self.show_values(prefs)

    def show_values(self, prefs: Preferences) -> None:
        self.render_distance.setValue(prefs.render_distance)
        self.sensitivity.setValue(prefs.mouse_sensitivity)
        self.invert_y.setChecked(prefs.invert_y)
        self.horizontal.setChecked(prefs.horizontal_flight)
        self.fov.setValue(prefs.fov)
        self.history_budget.setValue(prefs.history_budget_mib)
        self.memory_budget.setValue(prefs.memory_budget_mib)
        self.gpu_mesher.setChecked(prefs.mesher == "gpu")

    def values(self) -> Preferences:
        return replace(
            self._base,
            render_distance=self.render_distance.value(),
            mouse_sensitivity=self.sensitivity.value(),
            invert_y=self.invert_y.isChecked(),
            horizontal_flight=self.horizontal.isChecked(),
            fov=self.fov.value(),
            history_budget_mib=self.history_budget.value(),
            memory_budget_mib=self.memory_budget.value(),
            mesher="gpu" if self.gpu_mesher.isChecked() else "cpu",
        )
