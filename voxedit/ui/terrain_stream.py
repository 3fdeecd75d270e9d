"""Streaming terrain in the window: a few updates a second, a progress bar for the first area,
the queued work in the status bar, and a dialog of generation settings for a new world."""

from __future__ import annotations

import math

from PySide6 import QtCore, QtWidgets

from voxedit.jobs import ColumnStreamer
from voxedit.terrain import TerrainGenerator

#: far terrain is drawn coarse out to this many times the render distance
FAR_TERRAIN_FACTOR = 3


class TerrainStream(QtCore.QObject):
    """Drives a ColumnStreamer from the viewport's camera while the window shows a generated world."""

    def __init__(self, window, distance: int, lod_distance: int | None = None):
        super().__init__(window)
        self.window = window
        viewport = window.viewport
        workers = max(1, QtCore.QThreadPool.globalInstance().maxThreadCount())
        # load the compiled kernels on this thread first: numba's first call from two pool threads at once
        # can stall (seen with the cave noise), and a column is a few milliseconds once they are loaded
        window.world.generator.column(0, 0)
        self.streamer = ColumnStreamer(
            window.world,
            viewport.executor,
            distance,
            max_jobs=2 * workers,
            on_drop=viewport.presenter.renderer.remove_meshes,
            lod_distance=lod_distance if lod_distance is not None else FAR_TERRAIN_FACTOR * distance,
            on_lod=self._on_far_meshes,
        )
        self.progress = QtWidgets.QProgressBar()
        self.progress.setMaximumWidth(220)
        self.progress.setFormat("Loading terrain %p%")
        self.queued = QtWidgets.QLabel()
        window.statusBar().addPermanentWidget(self.queued)
        window.statusBar().addPermanentWidget(self.progress)
        self.timer = QtCore.QTimer(self)
        self.timer.setInterval(100)
        self.timer.timeout.connect(self._on_timer_tick)
        self.timer.start()
        self._first_area_done = False
        window.viewport.set_setting("fog_chunks", float(self.streamer.lod_distance or distance))
        self._on_timer_tick()

    def set_distance(self, distance: int) -> None:
        self.streamer.distance = distance
        self.streamer.lod_distance = FAR_TERRAIN_FACTOR * distance
        self.window.viewport.set_setting("fog_chunks", float(self.streamer.lod_distance))

    def _on_far_meshes(self, meshes) -> None:
        self.window.viewport.presenter.renderer.apply_far_meshes(meshes)
        self.window.viewport.request_draw()

    def _on_timer_tick(self) -> None:
        camera = self.window.viewport.camera
        yaw = math.radians(camera.yaw)
        self.streamer.update(camera.x, camera.z, (math.sin(yaw), -math.cos(yaw)))
        queued = self.streamer.queued
        self.queued.setText(
            f"{queued} columns queued, {self.window.viewport.mesh_jobs_pending} chunks meshing"
            if queued or self.window.viewport.mesh_jobs_pending
            else ""
        )
        if not self._first_area_done:
            fraction = self.streamer.loaded_fraction
            self.progress.setValue(int(100 * fraction))
            if fraction >= 1.0:
                self._first_area_done = True
                self.progress.hide()

    def close(self) -> None:
        self.timer.stop()
        for widget in (self.progress, self.queued):
            self.window.statusBar().removeWidget(widget)
            widget.deleteLater()


class NewWorldDialog(QtWidgets.QDialog):
    """Generation settings of a new world: seed, sea level, tree density, cave amount, render distance."""

    def __init__(self, render_distance: int, parent=None):
        super().__init__(parent)
        self.setWindowTitle("New World")
        form = QtWidgets.QFormLayout(self)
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
        buttons = QtWidgets.QDialogButtonBox(
            QtWidgets.QDialogButtonBox.StandardButton.Ok | QtWidgets.QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def generator(self) -> TerrainGenerator:
        return TerrainGenerator(
            seed=self.seed.value(),
            sea_level=self.sea_level.value(),
            tree_density=self.trees.value(),
            cave_amount=self.caves.value(),
        )
