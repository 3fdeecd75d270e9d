"""Starting the editor: the Qt application, the first world and the main window."""

from __future__ import annotations

import sys

from PySide6 import QtWidgets

from voxedit.camera import Camera
from voxedit.demo import START_CAMERA, demo_world
from voxedit.render.gpu import NoAdapterError
from voxedit.ui.main_window import MainWindow


def run_editor(path: str | None = None) -> int:
    """Open the main window (on `path`, or on the demo scene) and run until it closes."""
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    app.setOrganizationName("voxedit")
    app.setApplicationName("voxedit")
    world = demo_world()
    world.unsaved_chunks.clear()  # the demo comes back from code: nothing to save yet
    try:
        window = MainWindow(world, camera=Camera(**vars(START_CAMERA)))
    except NoAdapterError as error:
        QtWidgets.QMessageBox.critical(None, "voxedit", str(error))
        return 1
    window.show()
    if path is not None:
        window.document.open(path)
    window.document.offer_recovery()
    return app.exec()
