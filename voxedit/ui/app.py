"""Starting the editor: the Qt application, the first world and the main window."""

from __future__ import annotations

import sys

from PySide6 import QtWidgets

from voxedit.render.gpu import NoAdapterError
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.ui.main_window import MainWindow
from voxedit.world import World

#: the world the editor opens with when given no file
DEFAULT_SEED = 1


def run_editor(path: str | None = None) -> int:
    """Open the main window (on `path`, or on the demo scene) and run until it closes."""
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    app.setOrganizationName("voxedit")
    app.setApplicationName("voxedit")
    generator = TerrainGenerator(seed=DEFAULT_SEED)
    try:
        window = MainWindow(World(generator=generator), camera=spawn_camera(generator))
    except NoAdapterError as error:
        QtWidgets.QMessageBox.critical(None, "voxedit", str(error))
        return 1
    window.show()
    if path is not None:
        window.document.open(path)
    window.document.offer_recovery()
    return app.exec()
