"""Starting the editor: the Qt application, the first world and the main window."""

from __future__ import annotations

import sys

from PySide6 import QtWidgets

from voxedit.camera import Camera
from voxedit.demo import START_CAMERA, demo_world
from voxedit.render.gpu import NoAdapterError
from voxedit.ui.main_window import MainWindow


def run_editor(path: str | None = None) -> int:
    """Open the main window on the demo scene and run until it closes."""
    if path is not None:
        print(f"voxedit: opening world files comes with saving; {path!r} was not opened", file=sys.stderr)
        return 2
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    app.setApplicationName("voxedit")
    try:
        window = MainWindow(demo_world(), camera=Camera(**vars(START_CAMERA)))
    except NoAdapterError as error:
        QtWidgets.QMessageBox.critical(None, "voxedit", str(error))
        return 1
    window.show()
    return app.exec()
