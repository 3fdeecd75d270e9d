"""Selections and the clipboard in the real window: drag a selection, copy, paste turned, undo, redo, export."""

from dataclasses import replace

import numpy as np
import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.edit import Box
from voxedit.edit.clipboard import CLIP_MIME
from voxedit.storage.vox import read_vox
from voxedit.world import World

STONE, DIRT = block_id("stone"), block_id("dirt")
CAMERA = Camera(x=16.5, y=40.0, z=16.5, yaw=0.0, pitch=-89.9)


@pytest.fixture
def window(make_window):
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    world.set_region((4, 10, 4), np.full((3, 1, 2), DIRT, np.uint8))  # something to tell the copy apart
    win = make_window(world, CAMERA, size=(900, 600))
    win.session.document.unsaved.clear()
    return win


def pixel(window, point) -> QtCore.QPoint:
    """Where a world point shows in the canvas."""
    canvas = window.viewport.canvas
    width, height = canvas.width(), canvas.height()
    camera = Camera(**{**vars(window.session.view.camera), "aspect": width / height})
    clip = camera.view_projection() @ np.array([*point, 1.0])
    x, y = clip[:2] / clip[3]
    return QtCore.QPoint(round((x + 1) / 2 * width), round((1 - y) / 2 * height))


def top_of(window, x, z) -> QtCore.QPoint:
    return pixel(window, (x + 0.5, 11.0, z + 0.5))  # the middle of the top face of floor cell (x, 10, z)


def key(qtbot, window, key, modifier=QtCore.Qt.KeyboardModifier.NoModifier):
    qtbot.keyClick(window.viewport.canvas, key, modifier)


def drag(qtbot, canvas, start, end, modifier=QtCore.Qt.KeyboardModifier.NoModifier):
    qtbot.mousePress(canvas, QtCore.Qt.MouseButton.LeftButton, modifier, start)
    for t in np.linspace(0, 1, 6)[1:]:
        qtbot.mouseMove(canvas, start + (end - start) * t)
        qtbot.wait(10)
    qtbot.mouseRelease(canvas, QtCore.Qt.MouseButton.LeftButton, modifier, end)


def test_drag_a_selection_copy_paste_turned_undo_redo_and_export(qtbot, window, tmp_path, monkeypatch):
    session, canvas = window.session, window.viewport.canvas
    key(qtbot, window, QtCore.Qt.Key.Key_M)
    assert session.tools.name == "select"
    drag(qtbot, canvas, top_of(window, 4, 4), top_of(window, 7, 5))
    qtbot.mouseClick(canvas, QtCore.Qt.MouseButton.LeftButton, pos=top_of(window, 5, 5))  # the height: one layer
    qtbot.waitUntil(lambda: not session.tool.drawing, timeout=5_000)  # the canvas hands clicks over in its loop
    assert session.selection.box == Box((4, 10, 4), (8, 11, 6))
    assert window.docks["selection"].widget().size.text().startswith("4 × 1 × 2")
    key(qtbot, window, QtCore.Qt.Key.Key_C, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert QtWidgets.QApplication.clipboard().mimeData().hasFormat(CLIP_MIME)
    np.testing.assert_array_equal(session.clipboard.voxels[:, 0, :], [[DIRT] * 2] * 3 + [[STONE] * 2])
    key(qtbot, window, QtCore.Qt.Key.Key_V, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert session.tools.name == "paste"
    key(qtbot, window, QtCore.Qt.Key.Key_R)  # a quarter turn: 4 x 2 becomes 2 x 4
    qtbot.mouseMove(canvas, top_of(window, 20, 20))
    qtbot.waitUntil(lambda: session.tool.at is not None, timeout=5_000)
    at = session.tool.at
    assert session.tool.clip.shape == (2, 1, 4) and at[1] == 11
    qtbot.mouseClick(canvas, QtCore.Qt.MouseButton.LeftButton, pos=top_of(window, 20, 20))
    qtbot.waitUntil(lambda: session.tools.name == "select", timeout=5_000)  # placed: back to the tool before
    pasted = session.world.get_region(at, (at[0] + 2, 12, at[2] + 4))[:, 0, :]
    np.testing.assert_array_equal(pasted, np.rot90(session.clipboard.voxels, 1, axes=(0, 2))[:, 0, :])
    assert session.tools.name == "select" and window.history.stack.count() == 1
    key(qtbot, window, QtCore.Qt.Key.Key_Z, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert not session.world.get_region(at, (at[0] + 2, 12, at[2] + 4)).any()
    key(qtbot, window, QtCore.Qt.Key.Key_Y, QtCore.Qt.KeyboardModifier.ControlModifier)
    np.testing.assert_array_equal(session.world.get_region(at, (at[0] + 2, 12, at[2] + 4))[:, 0, :], pasted)
    # the selection is now the pasted box: export it
    path = tmp_path / "selection.vox"
    monkeypatch.setattr(QtWidgets.QFileDialog, "getSaveFileName", lambda *a, **k: (str(path), ""))
    window.findChild(QtGui.QAction, "export_vox").trigger()
    (model,) = read_vox(path)
    assert model.voxels.shape == (2, 1, 4) and int((model.voxels != 0).sum()) == 8


def test_arrows_nudge_the_selection_alt_moves_what_it_holds_and_esc_deselects(qtbot, window):
    session = window.session
    session.select_connected((4, 10, 4))  # the dirt patch
    key(qtbot, window, QtCore.Qt.Key.Key_PageUp)
    assert session.selection.box == Box((4, 11, 4), (7, 12, 6))
    key(qtbot, window, QtCore.Qt.Key.Key_PageDown)
    key(qtbot, window, QtCore.Qt.Key.Key_Up, QtCore.Qt.KeyboardModifier.AltModifier)  # away: -z, yaw 0
    assert session.selection.box == Box((4, 10, 3), (7, 11, 5))
    assert session.world.get_voxel(4, 10, 3) == DIRT and session.world.get_voxel(4, 10, 5) == 0
    key(qtbot, window, QtCore.Qt.Key.Key_Escape)
    assert session.selection is None


def test_tab_cycles_brush_modes_and_o_orbits(qtbot, window):
    session = window.session
    key(qtbot, window, QtCore.Qt.Key.Key_Tab)
    assert session.tools.brush.mode == "remove"
    key(qtbot, window, QtCore.Qt.Key.Key_O)
    assert session.view.camera_mode == "orbit" and window.view_actions["orbit"].isChecked()
    before = session.view.camera
    canvas = window.viewport.canvas
    start = top_of(window, 16, 16)
    qtbot.mousePress(canvas, QtCore.Qt.MouseButton.RightButton, pos=start)
    qtbot.mouseMove(canvas, start + QtCore.QPoint(60, 0))
    qtbot.mouseRelease(canvas, QtCore.Qt.MouseButton.RightButton, pos=start + QtCore.QPoint(60, 0))
    qtbot.waitUntil(lambda: session.view.camera.yaw != before.yaw, timeout=5_000)
    pivot = np.array([16.5, 10.5, 16.5])
    assert np.linalg.norm(session.view.camera.position - pivot) == pytest.approx(
        np.linalg.norm(before.position - pivot)
    )


def test_the_status_bar_says_what_is_under_the_cursor(qtbot, window):
    qtbot.mouseMove(window.viewport.canvas, top_of(window, 5, 5))
    qtbot.waitUntil(lambda: window.cursor_info.text().startswith("5 10 5  dirt  sun 15"), timeout=5_000)
    assert "camera 16 40 16  speed 20" in window.cursor_info.text()
    window.session.world.set_voxel(5, 10, 5, "glowstone")  # changed under a still cursor: the line follows
    qtbot.waitUntil(lambda: window.cursor_info.text().startswith("5 10 5  glowstone"), timeout=5_000)


def test_the_selection_ghost_is_meshed_again_only_for_edits_in_its_chunks():
    from voxedit.edit import Selection
    from voxedit.render import NullRenderer
    from voxedit.session import EditorSession
    from voxedit.ui.scene_overlays import SceneOverlays

    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    session, renderer = EditorSession(world), NullRenderer()
    ghosts = []
    upload = renderer.upload
    renderer.upload = lambda key, *rest, **kw: (
        ghosts.append(key) if key[0] == "ghost" else None,
        upload(key, *rest, **kw),
    )
    SceneOverlays(session, renderer)
    session.select(Selection(Box((2, 10, 2), (6, 11, 6))))
    assert ghosts
    ghosts.clear()
    world.set_voxel(200, 10, 200, "dirt")  # far from it
    assert ghosts == []
    world.set_voxel(3, 10, 3, "dirt")  # one of its cells
    assert ghosts


def test_a_canvas_shows_its_grid_and_outline_and_keeps_them_while_the_brush_preview_moves():
    from voxedit.render import NullRenderer
    from voxedit.session import EditorSession
    from voxedit.ui.scene_overlays import SceneOverlays

    session, renderer = EditorSession(World()), NullRenderer()
    SceneOverlays(session, renderer)
    session.new_canvas((16, 8, 12), ground=4)
    segments, colors = renderer.lines
    grid = (16 + 1) + (12 + 1)  # a line across every cell edge, in x and in z
    assert len(segments) == len(colors) == grid + 12  # and the canvas box's 12 edges
    assert np.allclose(segments[:grid, :, 1], 4.002)  # the grid lies on the ground, a hair above it
    for x in (2, 3):
        session.view.render = replace(session.view.render, preview=(x, 4, 5, 1, "cube", (1.0, 0.5, 0.0)))
        assert len(renderer.lines[0]) == grid + 12 + 12  # the preview's box beside them
    session.view.render = replace(session.view.render, preview=None)
    np.testing.assert_array_equal(renderer.lines[0], segments)
