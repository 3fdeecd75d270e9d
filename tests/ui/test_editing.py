"""Editing through the real window: clicks, the palette, undo, lights and strokes."""

import threading

import numpy as np
import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.ui.executor import QThreadPoolExecutor

from .conftest import click_swatch

STONE, DIRT, TORCH = block_id("stone"), block_id("dirt"), block_id("torch")


@pytest.fixture
def window(floor_window):
    return floor_window


def centre(window) -> QtCore.QPoint:
    canvas = window.viewport.canvas
    return QtCore.QPoint(canvas.width() // 2, canvas.height() // 2)


def click(qtbot, window, pos=None):
    qtbot.mouseClick(window.viewport.canvas, QtCore.Qt.MouseButton.LeftButton, pos=pos or centre(window))


def test_click_adds_a_block_on_the_face_under_the_cursor(qtbot, window):
    click(qtbot, window)
    qtbot.waitUntil(lambda: window.session.world.get_voxel(8, 11, 8) == STONE, timeout=5_000)
    assert window.history.stack.count() == 1


def test_the_brush_preview_follows_the_pointer_and_goes_when_it_leaves(qtbot, window):
    canvas = window.viewport.canvas
    qtbot.mouseMove(canvas, centre(window))
    qtbot.waitUntil(lambda: window.session.view.render.preview is not None, timeout=5_000)
    QtWidgets.QApplication.sendEvent(canvas, QtCore.QEvent(QtCore.QEvent.Type.Leave))
    qtbot.waitUntil(lambda: window.session.view.render.preview is None, timeout=5_000)
    window.session.view.camera = window.session.view.camera.moved(1, 0, 0)  # flying on does not bring it back
    assert window.session.view.render.preview is None


def test_palette_choice_changes_what_is_placed(qtbot, window):
    click_swatch(qtbot, window, DIRT)
    click(qtbot, window)
    qtbot.waitUntil(lambda: window.session.world.get_voxel(8, 11, 8) == DIRT, timeout=5_000)


def test_number_key_picks_a_block(qtbot, window):
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_2)  # the second block: dirt
    assert window.session.tools.brush.block == DIRT
    assert window.docks["palette"].widget().current_id() == DIRT


def test_ctrl_z_restores_and_ctrl_y_redoes(qtbot, window):
    click(qtbot, window)
    qtbot.waitUntil(lambda: window.session.world.get_voxel(8, 11, 8) == STONE, timeout=5_000)
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Z, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert window.session.world.get_voxel(8, 11, 8) == 0
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Y, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert window.session.world.get_voxel(8, 11, 8) == STONE


def test_placing_a_torch_raises_block_light_nearby(qtbot, window):
    world = window.session.world
    assert world.blocklight(8, 11, 10) == 0
    window.docks["light"].widget().use.click()
    click(qtbot, window)
    qtbot.waitUntil(lambda: world.get_voxel(8, 11, 8) == TORCH, timeout=5_000)
    assert world.blocklight(8, 11, 8) == 14 and world.blocklight(8, 11, 10) == 12
    window.docks["light"].widget().remove.setChecked(True)
    click(qtbot, window)
    qtbot.waitUntil(lambda: world.get_voxel(8, 11, 8) == 0, timeout=5_000)
    assert world.blocklight(8, 11, 10) == 0


def test_a_drag_stroke_is_one_undo_step(qtbot, window):
    canvas = window.viewport.canvas
    start = centre(window)
    qtbot.mousePress(canvas, QtCore.Qt.MouseButton.LeftButton, pos=start)
    for dx in range(0, 200, 20):
        qtbot.mouseMove(canvas, start + QtCore.QPoint(dx, 0))
        qtbot.wait(20)
    qtbot.mouseRelease(canvas, QtCore.Qt.MouseButton.LeftButton, pos=start + QtCore.QPoint(200, 0))
    world = window.session.world
    qtbot.waitUntil(lambda: window.history.stack.count() == 1, timeout=5_000)
    placed = int((world.get_region((0, 11, 0), (32, 12, 32)) == STONE).sum())
    assert placed >= 3
    assert not world.get_region((0, 12, 0), (32, 256, 32)).any()  # the stroke kept to the floor's surface
    window.history.stack.undo()
    assert (world.get_region((0, 11, 0), (32, 12, 32)) == STONE).sum() == 0


def test_a_drag_stroke_seen_at_an_angle_keeps_to_the_surface_it_started_on(qtbot, window):
    """Each dab used to land on the one before, and the stroke climbed toward the camera."""
    window.session.view.camera = Camera(x=8.5, y=16.0, z=30.0, yaw=0.0, pitch=-35.0)
    canvas = window.viewport.canvas
    start = centre(window)
    qtbot.mousePress(canvas, QtCore.Qt.MouseButton.LeftButton, pos=start)
    for dy in range(0, 120, 8):  # towards the camera, across the dabs already placed
        qtbot.mouseMove(canvas, start + QtCore.QPoint(0, dy))
        qtbot.wait(20)
    qtbot.mouseRelease(canvas, QtCore.Qt.MouseButton.LeftButton, pos=start + QtCore.QPoint(0, 120))
    qtbot.waitUntil(lambda: window.history.stack.count() == 1, timeout=5_000)
    world = window.session.world
    assert int((world.get_region((0, 11, 0), (32, 12, 32)) == STONE).sum()) >= 4
    assert not world.get_region((0, 12, 0), (32, 256, 32)).any()


def test_edits_are_remeshed_in_the_background_and_drawn(qtbot, window):
    before = window.viewport.last_stats.triangles
    window.docks["brush"].widget().radius.setValue(3)
    click(qtbot, window)
    qtbot.waitUntil(
        lambda: window.session.feed.meshes_pending == 0 and window.session.world.get_voxel(8, 12, 8) != 0,
        timeout=10_000,
    )
    window.viewport.canvas.force_draw()
    assert window.viewport.last_stats.triangles > before


def test_pool_jobs_run_off_the_main_thread(qtbot):
    executor = QThreadPoolExecutor()
    threads = []
    executor.submit(threading.get_ident, threads.append)
    qtbot.waitUntil(lambda: len(threads) == 1, timeout=5_000)
    assert threads[0] != threading.get_ident()


def test_a_finished_pool_job_keeps_nothing_of_its_inputs(qtbot):
    """A mesh job holds its chunk's snapshot: once it is back, the snapshot must be freed (it once stayed, and
    every remesh of a big world kept hundreds of megabytes)."""
    import gc
    import weakref

    def runnables() -> int:
        return sum(isinstance(o, QtCore.QRunnable) for o in gc.get_objects())

    before = runnables()
    executor = QThreadPoolExecutor()
    snapshots, results = [], []
    for _ in range(50):
        snapshot = np.zeros((34, 34, 34), np.uint8)
        snapshots.append(weakref.ref(snapshot))
        executor.submit(lambda s=snapshot: int(s.sum()), results.append)
        del snapshot
    qtbot.waitUntil(lambda: len(results) == 50, timeout=10_000)
    gc.collect()
    assert executor.jobs_out == 0 and not any(ref() is not None for ref in snapshots)
    assert runnables() == before  # the pool deleted each runnable once it had run


def test_a_failed_pool_job_reaches_its_owner_on_the_main_thread(qtbot):
    executor = QThreadPoolExecutor()
    failed = []
    executor.submit(
        lambda: 1 / 0, lambda result: failed.append("done"), lambda e: failed.append((e, threading.get_ident()))
    )
    qtbot.waitUntil(lambda: len(failed) == 1, timeout=5_000)
    assert isinstance(failed[0][0], ZeroDivisionError) and failed[0][1] == threading.get_ident()


@pytest.mark.qt_no_exception_capture
def test_a_broken_mesher_is_shown_once_and_later_edits_still_appear(qtbot, window, dialogs, monkeypatch):
    from voxedit.jobs import mesh_jobs

    real = mesh_jobs.run_mesh_job

    def broken_for_chunk_zero(request):
        if request.key == (0, 0, 0):
            raise RuntimeError("the mesher broke")
        return real(request)

    monkeypatch.setattr(mesh_jobs, "run_mesh_job", broken_for_chunk_zero)
    world = window.session.world
    world.set_voxel(5, 11, 5, "stone")
    world.set_voxel(6, 11, 5, "stone")
    world.set_region((200, 10, 0), np.full((4, 1, 4), STONE, np.uint8))  # chunk (6, 0, 0): meshes fine
    qtbot.waitUntil(lambda: window.session.feed.meshes_pending == 0, timeout=10_000)
    qtbot.waitUntil(lambda: (6, 0, 0) in window.viewport.presenter.renderer.store.entries, timeout=5_000)
    qtbot.wait(100)
    assert sum("the mesher broke" in text for _, _, text in dialogs) == 1


def test_mirror_x_repeats_the_dab_across_the_plane(qtbot, window):
    panel = window.docks["brush"].widget()
    panel.mirror_x_at.setValue(12)
    panel.mirror_x.setChecked(True)
    click(qtbot, window)
    world = window.session.world
    qtbot.waitUntil(lambda: world.get_voxel(8, 11, 8) == STONE, timeout=5_000)
    assert world.get_voxel(16, 11, 8) == STONE  # 8 mirrored across x = 12
    assert window.history.stack.count() == 1


def test_fill_tool_paints_the_whole_floor_in_one_click(qtbot, window):
    world = window.session.world
    click_swatch(qtbot, window, DIRT)
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_G)
    assert window.tool_actions["fill"].isChecked()
    click(qtbot, window)
    qtbot.waitUntil(lambda: world.get_voxel(8, 10, 8) == DIRT, timeout=5_000)
    assert (world.get_region((0, 10, 0), (32, 11, 32)) == DIRT).all()
    assert world.get_voxel(8, 11, 8) == 0 and window.history.stack.count() == 1
    assert "Filled 1,024 voxels" in window.statusBar().currentMessage()
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Z, QtCore.Qt.KeyboardModifier.ControlModifier)
    assert (world.get_region((0, 10, 0), (32, 11, 32)) == STONE).all()


def test_fill_follows_the_mirror_planes(qtbot, window):
    world = window.session.world
    world.set_region((6, 11, 6), np.full((3, 1, 3), DIRT, np.uint8))  # under the cursor at (8, 11, 8)
    world.set_region((16, 11, 6), np.full((3, 1, 3), DIRT, np.uint8))  # its mirror image across x = 12
    panel = window.docks["brush"].widget()
    panel.mirror_x_at.setValue(12)
    panel.mirror_x.setChecked(True)
    click_swatch(qtbot, window, block_id("sand"))
    window.session.tools.name = "fill"
    click(qtbot, window)
    qtbot.waitUntil(lambda: world.get_voxel(17, 11, 7) == block_id("sand"), timeout=5_000)
    assert (world.get_region((6, 11, 6), (9, 12, 9)) == block_id("sand")).all()
    assert "Filled 18 voxels" in window.statusBar().currentMessage()
    assert window.history.stack.count() == 1


def test_the_history_dock_and_edit_menu_follow_the_session_history(qtbot, window):
    from voxedit.edit import Brush

    session, stack = window.session, window.history.stack
    for x in (1, 2, 3):
        session.apply(Brush("cube", 0, "add", "stone"), (x, 11, 1))
    assert stack.count() == 3 and stack.index() == 3 and stack.text(0) == "Add cube r0"
    session.history.undo()  # from a script: the views follow
    assert stack.index() == 2 and stack.canRedo()
    window.findChild(QtGui.QAction, "undo").trigger()  # from the Edit menu: the history does it
    assert session.history.index == 1 and session.world.get_voxel(2, 11, 1) == 0
    qtbot.wait(10)
    assert stack.index() == 1
    session.history.redo()
    session.history.redo()
    session.history.set_budget(1)  # below one step: all but the newest go
    panel = window.docks["history"].widget()
    assert stack.count() == 1 and panel.dropped.isVisibleTo(panel) and panel.dropped.text().startswith("2 older steps")
