"""The real main window, off-screen: it opens, draws, and its View toggles change the picture."""

from dataclasses import replace

import numpy as np
import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.camera import Camera
from voxedit.demo import hills_world


def grab(window) -> np.ndarray:
    image = window.viewport.canvas.grab().toImage()
    image = image.convertToFormat(image.Format.Format_RGBA8888)
    data = np.frombuffer(image.constBits(), np.uint8, image.sizeInBytes())
    return data.reshape(image.height(), image.bytesPerLine() // 4, 4)[:, : image.width()].copy()


@pytest.fixture
def window(make_window):
    return make_window(hills_world(radius=1), Camera(x=16, y=75, z=70, yaw=0, pitch=-20), size=(800, 500))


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
    assert changed > 0.005, (changed, window.session.view.render, window.viewport.frames_drawn)


def test_overlays_are_exclusive(window):
    window.view_actions["quads"].trigger()
    window.view_actions["light"].trigger()
    assert not window.view_actions["quads"].isChecked()
    assert window.session.view.render.overlay == "light"


def test_view_toggles_follow_the_session(window):
    window.session.view.render = replace(window.session.view.render, wireframe=True, overlay="quads")
    assert window.view_actions["wireframe"].isChecked() and window.view_actions["quads"].isChecked()
    window.session.view.render = replace(window.session.view.render, overlay="none")
    assert not window.view_actions["quads"].isChecked()


def test_w_key_flies_forward_and_freeze_keeps_the_culling_camera(qtbot, window):
    canvas = window.viewport.canvas
    start_z = window.session.view.camera.z
    window.view_actions["freeze"].trigger()
    qtbot.keyPress(canvas, QtCore.Qt.Key.Key_W)
    qtbot.waitUntil(lambda: window.session.view.camera.z < start_z - 1, timeout=10_000)
    qtbot.keyRelease(canvas, QtCore.Qt.Key.Key_W)
    assert window.viewport.cull_camera.z == start_z


def test_a_dialog_that_takes_the_keyboard_releases_held_keys(qtbot, window):
    """Ctrl+Shift+E opened a dialog that swallowed the Shift release, and the camera sank to the bottom."""
    canvas = window.viewport.canvas
    qtbot.keyPress(canvas, QtCore.Qt.Key.Key_Shift)
    qtbot.waitUntil(lambda: "shift" in window.viewport.held_keys, timeout=5_000)
    closed = []

    def close_the_dialog():
        dialog = QtWidgets.QApplication.activeModalWidget()
        closed.append(dialog is not None)
        dialog.reject()

    QtCore.QTimer.singleShot(300, close_the_dialog)
    window.findChild(QtGui.QAction, "export_mesh").trigger()  # Ctrl+Shift+E: the export box dialog
    assert closed == [True]
    assert window.viewport.held_keys == frozenset()
    y = window.session.view.camera.y
    qtbot.wait(200)
    assert window.session.view.camera.y == y  # not sinking


def test_occlusion_toggle_is_on_by_default_and_follows_the_session(window):
    assert window.view_actions["occlusion"].isChecked() and window.session.view.render.occlusion_culling
    window.view_actions["occlusion"].trigger()
    assert not window.session.view.render.occlusion_culling
    window.session.view.render = replace(window.session.view.render, occlusion_culling=True)
    assert window.view_actions["occlusion"].isChecked()


def test_stats_panel_fills_in(qtbot, window):
    next_frame(qtbot, window)
    qtbot.waitUntil(lambda: window.stats.labels["triangles"].text() not in ("–", "0"), timeout=5_000)
    assert window.stats.labels["chunks"].text().count("/") == 3  # loaded / visible / culled / occluded
    api, draws = (int(n) for n in window.stats.labels["draw_calls"].text().split(" / "))
    assert 1 <= api <= draws
    assert window.stats.labels["adapter"].text() == window.viewport.presenter.adapter_name


def test_the_idle_frame_time_is_the_last_frames_own(qtbot, window):
    next_frame(qtbot, window)
    qtbot.wait(1500)  # idle: nothing is drawn
    next_frame(qtbot, window)
    qtbot.waitUntil(lambda: window.viewport.last_stats.frame_ms > 0, timeout=5_000)
    assert window.viewport.last_stats.frame_ms < 1000  # not the 1.5 s since the frame before
    qtbot.waitUntil(lambda: "ms" in window.stats.labels["frame"].text(), timeout=5_000)
    shown = float(window.stats.labels["frame"].text().split(" ms")[0])
    assert shown < 1000


def test_the_window_meshes_on_the_gpu_a_slice_a_frame_and_draws_the_same(qtbot, window, monkeypatch):
    from voxedit.render import renderer as renderer_module

    feed = window.session.feed
    feed.set_mesh_method("culled")
    qtbot.waitUntil(lambda: feed.meshes_pending == 0, timeout=20_000)
    real_clock = renderer_module.clock
    still = real_clock()

    def frame_with_still_water():
        monkeypatch.setattr(renderer_module, "clock", lambda: still)  # the wave's phase follows the clock
        image = next_frame(qtbot, window)
        monkeypatch.setattr(renderer_module, "clock", real_clock)
        return image

    cpu = frame_with_still_water()
    monkeypatch.setattr(feed.gpu_queue, "frame_budget_ms", lambda _last: 0.0)  # one chunk a frame, however fast
    frames = window.viewport.frames_drawn
    feed.set_mesher("gpu")  # every chunk is queued for the GPU mesher; nothing but the frames works it off
    assert feed.meshes_pending > 3
    qtbot.waitUntil(lambda: feed.meshes_pending == 0, timeout=60_000)
    assert window.viewport.frames_drawn > frames + 3  # frames were drawn between the slices
    np.testing.assert_array_equal(frame_with_still_water(), cpu)


def test_screenshot_is_written_without_the_crosshair(qtbot, window, tmp_path):
    shown = next_frame(qtbot, window)
    path = tmp_path / "shot.png"
    window.save_screenshot(str(path))
    shot = QtGui.QImage(str(path)).convertToFormat(QtGui.QImage.Format.Format_RGBA8888)
    data = np.frombuffer(shot.constBits(), np.uint8, shot.sizeInBytes())
    saved = data.reshape(shot.height(), shot.bytesPerLine() // 4, 4)[:, : shot.width()]
    assert saved.shape == shown.shape
    differs = np.argwhere((saved != shown).any(axis=2))
    centre = np.array(shown.shape[:2]) // 2
    assert len(differs) > 10 and (np.abs(differs - centre) <= 10).all()  # the crosshair's pixels, and only they
    assert window.viewport.overlay.isVisible()


def test_the_tools_menu_is_the_registry(floor_window, monkeypatch):
    from voxedit.session import menu_tools

    window = floor_window
    menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&Tools")
    entries = [(a.text(), a.shortcut().toString()) for a in menu.actions() if a.objectName() in window.tool_actions]
    assert entries == [(tool.text, tool.shortcut) for tool in menu_tools()]
    window.tool_actions["fill"].trigger()
    assert window.session.tools.name == "fill" and window.statusBar().currentMessage().startswith("Fill:")
