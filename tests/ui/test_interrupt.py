"""Ctrl+C in the terminal that started the editor: the first asks about unsaved changes as Ctrl+Q does, and a
second (also while that question is up) ends the editor at once with the work in the recovery file."""

import os
import signal
import subprocess
import sys
import time

from PySide6 import QtWidgets

from voxedit.storage import WorldFileError, open_world
from voxedit.world import World

CHILD = """
import sys
import numpy as np
from PySide6 import QtCore, QtWidgets
app = QtWidgets.QApplication([])
app.setOrganizationName("voxedit-tests")
app.setApplicationName("interrupt")
from voxedit.edit import Brush
from voxedit.ui.app import make_session, stop_on_interrupt
from voxedit.ui.main_window import MainWindow
from voxedit.world import World
world = World()
world.set_region((0, 10, 0), np.full((16, 1, 16), 1, np.uint8))
window = MainWindow(make_session(world))
window.show()
if sys.argv[1] == "edited":
    window.session.apply(Brush("cube", 0, "add", "glowstone"), (3, 11, 3))
stop_on_interrupt(app, window)
asked = []

def tell_questions():  # the real question box, in its own nested event loop: say when one is up
    box = app.activeModalWidget()
    if isinstance(box, QtWidgets.QMessageBox) and not asked:
        asked.append(box)
        print("asked:", box.windowTitle(), flush=True)

questions = QtCore.QTimer()
questions.timeout.connect(tell_questions)
questions.start(20)
QtCore.QTimer.singleShot(300, lambda: print(window.session.files.recovery_path(), flush=True))
sys.exit(app.exec())
"""


def start_child(tmp_path, state: str) -> tuple[subprocess.Popen, str]:
    """The editor in a child process over a small world (`state`: "edited" or "clean"), Ctrl+C handled as
    `voxedit` handles it; the child and the path of its recovery file, once it runs."""
    env = {
        **os.environ,
        "QT_QPA_PLATFORM": "offscreen",
        "XDG_DATA_HOME": str(tmp_path),
        "XDG_CONFIG_HOME": str(tmp_path),
    }
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, state], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    recovery = child.stdout.readline().strip()
    assert recovery, child.stderr.read()
    return child, recovery


def test_ctrl_c_asks_first_and_a_second_ends_the_editor_keeping_the_work(tmp_path, monkeypatch, dialogs, make_window):
    child, recovery = start_child(tmp_path, "edited")
    child.send_signal(signal.SIGINT)
    assert child.stdout.readline().strip() == "asked: Unsaved changes"
    time.sleep(0.5)
    assert child.poll() is None  # the question waits for an answer
    interrupted = time.perf_counter()
    child.send_signal(signal.SIGINT)  # heard from inside the question's event loop
    child.wait(timeout=10)
    assert time.perf_counter() - interrupted < 2.0
    assert child.returncode == 128 + signal.SIGINT
    stderr = child.stderr.read()
    assert "Traceback" not in stderr
    assert f"voxedit: unsaved work written to {recovery}\n" in stderr
    assert open_world(recovery).get_voxel(3, 11, 3) != 0
    # the next start offers it
    monkeypatch.setattr("voxedit.ui.app.app_data_dir", lambda: os.path.dirname(recovery))
    window = make_window(World())
    window.files.offer_recovery()
    assert any(kind == "question" and title == "Recover" for kind, title, _ in dialogs)


def test_ctrl_c_without_unsaved_changes_ends_the_editor_at_once(tmp_path):
    child, recovery = start_child(tmp_path, "clean")
    interrupted = time.perf_counter()
    child.send_signal(signal.SIGINT)
    child.wait(timeout=10)
    assert time.perf_counter() - interrupted < 2.0
    assert child.returncode == 128 + signal.SIGINT
    assert child.stdout.read() == "" and "voxedit:" not in child.stderr.read()  # nothing asked, nothing written
    assert not os.path.exists(recovery)


def test_a_ctrl_c_after_its_question_was_cancelled_quits_keeping_the_work(floor_window, answer, capsys):
    """The first Ctrl+C asks (Cancel keeps the window); the next one writes the recovery and closes."""
    asked = answer(QtWidgets.QMessageBox.StandardButton.Cancel)
    window = floor_window
    window.session.world.set_voxel(3, 11, 3, "glowstone")
    assert not window.interrupt()
    assert [title for title, _ in asked] == ["Unsaved changes"] and window.isVisible()
    recovery = window.session.files.recovery_path()
    assert not recovery.exists()
    assert window.interrupt()
    assert not window.isVisible() and [title for title, _ in asked] == ["Unsaved changes"]
    assert open_world(recovery).get_voxel(3, 11, 3) != 0
    assert capsys.readouterr().err == f"voxedit: unsaved work written to {recovery}\n"


COPY_THEN_QUIT = """
import sys
import numpy as np
from PySide6 import QtCore, QtGui, QtWidgets
app = QtWidgets.QApplication([])
from voxedit.edit import Box
from voxedit.edit.selection import Selection
from voxedit.ui.app import make_session, release_offscreen_clipboard
from voxedit.ui.main_window import MainWindow
from voxedit.world import World
world = World()
world.set_region((0, 10, 0), np.full((4, 1, 4), 1, np.uint8))
window = MainWindow(make_session(world))
window.session.select(Selection(Box((0, 10, 0), (4, 11, 4))))
window.findChild(QtGui.QAction, "copy").trigger()
print(app.clipboard().mimeData().text(), flush=True)
app.aboutToQuit.connect(release_offscreen_clipboard)
QtCore.QTimer.singleShot(0, app.quit)
sys.exit(app.exec())
"""


def test_quitting_after_a_copy_exits_cleanly(tmp_path):
    """Qt's off-screen platform crashed the process at exit once a copy had filled the clipboard."""
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "XDG_DATA_HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", COPY_THEN_QUIT], capture_output=True, text=True, env=env, timeout=60)
    assert done.stdout.startswith("voxedit clip, 4 × 1 × 4"), done.stderr
    assert done.returncode == 0, done.stderr


def test_a_ctrl_c_that_cannot_write_the_recovery_leaves_the_window_open(floor_window, monkeypatch, capsys):
    """The work would be lost: the window stays, and stderr says why."""
    window = floor_window
    window.session.world.set_voxel(3, 11, 3, "glowstone")
    monkeypatch.setattr(QtWidgets.QMessageBox, "question", lambda *a, **k: QtWidgets.QMessageBox.StandardButton.Cancel)

    def disk_full():
        raise WorldFileError("could not save: No space left on device")

    monkeypatch.setattr(window.session.files, "autosave", disk_full)
    assert not window.interrupt() and not window.interrupt()
    assert window.isVisible()
    assert "voxedit: unsaved work could not be written" in capsys.readouterr().err
    discard = QtWidgets.QMessageBox.StandardButton.Discard  # so that the fixture's close goes through
    monkeypatch.setattr(QtWidgets.QMessageBox, "question", lambda *a, **k: discard)


def test_ctrl_c_during_a_save_waits_for_it_and_then_quits_keeping_the_work(
    floor_window, qtbot, tmp_path, monkeypatch, capsys
):
    """The save's progress dialog lets events through, and with them the signal's timer: the window never
    closes mid-write (its world would go under the save), but once the save is done."""
    window = floor_window
    path = tmp_path / "w.voxw"
    window.session.save(path)
    for x in range(0, 70 * 32, 32):  # enough chunks that progress is called during the save
        window.session.world.set_voxel(x, 11, 0, "glowstone")
    monkeypatch.setattr(QtWidgets.QMessageBox, "question", lambda *a, **k: QtWidgets.QMessageBox.StandardButton.Cancel)
    exits = []
    monkeypatch.setattr(QtWidgets.QApplication, "exit", lambda code=0: exits.append(code))
    save = window.session.save
    interrupts = []

    def save_with_ctrl_c(path=None, progress=None, **kwargs):
        def pumped(done, total):  # as the window's progress dialog does: events, the signal's timer among them
            if len(interrupts) < 2:
                interrupts.append(window.interrupt())
            progress(done, total)

        return save(path, pumped, **kwargs)

    monkeypatch.setattr(window.session, "save", save_with_ctrl_c)
    assert window.files.save()
    assert interrupts == [False, False] and window.isVisible()  # asked (cancelled), then waited for the save
    qtbot.waitUntil(lambda: not window.isVisible())
    assert exits == [128 + signal.SIGINT]
    assert open_world(path).get_voxel(32 * 69, 11, 0) != 0  # the save went through whole
    assert "unsaved work written to" in capsys.readouterr().err
