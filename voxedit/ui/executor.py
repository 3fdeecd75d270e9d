"""The QThreadPool executor: mesh jobs on pool threads, their results back on the main thread."""

from __future__ import annotations

import logging

from PySide6 import QtCore

_FAILED = object()


class _Relay(QtCore.QObject):
    """Lives on the main thread; a signal emitted from a worker reaches it queued."""

    finished = QtCore.Signal(object, object, object)  # the job, its done callback, its result

    def __init__(self, running: set):
        super().__init__()
        self._running = running
        self.finished.connect(self._on_finished)

    @QtCore.Slot(object, object, object)
    def _on_finished(self, job, done, result) -> None:
        self._running.discard(job)
        if result is not _FAILED:
            done(result)


class _Job(QtCore.QRunnable):
    def __init__(self, job, done, relay: _Relay):
        super().__init__()
        self._job, self._done, self._relay = job, done, relay

    def run(self) -> None:
        try:
            result = self._job()
        except Exception:  # a worker must never take the pool down: log it (the window shows it)
            logging.getLogger("voxedit.jobs").exception("a background job failed")
            result = _FAILED
        self._relay.finished.emit(self, self._done, result)


class QThreadPoolExecutor:
    """Implements voxedit.jobs.Executor on a QThreadPool (the global one by default)."""

    def __init__(self, pool: QtCore.QThreadPool | None = None):
        self.pool = pool or QtCore.QThreadPool.globalInstance()
        # runnables are kept until they report back: one the garbage collector took would never run
        self._running: set = set()
        self._relay = _Relay(self._running)

    def submit(self, job, done) -> None:
        runnable = _Job(job, done, self._relay)
        runnable.setAutoDelete(False)
        self._running.add(runnable)
        self.pool.start(runnable)

    def wait(self, msecs: int = 30_000) -> bool:
        """Block until queued jobs finish (tests and shutdown only)."""
        return self.pool.waitForDone(msecs)
