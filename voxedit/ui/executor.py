"""The QThreadPool executor: mesh jobs on pool threads, their results back on the main thread.

The pool deletes each runnable once it has run (auto-delete). A runnable
carries only its job and a number; the callbacks wait on the main thread
under that number, with the runnable itself, so that the garbage collector
never takes a runnable the pool has yet to run, and nothing of a finished
job (a chunk's snapshot, its callbacks) stays behind.
"""

from __future__ import annotations

from itertools import count

from PySide6 import QtCore

from voxedit.jobs.mesh_jobs import report_failure


class _Relay(QtCore.QObject):
    """Lives on the main thread; a signal emitted from a worker reaches it queued."""

    finished = QtCore.Signal(object, object, object)  # the job's number, its result, the exception it raised

    def __init__(self):
        super().__init__()
        self.waiting: dict = {}  # number -> (runnable, done, failed) of every job submitted and not back
        self.finished.connect(self._on_finished)

    @QtCore.Slot(object, object, object)
    def _on_finished(self, number, result, error) -> None:
        _, done, failed = self.waiting.pop(number)
        if error is None:
            done(result)
        else:
            report_failure(failed, error)


class _Job(QtCore.QRunnable):
    def __init__(self, number: int, job, relay: _Relay):
        super().__init__()
        self._number, self._job, self._relay = number, job, relay

    def run(self) -> None:
        job, self._job = self._job, None  # the job holds its inputs (a chunk's snapshot): let them go once run
        try:
            result, error = job(), None
        except Exception as exc:  # noqa: BLE001 - a worker must never take the pool down: the owner hears of it
            result, error = None, exc
        self._relay.finished.emit(self._number, result, error)


class QThreadPoolExecutor:
    """Implements voxedit.jobs.Executor on a QThreadPool (the global one by default)."""

    def __init__(self, pool: QtCore.QThreadPool | None = None):
        self.pool = pool or QtCore.QThreadPool.globalInstance()
        self._relay = _Relay()
        self._numbers = count()

    def submit(self, job, done, failed=None) -> None:
        """Run `job` on the pool; `done(result)` or `failed(error)` (logged when None) on the main thread."""
        number = next(self._numbers)
        runnable = _Job(number, job, self._relay)
        self._relay.waiting[number] = (runnable, done, failed)
        self.pool.start(runnable)

    @property
    def jobs_out(self) -> int:
        """Jobs submitted whose results have not come back yet."""
        return len(self._relay.waiting)

    def wait(self, msecs: int = 30_000) -> bool:
        """Block until queued jobs finish (tests only)."""
        return self.pool.waitForDone(msecs)

    def shutdown(self, msecs: int = 5_000) -> bool:
        """Drop the jobs that have not started and wait for the running ones: the window is closing."""
        self.pool.clear()
        return self.pool.waitForDone(msecs)
