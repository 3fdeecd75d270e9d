"""UI test fixtures: dialogs answer without a person, QSettings and app data live in a temporary folder,
and windows are made the way the editor makes them."""

import pytest
from PySide6 import QtCore, QtWidgets


@pytest.fixture(autouse=True)
def dialogs(monkeypatch, tmp_path):
    """Modal message boxes would wait for a click: record them and answer Discard / No."""
    QtCore.QSettings.setDefaultFormat(QtCore.QSettings.Format.IniFormat)
    QtCore.QSettings.setPath(QtCore.QSettings.Format.IniFormat, QtCore.QSettings.Scope.UserScope, str(tmp_path))
    QtCore.QCoreApplication.setOrganizationName("voxedit-tests")
    QtCore.QCoreApplication.setApplicationName("voxedit-tests")
    QtCore.QStandardPaths.setTestModeEnabled(True)
    monkeypatch.setattr("voxedit.ui.app.app_data_dir", lambda: str(tmp_path / "app-data"))
    shown = []
    buttons = QtWidgets.QMessageBox.StandardButton

    def question(parent, title, text, *args, **kwargs):
        shown.append(("question", title, text))
        return buttons.Discard if "Unsaved" in title else buttons.No

    def critical(parent, title, text, *args, **kwargs):
        shown.append(("critical", title, text))
        return buttons.Ok

    monkeypatch.setattr(QtWidgets.QMessageBox, "question", question)

    def warning(parent, title, text, *args, **kwargs):
        shown.append(("warning", title, text))
        return buttons.Ok

    monkeypatch.setattr(QtWidgets.QMessageBox, "critical", critical)
    monkeypatch.setattr(QtWidgets.QMessageBox, "warning", warning)
    return shown


@pytest.fixture
def answer(monkeypatch):
    """answer(button): from now on every question box is answered with `button`; returns the list of the
    (title, text) of each question asked."""

    def answer_with(button) -> list:
        asked = []

        def question(parent, title, text, *args, **kwargs):
            asked.append((title, text))
            return button

        monkeypatch.setattr(QtWidgets.QMessageBox, "question", question)
        return asked

    return answer_with


@pytest.fixture
def make_window(qtbot):
    """make_window(world, camera, size=None): the real main window on a session of `world`, shown, first frame drawn."""
    from voxedit.ui.app import make_session
    from voxedit.ui.main_window import MainWindow

    def make(world, camera=None, size=None):
        window = MainWindow(make_session(world, camera))
        qtbot.addWidget(window)
        if size is not None:
            window.resize(*size)
        window.show()
        qtbot.waitUntil(lambda: window.viewport.frames_drawn >= 1, timeout=20_000)
        return window

    return make


@pytest.fixture
def floor_window(make_window):
    """The window over a stone floor at y = 10, looking straight down at (8, 10, 8), the brush radius 0."""
    import numpy as np

    from voxedit.blocks import block_id
    from voxedit.camera import Camera
    from voxedit.world import World

    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), block_id("stone"), np.uint8))
    window = make_window(world, Camera(x=8.5, y=30.0, z=8.5, yaw=0.0, pitch=-89.9), size=(900, 600))
    window.docks["brush"].widget().radius.setValue(0)
    yield window
    window.close()


def click_swatch(qtbot, window, block_id: int) -> None:
    """Click the palette dock's swatch of `block_id`, as a person would."""
    panel = window.docks["palette"].widget()
    item = panel.item_of(block_id)
    panel.list.scrollToItem(item)
    rect = panel.list.visualItemRect(item)
    qtbot.mouseClick(panel.list.viewport(), QtCore.Qt.MouseButton.LeftButton, pos=rect.center())
