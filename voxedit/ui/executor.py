"""The QThreadPool executor: mesh jobs on pool threads, their results back on the main thread."""

from __future__ import annotations

import logging

from PySide6 import QtCore


class _Relay(QtCore.QObject):
    """Lives on the main thread; a signal emitted from a worker reaches it queued."""

    finished = QtCore.Signal(object, object)  # done callback, result

    def __init__(self):
        super().__init__()
        self.finished.connect(self._on_finished)

    @QtCore.Slot(object, object)
    def _on_finished(self, done, result) -> None:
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
            return
        self._relay.finished.emit(self._done, result)


class QThreadPoolExecutor:
    """Implements voxedit.jobs.Executor on a QThreadPool (the global one by default)."""

    def __init__(self, pool: QtCore.QThreadPool | None = None):
        self.pool = pool or QtCore.QThreadPool.globalInstance()
        self._relay = _Relay()

    def submit(self, job, done) -> None:
        self.pool.start(_Job(job, done, self._relay))

    def wait(self, msecs: int = 30_000) -> bool:
        """Block until queued jobs finish (tests and shutdown only)."""
        return self.pool.waitForDone(msecs)
