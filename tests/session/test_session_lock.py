"""A session holds the lock of the file it has open: open, Save As, replacing the world and closing move or
release it, and a file another editor (a real second process) holds is refused, or opened as a copy."""

import os

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.session import EditorSession
from voxedit.storage import WorldLockedError, save_world
from voxedit.world import World

from .editors import lock_seen_from_outside, start_holder

STONE = block_id("stone")
HERE = f"held by {os.getpid()}"


def stone_file(path):
    world = World()
    world.set_region((0, 0, 0), np.full((8, 8, 8), STONE, np.uint8))
    save_world(world, path)
    return path


@pytest.fixture
def holder(tmp_path):
    path = stone_file(tmp_path / "held.voxw")
    process = start_holder(path)
    yield path, process
    process.kill()
    process.wait()


def test_the_open_file_is_held_until_save_as_moves_the_lock_and_close_lets_it_go(tmp_path):
    a, b = stone_file(tmp_path / "a.voxw"), tmp_path / "b.voxw"
    s = EditorSession.open(a)
    assert lock_seen_from_outside(a) == HERE
    s.world.set_voxel(1, 9, 1, "stone")
    s.save()
    assert lock_seen_from_outside(a) == HERE
    s.save(b)  # Save As: the new file is held, the old one let go
    assert lock_seen_from_outside(b) == HERE and lock_seen_from_outside(a) == "free"
    s.files.open(a)
    assert lock_seen_from_outside(a) == HERE and lock_seen_from_outside(b) == "free"
    s.replace_world(World())  # an untitled world: nothing held
    assert lock_seen_from_outside(a) == "free"
    s.files.open(b)
    s.close()
    assert lock_seen_from_outside(b) == "free"


def test_a_file_another_editor_holds_is_refused_and_nothing_changes(holder, tmp_path):
    path, process = holder
    mine = stone_file(tmp_path / "mine.voxw")
    s = EditorSession.open(mine)
    world = s.world
    with pytest.raises(WorldLockedError) as refused:
        s.files.open(path)
    assert refused.value.holder["pid"] == process.pid
    assert s.world is world and s.document.path == str(mine) and lock_seen_from_outside(mine) == HERE
    with pytest.raises(WorldLockedError):
        EditorSession.open(path)
    with pytest.raises(WorldLockedError):  # Save As over the held file
        s.save(path)
    assert s.document.path == str(mine) and lock_seen_from_outside(mine) == HERE
    assert lock_seen_from_outside(path) == f"held by {process.pid}"


def test_a_read_only_copy_opens_untitled_and_saves_only_under_a_new_name(holder, tmp_path):
    path, process = holder
    s = EditorSession(World())
    s.files.open(path, read_only=True)
    assert s.document.path is None and s.document.copy_of == str(path)
    assert s.world.get_voxel(1, 1, 1) == STONE
    s.world.set_voxel(1, 9, 1, "stone")
    with pytest.raises(ValueError, match="needs a path"):
        s.save()
    s.save(tmp_path / "copy.voxw")
    assert s.document.path == str(tmp_path / "copy.voxw") and s.document.copy_of is None
    assert lock_seen_from_outside(path) == f"held by {process.pid}"
    assert lock_seen_from_outside(tmp_path / "copy.voxw") == HERE
    s.close()
