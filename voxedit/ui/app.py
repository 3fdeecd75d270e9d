"""Starting the editor: the Qt application, the session of the first world, the main window, and Ctrl+C."""

from __future__ import annotations

import signal
import sys

from PySide6 import QtCore, QtWidgets

from voxedit.camera import Camera
from voxedit.render.gpu import NoAdapterError
from voxedit.session import EditorSession
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.ui.executor import QThreadPoolExecutor
from voxedit.ui.main_window import MainWindow
from voxedit.world import World

#: the world the editor opens with when given no file
DEFAULT_SEED = 1
#: how often Python gets to run signal handlers while Qt's event loop waits (ms)
SIGNAL_POLL_MS = 200


def app_data_dir() -> str:
    return QtCore.QStandardPaths.writableLocation(QtCore.QStandardPaths.StandardLocation.AppDataLocation)


def make_session(world: World, camera: Camera | None = None) -> EditorSession:
    """A session for the window: meshing and streaming on the Qt thread pool, autosaves in app data."""
    workers = max(1, QtCore.QThreadPool.globalInstance().maxThreadCount())
    return EditorSession(
        world,
        camera=camera,
        executor=QThreadPoolExecutor(),
        stream=True,
        stream_jobs=2 * workers,
        data_dir=app_data_dir(),
    )


def stop_on_interrupt(app: QtWidgets.QApplication, window: MainWindow) -> None:
    """Let Ctrl+C in the terminal (SIGINT) end the editor as Ctrl+Q does: it asks about unsaved changes, and
    a second Ctrl+C ends it at once, unsaved work written to the recovery file (see `MainWindow.interrupt`).

    Python runs signal handlers only between bytecodes, and Qt's event loop
    waits in C++, so a timer wakes the interpreter a few times a second; it
    runs in every event loop, the question's nested one too, so a second
    Ctrl+C is heard while the first one's question is up. On each wake it
    also puts this handler back if another took its place: rendercanvas's
    loop installs its own when it starts, which only closes the canvases and
    leaves the window running. Exiting the app ends any dialog's loop too.
    """

    def interrupted() -> None:
        if window.interrupt():
            app.exit(128 + signal.SIGINT)  # as a shell reports a process Ctrl+C ended

    def on_sigint(*_) -> None:
        QtCore.QTimer.singleShot(0, interrupted)

    def keep_handler() -> None:
        if signal.getsignal(signal.SIGINT) is not on_sigint:
            signal.signal(signal.SIGINT, on_sigint)

    keep_handler()
    waker = QtCore.QTimer(app)
    waker.timeout.connect(keep_handler)
    waker.start(SIGNAL_POLL_MS)


def release_offscreen_clipboard() -> None:
    """Empty the clipboard before Qt's off-screen platform ends (scripts, tests, CI).

    That platform deletes what the clipboard holds in a static destructor that
    runs after PySide6 has shut down, which crashes the process (exit 139) once
    a copy put data there. Other platforms hand the data to the system first.
    """
    app = QtWidgets.QApplication.instance()
    if app is not None and app.platformName() == "offscreen":
        app.clipboard().clear()


def run_editor(path: str | None = None) -> int:
    """Open the main window (on `path`, or on the procedural world) and run until it closes."""
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    app.setOrganizationName("voxedit")
    app.setApplicationName("voxedit")
    generator = TerrainGenerator(seed=DEFAULT_SEED)
    try:
        window = MainWindow(make_session(World(generator=generator), spawn_camera(generator)))
    except NoAdapterError as error:
        QtWidgets.QMessageBox.critical(None, "voxedit", str(error))
        return 1
    stop_on_interrupt(app, window)
    app.aboutToQuit.connect(release_offscreen_clipboard)
    window.show()
    open_at_start(window, path)
    return app.exec()


def open_at_start(window: MainWindow, path: str | None) -> None:
    """What a start does once the window shows: open `path` if given, which offers the unsaved work an
    editor left on it; without one (or when it cannot be opened) offer the untitled world's. The untitled
    world's recovery is never deleted by opening a path at start: it waits to be offered at a start without
    one."""
    if path is None or not window.files.open(path, keep_recovery=True):
        window.files.offer_recovery()
