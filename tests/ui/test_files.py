"""Files in the window: title and asterisk, saving, asking before losing work, errors, recovery, .vox import."""

import os
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6 import QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.storage import WorldFileError, open_world, save_world
from voxedit.world import World

Buttons = QtWidgets.QMessageBox.StandardButton
SHARED_VOX = Path(__file__).resolve().parents[3] / "shared" / "data" / "vox"
STONE = block_id("stone")


@pytest.fixture
def window(make_window):
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    win = make_window(world, Camera(x=8.5, y=30.0, z=8.5, yaw=0.0, pitch=-89.9))
    win.session.document.unsaved.clear()
    win.session.events.document_changed.emit()
    return win


def save_as(monkeypatch, window, path):
    monkeypatch.setattr(QtWidgets.QFileDialog, "getSaveFileName", lambda *a, **k: (str(path), ""))
    assert window.files.save_as()


def test_title_shows_the_file_and_an_asterisk_while_unsaved(monkeypatch, window, tmp_path):
    assert window.windowTitle().startswith("untitled") and not window.isWindowModified()
    save_as(monkeypatch, window, tmp_path / "castle.voxw")
    assert window.windowTitle().startswith("castle.voxw") and not window.isWindowModified()
    window.session.world.set_voxel(3, 11, 3, "stone")
    assert window.isWindowModified()
    assert window.files.save()
    assert not window.isWindowModified()
    assert open_world(tmp_path / "castle.voxw").get_voxel(3, 11, 3) == STONE
    assert str((tmp_path / "castle.voxw").resolve()) in window.files.recent_files()


def test_closing_with_unsaved_changes_asks_first(window, dialogs):
    window.session.world.set_voxel(3, 11, 3, "stone")
    window.close()
    assert any(kind == "question" and "Unsaved" in title for kind, title, _ in dialogs)


def test_a_bad_file_shows_an_error_and_keeps_the_world(window, dialogs, tmp_path):
    bad = tmp_path / "bad.voxw"
    bad.write_bytes(b"garbage" * 50)
    world = window.session.world
    assert not window.files.open(str(bad))
    assert window.session.world is world
    assert any(kind == "critical" for kind, _, _ in dialogs)


def test_the_error_of_a_slow_open_is_not_hidden_behind_its_progress_dialog(monkeypatch, window, tmp_path):
    """The "Opening…" progress box sat over the error box, with no Cancel button, and its OK could not be reached."""

    def slow_then_broken(path, progress=None, **options):
        for done in range(8):
            time.sleep(0.1)
            progress(done, 8)
        raise WorldFileError(f"{path} is damaged")

    monkeypatch.setattr("voxedit.session.files.open_document", slow_then_broken)
    progress_dialogs_showing = []

    def critical(parent, title, text, *args, **kwargs):
        progress_dialogs_showing.append(
            [
                w
                for w in QtWidgets.QApplication.topLevelWidgets()
                if isinstance(w, QtWidgets.QProgressDialog) and w.isVisible()
            ]
        )
        return QtWidgets.QMessageBox.StandardButton.Ok

    monkeypatch.setattr(QtWidgets.QMessageBox, "critical", critical)
    assert not window.files.open(str(tmp_path / "slow.voxw"))
    assert progress_dialogs_showing == [[]]


def test_open_restores_the_saved_camera(monkeypatch, window, tmp_path):
    window.session.view.camera = Camera(x=1.0, y=50.0, z=2.0, yaw=33.0, pitch=-10.0)
    save_as(monkeypatch, window, tmp_path / "a.voxw")
    window.session.view.camera = Camera()
    assert window.files.open(str(tmp_path / "a.voxw"))
    assert window.session.view.camera.yaw == 33.0 and window.session.view.camera.y == 50.0
    assert window.session.world.get_voxel(0, 10, 0) == STONE


def test_an_autosave_is_offered_when_the_next_editor_opens_its_world(monkeypatch, window, make_window, tmp_path):
    save_as(monkeypatch, window, tmp_path / "w.voxw")
    window.session.world.set_voxel(4, 11, 4, "glowstone")
    window.files.autosave()
    recovery = window.session.files.recovery_path()
    assert recovery.exists() and not open_world(tmp_path / "w.voxw").get_voxel(4, 11, 4)
    asked = []

    def question(parent, title, *args, **kwargs):
        asked.append(title)
        return Buttons.Yes if title == "Recover" else Buttons.Discard

    monkeypatch.setattr(QtWidgets.QMessageBox, "question", question)
    window.session.close()  # as a kill would: the file's lock goes, the recovery file stays
    later = make_window(World())
    assert later.files.open(str(tmp_path / "w.voxw"))
    assert asked == ["Recover"]  # the first window's own autosave was not offered to it
    assert later.session.world.get_voxel(4, 11, 4) == block_id("glowstone")
    assert later.isWindowModified()


@pytest.mark.skipif(not SHARED_VOX.is_dir(), reason=f"{SHARED_VOX} (shared/data/vox) is absent")
def test_an_import_placed_from_its_preview_is_named_after_its_file(window):
    window.files.preview_vox(str(SHARED_VOX / "chr_knight.vox"))  # what Ctrl+I shows once a file is chosen
    session, canvas = window.session, window.viewport.canvas
    assert session.tools.name == "paste"
    session.tool.press(window.viewport.ray(canvas.width() / 2, canvas.height() / 2))
    assert session.tools.name != "paste" and window.history.stack.text(0) == "Import chr_knight.vox"
    box = session.selection.box  # the placed model
    assert int((session.world.get_region(box.lo, box.hi) != 0).sum()) == 398
    assert window.history.stack.count() == 1  # the model and its colours: one step
    window.history.stack.undo()
    assert not session.world.get_region(box.lo, box.hi).any()


def test_window_shortcuts_for_files_exist(window):
    actions = {a.objectName(): a.shortcut().toString() for a in window.findChildren(QtGui.QAction) if a.objectName()}
    assert actions["save"] == "Ctrl+S" and actions["open"] == "Ctrl+O" and actions["save_as"] == "Ctrl+Shift+S"


@pytest.mark.parametrize("answer", ["Overwrite", "Save As…", "Cancel"])
def test_saving_over_a_file_another_program_replaced_asks_first(monkeypatch, window, tmp_path, answer):
    """A sync client or a checkout put another world at the path: Save asks, and only Overwrite writes there."""
    path, other = tmp_path / "w.voxw", World()
    save_as(monkeypatch, window, path)
    other.set_voxel(20, 20, 20, "stone")
    save_world(other, tmp_path / "other.voxw")
    os.replace(tmp_path / "other.voxw", path)
    window.session.world.set_voxel(3, 11, 3, "glowstone")
    asked = []

    def click(box):
        asked.append(box.text())
        [button] = [b for b in box.buttons() if b.text() == answer]
        button.click()

    monkeypatch.setattr(QtWidgets.QMessageBox, "exec", click)
    new = tmp_path / "new.voxw"
    monkeypatch.setattr(QtWidgets.QFileDialog, "getSaveFileName", lambda *a, **k: (str(new), ""))
    assert window.files.save() == (answer != "Cancel")
    assert asked == [
        f"The file {path} was replaced by another program since it was opened. "
        "Overwrite it with this world, or Save As a new file?"
    ]
    at_path = open_world(path)
    assert at_path.get_voxel(3, 11, 3) == (block_id("glowstone") if answer == "Overwrite" else 0)
    assert at_path.get_voxel(20, 20, 20) == (0 if answer == "Overwrite" else STONE)
    if answer == "Save As…":
        assert open_world(new).get_voxel(3, 11, 3) == block_id("glowstone") and window.session.document.path == str(new)
    assert window.isWindowModified() == (answer == "Cancel")


def test_a_vox_scene_too_large_to_preview_is_offered_for_import_at_the_camera(floor_window, tmp_path, answer):
    """Two voxels 8,191 cells apart: no clip can show them before they land, but they can land."""
    from tests.storage.test_vox_bounds import two_voxels, write

    path = write(tmp_path, two_voxels((8191, 8191, 0)))
    asked = answer(QtWidgets.QMessageBox.StandardButton.Yes)
    window = floor_window
    window.files.preview_vox(str(path))
    assert len(asked) == 1 and "cannot be shown" in asked[0][1]
    assert window.session.tools.name != "paste" and window.session.history.steps[-1].text == f"Import {path.name}"
    world = window.session.world  # the union's lowest corner at the camera's cell (8, 30, 8)
    assert world.get_voxel(8, 30, 8 + 8191) and world.get_voxel(8 + 8191, 30, 8)
    window.session.history.undo()
    assert not world.get_voxel(8, 30, 8 + 8191) and not world.get_voxel(8 + 8191, 30, 8)
