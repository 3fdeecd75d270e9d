"""Preferences survive a restart; help is generated from the actions; errors are shown, not fatal."""

import numpy as np
import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.ui.help import about_text, shortcut_rows
from voxedit.ui.main_window import MainWindow
from voxedit.ui.preferences import Preferences, PreferencesDialog, apply_preferences
from voxedit.world import World


def open_window(qtbot) -> MainWindow:
    world = World()
    world.set_region((0, 10, 0), np.full((16, 1, 16), block_id("stone"), np.uint8))
    world.unsaved_chunks.clear()
    window = MainWindow(world, camera=Camera(x=8.5, y=30.0, z=8.5, pitch=-89.9))
    qtbot.addWidget(window)
    window.show()
    qtbot.waitUntil(lambda: window.viewport.frames_drawn >= 1, timeout=20_000)
    return window


def test_preferences_survive_a_restart(qtbot):
    first = open_window(qtbot)
    first.resize(1000, 590)
    dialog = PreferencesDialog(Preferences(), first)
    dialog.render_distance.setValue(5)
    dialog.fov.setValue(90)
    dialog.invert_y.setChecked(True)
    dialog.sensitivity.setValue(0.5)
    apply_preferences(first, dialog.values())
    first.view_actions["wireframe"].setChecked(True)
    first.docks["brush"].widget().radius.setValue(7)
    first.docks["palette"].widget().buttons[block_id("brick")].click()
    first.docks["history"].hide()
    size = first.size()
    first.close()
    second = open_window(qtbot)
    assert second.viewport.settings.fog_chunks == 5 and second.viewport.camera.fov == 90
    assert second.viewport.invert_y and second.viewport.look_sensitivity == 0.5
    assert second.viewport.settings.wireframe and second.view_actions["wireframe"].isChecked()
    assert second.editing.brush.radius == 7 and second.editing.brush.block == block_id("brick")
    # the off-screen screen is 800 wide, so Qt fits a restored width into it; the height comes back as saved
    assert second.height() == size.height() and second.size() != QtCore.QSize(1280, 800)
    assert not second.docks["history"].isVisible()


def test_reset_to_defaults_fills_in_the_defaults(qtbot):
    window = open_window(qtbot)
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
    prefs = Preferences.load(settings)
    assert prefs.fov == 70.0 and prefs.render_distance == 8 and prefs.block == "stone"


def test_shortcuts_sheet_lists_every_action_with_a_shortcut(qtbot):
    window = open_window(qtbot)
    rows = {text: keys for keys, text in shortcut_rows(window)}
    with_shortcut = {
        a.text().replace("&", "") for a in window.findChildren(QtGui.QAction) if not a.shortcut().isEmpty()
    }
    assert with_shortcut and with_shortcut <= set(rows)
    assert rows["Save"] == QtGui.QKeySequence("Ctrl+S").toString(QtGui.QKeySequence.SequenceFormat.NativeText)
    assert "Ctrl+Y" in rows["Redo"].replace("⌘", "Ctrl+")


def test_about_names_the_versions_and_the_adapter(qtbot):
    window = open_window(qtbot)
    text = about_text(window.viewport.presenter.adapter_name)
    for word in ("voxedit", "Qt", "wgpu", window.viewport.presenter.adapter_name.split()[0]):
        assert word in text


@pytest.mark.qt_no_exception_capture  # pytest-qt would otherwise take the exception for itself
def test_an_exception_in_a_slot_is_shown_once_and_the_window_keeps_working(qtbot, dialogs):
    window = open_window(qtbot)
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
    window.viewport.world.set_voxel(1, 11, 1, "stone")  # still usable
    window.viewport.canvas.force_draw()
    assert window.viewport.frames_drawn >= 2
