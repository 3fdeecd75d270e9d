"""Preferences survive a restart; help is generated from the actions; errors are shown, not fatal."""

from dataclasses import replace

import numpy as np
import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.session import Preferences
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.ui.help import about_text, shortcut_rows
from voxedit.ui.preferences import PreferencesDialog
from voxedit.world import World

from .conftest import click_swatch


@pytest.fixture
def open_window(make_window):
    def make():
        world = World()
        world.set_region((0, 10, 0), np.full((16, 1, 16), block_id("stone"), np.uint8))
        return make_window(world, Camera(x=8.5, y=30.0, z=8.5, pitch=-89.9))

    return make


def test_preferences_survive_a_restart(qtbot, open_window):
    first = open_window()
    first.resize(1000, 590)
    dialog = PreferencesDialog(Preferences(), first)
    dialog.render_distance.setValue(5)
    dialog.fov.setValue(90)
    dialog.invert_y.setChecked(True)
    dialog.sensitivity.setValue(0.5)
    dialog.history_budget.setValue(64)
    dialog.memory_budget.setValue(300)
    first.session.apply_preferences(dialog.values())
    first.view_actions["wireframe"].setChecked(True)
    first.docks["brush"].widget().radius.setValue(7)
    click_swatch(qtbot, first, block_id("brick"))
    first.docks["history"].hide()
    size = first.size()
    first.close()
    second = open_window()
    session = second.session
    assert session.feed.render_distance == 5 and session.view.render.fog_chunks == 5
    assert session.view.camera.fov == 90
    assert session.invert_y and session.look_sensitivity == 0.5 and session.history.budget == 64 * 2**20
    assert session.feed.memory_budget == 300 * 2**20
    assert session.view.render.wireframe and second.view_actions["wireframe"].isChecked()
    assert session.tools.brush.radius == 7 and session.tools.brush.block == block_id("brick")
    assert second.docks["brush"].widget().radius.value() == 7
    assert second.docks["palette"].widget().current_id() == block_id("brick")
    # the off-screen screen is 800 wide, so Qt fits a restored width into it; the height comes back as saved
    assert second.height() == size.height() and second.size() != QtCore.QSize(1280, 800)
    assert not second.docks["history"].isVisible()


def test_render_distance_reads_back_the_same_after_two_restarts(make_window):
    """It was read back from the fog, which reaches three times as far while terrain streams: 8, 24, 72, 8."""
    generator = TerrainGenerator(seed=3, tree_density=0.1)
    for start in range(3):
        window = make_window(World(generator=generator), spawn_camera(generator))
        session, feed = window.session, window.session.feed
        assert feed.render_distance == (8 if start == 0 else 6), start
        assert feed.streamer.distance == feed.render_distance
        assert session.view.render.fog_chunks == 3 * feed.render_distance
        if start == 0:
            session.apply_preferences(replace(session.preferences(), render_distance=6))
        window.close()
    assert Preferences.load(QtCore.QSettings()).render_distance == 6


def test_reset_to_defaults_fills_in_the_defaults(open_window):
    window = open_window()
    dialog = PreferencesDialog(Preferences(fov=100, render_distance=20, invert_y=True), window)
    assert dialog.fov.value() == 100
    dialog.findChild(QtWidgets.QDialogButtonBox).button(
        QtWidgets.QDialogButtonBox.StandardButton.RestoreDefaults
    ).click()
    assert dialog.values() == Preferences()


def test_damaged_settings_fall_back_to_defaults(qtbot):
    settings = QtCore.QSettings()
    settings.setValue("prefs/fov", "wide")
    settings.setValue("prefs/render_distance", 9999)
    settings.setValue("prefs/block", "unobtainium")
    settings.setValue("prefs/invert_y", "true")
    prefs = Preferences.load(settings)
    assert prefs.fov == 70.0 and prefs.render_distance == 8 and prefs.block == "stone" and prefs.invert_y


def test_shortcuts_sheet_lists_every_action_with_a_shortcut(open_window):
    window = open_window()
    rows = {text: keys for keys, text in shortcut_rows(window)}
    with_shortcut = {
        a.text().replace("&", "") for a in window.findChildren(QtGui.QAction) if not a.shortcut().isEmpty()
    }
    assert with_shortcut and with_shortcut <= set(rows)
    assert rows["Save"] == QtGui.QKeySequence("Ctrl+S").toString(QtGui.QKeySequence.SequenceFormat.NativeText)
    assert "Ctrl+Y" in rows["Redo"].replace("⌘", "Ctrl+")


def test_about_names_the_versions_and_the_adapter(open_window):
    window = open_window()
    text = about_text(window.viewport.presenter.adapter_name)
    for word in ("voxedit", "Qt", "wgpu", window.viewport.presenter.adapter_name.split()[0]):
        assert word in text


@pytest.mark.qt_no_exception_capture  # pytest-qt would otherwise take the exception for itself
def test_an_exception_in_a_slot_is_shown_once_and_the_window_keeps_working(qtbot, dialogs, open_window):
    window = open_window()
    action = QtGui.QAction("Broken", window)

    def broken():
        raise RuntimeError("the slot broke")

    action.triggered.connect(broken)
    action.trigger()
    action.trigger()
    qtbot.waitUntil(lambda: any("the slot broke" in text for _, _, text in dialogs), timeout=5_000)
    qtbot.wait(50)
    assert sum("the slot broke" in text for _, _, text in dialogs) == 1
    assert "the slot broke" in window.errors.log_file.read_text()
    window.session.world.set_voxel(1, 11, 1, "stone")  # still usable
    window.viewport.canvas.force_draw()
    assert window.viewport.frames_drawn >= 2
