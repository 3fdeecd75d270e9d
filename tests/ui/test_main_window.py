"""The real main window, off-screen: it opens, draws, and its View toggles change the picture."""

import numpy as np
import pytest
from PySide6 import QtCore

from voxedit.camera import Camera
from voxedit.demo import hills_world
from voxedit.ui.main_window import MainWindow


def grab(window) -> np.ndarray:
    image = window.viewport.canvas.grab().toImage()
    image = image.convertToFormat(image.Format.Format_RGBA8888)
    data = np.frombuffer(image.constBits(), np.uint8, image.sizeInBytes())
    return data.reshape(image.height(), image.bytesPerLine() // 4, 4)[:, : image.width()].copy()


@pytest.fixture
def window(qtbot):
    win = MainWindow(hills_world(radius=1), camera=Camera(x=16, y=75, z=70, yaw=0, pitch=-20))
    qtbot.addWidget(win)
    win.resize(800, 500)
    win.show()
    qtbot.waitUntil(lambda: win.viewport.frames_drawn >= 1, timeout=20_000)
    return win


def next_frame(qtbot, window) -> np.ndarray:
    """Draw and present a frame now (the canvas's synchronous path), then grab what the widget shows."""
    qtbot.wait(10)  # let queued toggles and input reach the viewport
    count = window.viewport.frames_drawn
    window.viewport.canvas.force_draw()
    assert window.viewport.frames_drawn == count + 1
    return grab(window)


def test_window_opens_and_draws_sky_over_ground(qtbot, window):
    image = next_frame(qtbot, window)
    assert window.windowTitle().endswith("voxedit")
    assert window.statusBar().currentMessage().startswith("Rendering with ")
    top, bottom = image[3, :, :3].astype(int), image[-3, :, :3].astype(int)
    assert (top[:, 2] > top[:, 0] + 40).all()  # blue sky
    assert (bottom[:, 1] > bottom[:, 2]).mean() > 0.3  # green hills
    assert window.viewport.last_stats.triangles > 0


@pytest.mark.parametrize("name", ["ao", "quads", "light", "wireframe", "borders"])
def test_view_toggles_change_the_image(qtbot, window, name):
    before = next_frame(qtbot, window)
    window.view_actions[name].trigger()
    after = next_frame(qtbot, window)
    changed = (np.abs(before.astype(int) - after.astype(int)).max(axis=2) > 10).mean()
    assert changed > 0.005, (changed, window.viewport.settings, window.viewport.frames_drawn)


def test_overlays_are_exclusive(window):
    window.view_actions["quads"].trigger()
    window.view_actions["light"].trigger()
    assert not window.view_actions["quads"].isChecked()
    assert window.viewport.settings.overlay == "light"


def test_w_key_flies_forward_and_freeze_keeps_the_culling_camera(qtbot, window):
    canvas = window.viewport.canvas
    start_z = window.viewport.camera.z
    window.view_actions["freeze"].trigger()
    qtbot.keyPress(canvas, QtCore.Qt.Key.Key_W)
    qtbot.waitUntil(lambda: window.viewport.camera.z < start_z - 1, timeout=10_000)
    qtbot.keyRelease(canvas, QtCore.Qt.Key.Key_W)
    assert window.viewport.cull_camera.z == start_z


def test_stats_panel_fills_in(qtbot, window):
    next_frame(qtbot, window)
    qtbot.waitUntil(lambda: window.stats.labels["triangles"].text() not in ("–", "0"), timeout=5_000)
    assert "/" in window.stats.labels["chunks"].text()
    assert window.stats.labels["adapter"].text() == window.viewport.presenter.adapter_name


def test_screenshot_is_written(qtbot, window, tmp_path):
    next_frame(qtbot, window)
    path = tmp_path / "shot.png"
    window.save_screenshot(str(path))
    assert path.stat().st_size > 1000
