"""Two editors, one file: the lock refuses the second, names the first, and dies with it."""

import os
import signal
import socket
import subprocess
import sys

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.storage import WorldFileError, WorldLockedError, lock_world, open_document, open_world, save_world
from voxedit.world import World

STONE = block_id("stone")

HOLDER_SCRIPT = """
import sys
from voxedit.storage import lock_world
lock = lock_world(sys.argv[1])
print("locked", flush=True)
sys.stdin.read()  # hold it until the test closes our stdin (or kills us)
"""


def small_world(value: int = STONE) -> World:
    world = World()
    world.set_region((0, 0, 0), np.full((8, 8, 8), value, np.uint8))
    return world


@pytest.fixture
def holder(tmp_path):
    """A second editor: another process that holds the lock on w.voxw until it ends."""
    path = tmp_path / "w.voxw"
    save_world(small_world(), path)
    process = subprocess.Popen(
        [sys.executable, "-c", HOLDER_SCRIPT, str(path)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert process.stdout.readline().strip() == "locked"
    yield path, process
    process.kill()
    process.wait()


def test_a_second_editor_is_refused_and_told_who_holds_the_file(holder):
    path, process = holder
    with pytest.raises(WorldLockedError) as refused:
        lock_world(path)
    assert refused.value.holder["pid"] == process.pid and refused.value.holder["host"] == socket.gethostname()
    assert f"process {process.pid}" in str(refused.value) and "read-only copy" in str(refused.value)
    assert isinstance(refused.value, WorldFileError)
    assert open_world(path).get_voxel(1, 1, 1) == STONE  # the read-only copy opens


def test_no_save_writes_over_a_file_another_editor_holds(holder):
    path, _ = holder
    saved = path.read_bytes()
    for as_copy in (False, True):
        with pytest.raises(WorldLockedError):
            save_world(small_world(0), path, as_copy=as_copy)
    assert path.read_bytes() == saved


def test_a_killed_editor_leaves_no_lock_behind(holder):
    path, process = holder
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    with lock_world(path):
        save_world(small_world(0), path)
    assert open_world(path).get_voxel(1, 1, 1) == 0


def test_a_closed_editor_lets_the_next_one_in_and_leaves_nothing_beside_the_file(holder):
    path, process = holder
    process.stdin.close()
    assert process.wait() == 0
    lock = lock_world(path)
    with pytest.raises(WorldLockedError, match=f"process {os.getpid()}"):
        lock_world(path)  # one editor per file, in this process too
    save_world(small_world(0), path)  # held here: saving needs no second lock
    lock.release()
    lock.release()
    assert sorted(p.name for p in path.parent.iterdir()) == ["w.voxw"]


EDITOR_SCRIPT = """
import sys, numpy as np
from voxedit.storage import WorldDocument, WorldFileError, WorldLockedError, lock_world, save_world
from voxedit.world import World
path, locked = sys.argv[1], sys.argv[2] == "locked"
lock = lock_world(path) if locked else None
world = World()
document = WorldDocument()
document.follow(world)
print("ready", flush=True)
for n in range(1, 80):
    world.set_region((0, 0, 0), np.full((64, 32, 64), 1 + n % 5, np.uint8))
    document.metadata["save"] = n
    try:
        # an editor saving its file, or autosaves to it
        save_world(world, path, document=document, as_copy=not locked)
    except WorldLockedError:
        assert not locked  # a save without the editor's lock may meet the other's save
    except WorldFileError as error:
        print("failed:", error, flush=True)
        sys.exit(3)
"""


@pytest.mark.parametrize("locked", ["locked", "unlocked"])
def test_a_save_as_over_a_file_another_process_is_saving_harms_neither(tmp_path, locked):
    """Against an editor holding the file every Save As is refused; against bare saves (no editor lock)
    the two take turns. Either way the other process's saves never fail and the file is always whole."""
    path = tmp_path / "w.voxw"
    process = subprocess.Popen(
        [sys.executable, "-c", EDITOR_SCRIPT, str(path), locked], stdout=subprocess.PIPE, text=True
    )
    assert process.stdout.readline().strip() == "ready"
    mine, refused = small_world(7), 0
    while process.poll() is None:
        try:
            save_world(mine, path, as_copy=True)
        except WorldLockedError:
            refused += 1
    assert process.wait() == 0, process.stdout.read()
    world, document = open_document(path)
    n = document.metadata.get("save")
    expected = np.full((8, 8, 8), 7 if n is None else 1 + n % 5, np.uint8)
    np.testing.assert_array_equal(world.get_region((0, 0, 0), (8, 8, 8)), expected)
    assert refused > 0 or locked == "unlocked"  # bare saves may happen never to meet


def test_a_second_name_of_the_same_file_is_refused_as_the_first_is(holder, tmp_path):
    """A hard link gives the held file a second name and a lock file of its own beside it: the file's own
    lock still refuses the second editor, names the first, and leaves the read-only copy to it."""
    path, process = holder
    (tmp_path / "elsewhere").mkdir()
    other_name = tmp_path / "elsewhere" / "same.voxw"
    os.link(path, other_name)
    with pytest.raises(WorldLockedError, match=f"process {process.pid}") as refused:
        lock_world(other_name)
    assert "read-only copy" in str(refused.value)
    with pytest.raises(WorldLockedError):
        save_world(small_world(0), other_name)  # a save takes the lock for its length: refused too
    assert open_world(other_name).get_voxel(1, 1, 1) == STONE
    assert sorted(p.name for p in other_name.parent.iterdir()) == ["same.voxw"]


def test_the_lock_follows_the_file_a_save_writes_anew(tmp_path):
    path = tmp_path / "w.voxw"
    save_world(small_world(), path)
    lock = lock_world(path)
    inode = path.stat().st_ino
    save_world(small_world(0), path)  # complete: a new file renamed into place
    assert path.stat().st_ino != inode
    os.link(path, tmp_path / "link.voxw")
    with pytest.raises(WorldLockedError, match=f"process {os.getpid()}"):
        lock_world(tmp_path / "link.voxw")
    lock.release()
    lock_world(tmp_path / "link.voxw").release()
