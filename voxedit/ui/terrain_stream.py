"""Streaming terrain in the window: a few updates a second, a progress bar for the first area, the queued
work in the status bar, and a dialog of generation settings for a new world."""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from voxedit.session import EditorSession
from voxedit.terrain import TerrainGenerator
from voxedit.ui.dialogs import add_buttons, spin_row


class StreamStatus(QtCore.QObject):
    """Drives the session's streaming from a timer and shows how far it got; follows world replacements."""

    def __init__(self, session: EditorSession, status_bar: QtWidgets.QStatusBar):
        super().__init__(status_bar)
        self.session = session
        self.progress = QtWidgets.QProgressBar()
        self.progress.setMaximumWidth(220)
        self.progress.setFormat("Loading terrain %p%")
        self.queued = QtWidgets.QLabel()
        status_bar.addPermanentWidget(self.queued)
        status_bar.addPermanentWidget(self.progress)
        self.timer = QtCore.QTimer(self)
        self.timer.setInterval(100)
        self.timer.timeout.connect(self._on_timer_tick)
        self.timer.start()
        self._first_area_done = False
        session.events.world_replaced.connect(self._on_world_replaced)
        self._on_world_replaced()

    def _on_world_replaced(self, *_) -> None:
        # the session starts streaming the new world after telling of it: the next tick sees its streamer
        self._first_area_done = False
        self.progress.hide()

    def _on_timer_tick(self) -> None:
        feed = self.session.feed
        streamer = feed.streamer
        feed.update()
        queued = streamer.queued if streamer is not None else 0
        meshing = feed.meshes_pending
        self.queued.setText(f"{queued} columns queued, {meshing} chunks meshing" if queued or meshing else "")
        if streamer is None or self._first_area_done:
            return
        fraction = streamer.loaded_fraction
        self.progress.setValue(int(100 * fraction))
        self._first_area_done = fraction >= 1.0
        self.progress.setVisible(not self._first_area_done)

    def stop(self) -> None:
        self.timer.stop()


class NewWorldDialog(QtWidgets.QDialog):
    """A new world: generated terrain (seed, sea level, tree density, cave amount, render distance), or an
    empty canvas for a model (its size and the height of its ground grid)."""

    def __init__(self, render_distance: int, parent=None):
        super().__init__(parent)
        self.setWindowTitle("New World")
        layout = QtWidgets.QVBoxLayout(self)
        self.generated = QtWidgets.QRadioButton("Generated terrain")
        self.empty = QtWidgets.QRadioButton("Empty canvas, for a model")
        self.generated.setChecked(True)
        terrain = QtWidgets.QGroupBox()
        canvas = QtWidgets.QGroupBox()
        layout.addWidget(self.generated)
        layout.addWidget(terrain)
        layout.addWidget(self.empty)
        layout.addWidget(canvas)
        self._terrain_fields(QtWidgets.QFormLayout(terrain), render_distance)
        self._canvas_fields(QtWidgets.QFormLayout(canvas))
        for radio, box in ((self.generated, terrain), (self.empty, canvas)):
            radio.toggled.connect(box.setEnabled)
        canvas.setEnabled(False)
        add_buttons(self, layout)

    def _terrain_fields(self, form, render_distance: int) -> None:
        self.seed = QtWidgets.QSpinBox()
        self.seed.setRange(0, 2**31 - 1)
        self.seed.setValue(QtCore.QRandomGenerator.global_().bounded(1_000_000))
        self.sea_level = QtWidgets.QSpinBox()
        self.sea_level.setRange(8, 192)
        self.sea_level.setValue(48)
        self.trees = QtWidgets.QDoubleSpinBox()
        self.caves = QtWidgets.QDoubleSpinBox()
        for spin, value in ((self.trees, 0.5), (self.caves, 0.5)):
            spin.setRange(0.0, 1.0)
            spin.setSingleStep(0.1)
            spin.setValue(value)
        self.distance = QtWidgets.QSpinBox()
        self.distance.setRange(2, 32)
        self.distance.setValue(render_distance)
        self.distance.setSuffix(" chunks")
        for label, widget, tip in (
            ("Seed", self.seed, "The same seed always makes the same world"),
            ("Sea level", self.sea_level, "Height of the sea surface"),
            ("Tree density", self.trees, "0: no trees, 1: one in every 8 x 8 cells"),
            ("Cave amount", self.caves, "0: no caves"),
            ("Render distance", self.distance, "How far around the camera terrain is kept"),
        ):
            widget.setToolTip(tip)
            form.addRow(label, widget)

    def _canvas_fields(self, form) -> None:
        row, self.size = spin_row((32, 32, 32), 1, 256)
        self.ground = QtWidgets.QSpinBox()
        self.ground.setRange(0, 255)
        self.ground.setToolTip("The height of the ground grid the first voxel is placed on")
        form.addRow("Size (x, y, z)", row)
        form.addRow("Ground at y =", self.ground)

    @property
    def wants_canvas(self) -> bool:
        return self.empty.isChecked()

    def canvas_size(self) -> tuple[int, int, int]:
        return tuple(spin.value() for spin in self.size)

    def generator(self) -> TerrainGenerator:
        return TerrainGenerator(
            seed=self.seed.value(),
            sea_level=self.sea_level.value(),
            tree_density=self.trees.value(),
            cave_amount=self.caves.value(),
        )
