"""Recovery in the window, the way a person lives it: an editor crashes after its autosave (a child process
that exits hard), the editor starts again, offers the recovery, the person takes it, saves and closes, and
the file then holds what the crashed editor had. The recovery is offered by whichever route its world is
opened, and never when the file was saved after it."""

import numpy as np
import pytest
from PySide6 import QtWidgets

from voxedit.blocks import block_id
from voxedit.edit import Brush
from voxedit.session import EditorSession
from voxedit.storage import open_world, save_world
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.ui.app import open_at_start
from voxedit.world import World

from ..session.crash import assert_world_has, crash_after_autosave

STONE = block_id("stone")
Buttons = QtWidgets.QMessageBox.StandardButton


@pytest.fixture
def take_recovery(monkeypatch, dialogs):
    """Answer Yes to "Recover" (and Discard to unsaved changes), recording every question."""

    def question(parent, title, text, *args, **kwargs):
        dialogs.append(("question", title, text))
        return Buttons.Yes if title == "Recover" else Buttons.Discard

    monkeypatch.setattr(QtWidgets.QMessageBox, "question", question)
    return dialogs


def start_editor(make_window, path=None):
    """The editor as `voxedit [PATH]` starts it: the default world, then the file, then the recovery offer."""
    generator = TerrainGenerator(seed=1)
    window = make_window(World(generator=generator), spawn_camera(generator))
    open_at_start(window, None if path is None else str(path))
    return window


def offered(dialogs) -> list:
    return [text for kind, title, text in dialogs if title == "Recover"]


def test_an_untitled_world_is_offered_after_a_crash_recovered_saved_and_reopened(
    make_window, take_recovery, monkeypatch, tmp_path
):
    app_data = tmp_path / "app-data"  # where the window's untitled autosave goes (see conftest)
    crashed = crash_after_autosave("generated", app_data, tmp=tmp_path)
    other = tmp_path / "other.voxw"
    save_world(World(), other)
    first = start_editor(make_window, other)  # a start on another file neither offers nor deletes it
    assert offered(take_recovery) == [] and (app_data / "untitled.voxw.recovery").exists()
    first.close()
    window = start_editor(make_window)
    assert len(offered(take_recovery)) == 1 and window.session.modified
    named = tmp_path / "named.voxw"
    monkeypatch.setattr(QtWidgets.QFileDialog, "getSaveFileName", lambda *a, **k: (str(named), ""))
    assert window.files.save()  # untitled: Save asks for a name
    window.close()
    assert not (app_data / "untitled.voxw.recovery").exists()
    assert_world_has(open_world(named), crashed)


def test_a_plain_world_with_a_cleared_chunk_is_recovered_saved_and_reopened(make_window, take_recovery, tmp_path):
    path = tmp_path / "w.voxw"
    world = World()
    world.set_region((0, 0, 0), np.full((96, 12, 96), STONE, np.uint8))
    world.set_region((32, 0, 32), np.full((32, 32, 32), STONE, np.uint8))
    save_world(world, path)
    crashed = crash_after_autosave("plain", tmp_path, path)
    window = start_editor(make_window, path)
    assert len(offered(take_recovery)) == 1 and window.session.modified
    assert window.files.save()
    window.close()
    assert not (tmp_path / "w.voxw.recovery").exists()
    assert_world_has(open_world(path), crashed)


def interrupted_editor(path, data_dir):
    """An editor that puts glowstone at (4, 11, 4), autosaves and ends keeping its recovery (a second Ctrl+C)."""
    session = EditorSession.open(path, data_dir=data_dir)
    session.apply(Brush("cube", 0, "add", "glowstone"), (4, 11, 4))
    recovery = session.files.autosave()
    session.close()
    return recovery


def floor_file(path) -> None:
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    save_world(world, path)


def open_by(route: str, make_window, monkeypatch, path):
    """The editor, and `path` opened in it the way a person would by `route`."""
    if route == "command line":
        return start_editor(make_window, path)
    window = start_editor(make_window)
    if route == "open dialog":
        monkeypatch.setattr(QtWidgets.QFileDialog, "getOpenFileName", lambda *a, **k: (str(path), ""))
        window.files.open_dialog()
    else:  # the File menu's Open Recent
        window.files.add_recent(str(path))
        menu = QtWidgets.QMenu(window)
        window.files.fill_recent_menu(menu)
        menu.actions()[0].trigger()
    return window


@pytest.mark.parametrize("route", ["command line", "open dialog", "open recent"])
def test_the_work_an_interrupted_editor_left_is_offered_by_every_route_its_world_opens(
    make_window, take_recovery, monkeypatch, tmp_path, route
):
    path = tmp_path / "w.voxw"
    floor_file(path)
    recovery = interrupted_editor(path, tmp_path)
    window = open_by(route, make_window, monkeypatch, path)
    assert len(offered(take_recovery)) == 1 and str(recovery) in offered(take_recovery)[0]
    assert window.session.world.get_voxel(4, 11, 4) == block_id("glowstone") and window.isWindowModified()
    assert window.files.save()
    window.close()
    assert not recovery.exists() and open_world(path).get_voxel(4, 11, 4) == block_id("glowstone")


def test_declining_the_offered_work_deletes_it(make_window, dialogs, monkeypatch, tmp_path):
    path = tmp_path / "w.voxw"
    floor_file(path)
    recovery = interrupted_editor(path, tmp_path)
    window = open_by("open recent", make_window, monkeypatch, path)  # the dialogs fixture answers No
    assert len(offered(dialogs)) == 1 and not recovery.exists()
    assert window.session.world.get_voxel(4, 11, 4) == 0 and not window.isWindowModified()


def test_a_recovery_older_than_its_file_is_not_offered(make_window, take_recovery, tmp_path):
    """The file was saved after the autosave was written (by an editor elsewhere, through a sync client):
    the autosave is kept aside, and the world opens as its file has it."""
    path = tmp_path / "w.voxw"
    floor_file(path)
    recovery = interrupted_editor(path, tmp_path)
    world = open_world(path)
    world.set_voxel(5, 11, 5, "stone")
    save_world(world, path)
    window = start_editor(make_window, path)
    assert offered(take_recovery) == [] and not window.isWindowModified()
    assert window.session.world.get_voxel(5, 11, 5) == STONE and window.session.world.get_voxel(4, 11, 4) == 0
    assert not recovery.exists() and open_world(tmp_path / "w.voxw.recovery-stale-1").get_voxel(4, 11, 4)
