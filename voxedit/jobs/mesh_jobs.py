"""Meshing off the main thread: immutable requests in, packed arrays out, stale results dropped.

On the main thread the scheduler snapshots a chunk with the border it needs
(blocks and light, `World.padded_chunk`) and its version. A worker meshes
and packs the copy; the numba kernel releases the GIL. Only a few jobs are
in flight at a time: the rest of a big change (a colour's opacity in a
world of thousands of chunks) waits as keys, and each is snapshot as a job
finishes, so snapshots cost memory only for the jobs running and the main
thread takes them a few at a time between events, not all at once. Back on
the main thread a result is kept only if the chunk's version is still the
one it was made from. The results of one change are delivered together, so a frame
never shows half an edit. A job that fails is tried once more; if it fails
again the error is logged (the window shows it), the chunk keeps its
previous mesh, and the batch completes without it, so later batches never
wait behind a broken one.
"""

from __future__ import annotations

import logging
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from voxedit.blocks import PaletteTables
from voxedit.meshing import PackedMesh, Snapshot, empty_mesh, mesh
from voxedit.world import ChunkKey, World
from voxedit.world.chunk import CHUNKS_HIGH

log = logging.getLogger("voxedit.jobs")

#: the version of a result that must not be used (the chunk changed before its job ran, or the job failed)
STALE = -1


@dataclass(frozen=True)
class MeshRequest:
    key: ChunkKey
    version: int
    blocks: np.ndarray
    light: np.ndarray
    method: str
    #: the world's palette tables when the snapshot was taken (None: the built-in palette's)
    tables: PaletteTables | None = None


@dataclass(frozen=True)
class MeshResult:
    key: ChunkKey
    version: int
    mesh: PackedMesh | None  # None for a stale result


class Executor(Protocol):
    def submit(self, job: Callable[[], object], done: Callable[[object], None], failed: Callable | None = None) -> None:
        """Run `job()` somewhere; on the owning thread call `done(result)`, or `failed(error)` when the
        job raised (without `failed` the error is logged)."""


def report_failure(failed: Callable | None, error: BaseException) -> None:
    """Hand a job's exception to its `failed` callback, or log it when there is none."""
    if failed is None:
        log.error("a background job failed", exc_info=error)
    else:
        failed(error)


class SyncExecutor:
    """Runs each job at once on the calling thread: deterministic, for tests and `voxedit render`."""

    def submit(self, job, done, failed=None) -> None:
        try:
            result = job()
        except Exception as error:  # noqa: BLE001 - a job's failure goes to its owner, as on a pool
            report_failure(failed, error)
            return
        done(result)


def run_mesh_job(request: MeshRequest) -> MeshResult:
    """Mesh and pack one snapshot, with the chunk's face connectivity for the renderer's occlusion walk;
    touches nothing shared, so any thread may run it."""
    packed = mesh(Snapshot(request.blocks, request.light), request.method, request.tables)
    return MeshResult(request.key, request.version, packed)


def _mesh_unless_stale(request: MeshRequest, current_version: Callable[[ChunkKey], int]) -> MeshResult:
    """`run_mesh_job`, unless the chunk changed again before the job started (its result would be thrown away)."""
    if current_version(request.key) != request.version:
        return MeshResult(request.key, STALE, None)
    return run_mesh_job(request)


class MeshScheduler:
    """Keeps meshes in step with a world: snapshots changed chunks, runs jobs, delivers fresh results.

    `deliver(results)` receives a dict key -> MeshResult, one call per change
    once all its chunks are meshed (results made stale meanwhile are left out).

    With `snapshots` set, chunks are meshed elsewhere (on the GPU): each change's
    snapshots go to `snapshots(list of MeshRequest)` at once, as culled requests
    for the GPU's queue (`voxedit.jobs.gpu_queue`), on the calling thread, in
    one call per change; chunks surely empty still come through `deliver` as
    empty meshes.
    """

    def __init__(
        self,
        world: World,
        executor: Executor,
        deliver: Callable[[dict], None],
        method: str = "greedy",
        retries: int = 1,
        snapshots: Callable[[list], None] | None = None,
        in_flight: int = 64,
    ):
        self.world = world
        self.executor = executor
        self.deliver = deliver
        self.method = method
        self.retries = retries
        self.snapshots = snapshots
        self.max_in_flight = in_flight  # jobs submitted and not yet back: enough to keep every worker busy
        self._batches: list[dict] = []  # each: {"waiting": set of keys, "results": {}}
        self._queued: deque = deque()  # (batch, key) not snapshot yet, in the order asked
        self._in_flight = 0
        self._submitting = False
        world.events.changed.connect(self._on_world_changed)

    def close(self) -> None:
        """Stop following the world (it is being replaced): nothing queued is meshed, and results of jobs still
        out are dropped, so no mesh of this world reaches whoever shows the next."""
        self.world.events.changed.disconnect(self._on_world_changed)
        self._queued.clear()
        self._batches.clear()

    def _on_world_changed(self, change) -> None:
        self.request(change.remesh)

    @property
    def pending(self) -> int:
        """Chunks still being meshed."""
        return sum(len(b["waiting"]) for b in self._batches)

    def request(self, keys) -> None:
        """Mesh these chunks again (called for every change of the world)."""
        keys = [k for k in keys if 0 <= k[1] < CHUNKS_HIGH]
        if not keys:
            return
        if self.snapshots is not None:
            self._hand_over(keys)
            return
        batch = {"waiting": set(keys), "results": {}}
        self._batches.append(batch)
        for key in keys:
            if self.world.surely_empty(key):  # air in and around it: no faces, no job
                self._done(batch, MeshResult(key, self.world.chunk_version(key), empty_mesh()))
            else:
                self._queued.append((batch, key))
        self._submit_queued()

    def _submit_queued(self) -> None:
        """Snapshot and submit queued chunks while fewer than `max_in_flight` jobs are out. A job that ends
        at once (a synchronous executor) comes back here from inside the loop; the loop goes on instead."""
        if self._submitting:
            return
        self._submitting = True
        try:
            while self._queued and self._in_flight < self.max_in_flight:
                batch, key = self._queued.popleft()
                blocks, light = self.world.padded_chunk(*key)
                version = self.world.chunk_version(key)
                request = MeshRequest(key, version, blocks, light, self.method, self.world.palette.tables)
                self._in_flight += 1
                self._submit(batch, request, self.retries)
        finally:
            self._submitting = False

    def _hand_over(self, keys) -> None:
        """Snapshots of the change's chunks for the GPU mesher, and empty meshes for the chunks surely empty."""
        empty = {}
        snapshots = []
        for key in keys:
            if self.world.surely_empty(key):
                empty[key] = MeshResult(key, self.world.chunk_version(key), empty_mesh())
            else:
                blocks, light = self.world.padded_chunk(*key)
                version = self.world.chunk_version(key)
                snapshots.append(MeshRequest(key, version, blocks, light, "culled", self.world.palette.tables))
        if empty:
            self.deliver(empty)
        if snapshots:
            self.snapshots(snapshots)

    def _submit(self, batch: dict, request: MeshRequest, tries_left: int) -> None:
        self.executor.submit(
            lambda: _mesh_unless_stale(request, self.world.chunk_version),
            lambda result: self._returned(batch, result),
            lambda error: self._failed(batch, request, error, tries_left),
        )

    def _returned(self, batch: dict, result: MeshResult) -> None:
        """A job is back: take its result, and send the next queued chunk out in its place."""
        self._in_flight -= 1
        self._done(batch, result)
        self._submit_queued()

    def _failed(self, batch: dict, request: MeshRequest, error: BaseException, tries_left: int) -> None:
        if tries_left > 0:
            self._submit(batch, request, tries_left - 1)
            return
        log.error("meshing chunk %s failed; it keeps its previous mesh", request.key, exc_info=error)
        self._returned(batch, MeshResult(request.key, STALE, None))

    def _done(self, batch: dict, result: MeshResult) -> None:
        batch["waiting"].discard(result.key)
        if result.version == self.world.chunk_version(result.key):
            batch["results"][result.key] = result
        # deliver finished batches in order, so an older mesh never replaces a newer one
        while self._batches and not self._batches[0]["waiting"]:
            done = self._batches.pop(0)
            if done["results"]:
                self.deliver(done["results"])


class PoolExecutor:
    """Runs jobs on a thread pool; `poll()` on the owning thread calls the finished jobs' `done`.

    The headless counterpart of the window's QThreadPool executor (the bench's
    streaming runs use it): results are handed over only when the owner asks,
    as the Qt event loop would between frames.
    """

    def __init__(self, workers: int):
        from concurrent.futures import ThreadPoolExecutor

        self._pool = ThreadPoolExecutor(max_workers=workers)
        self._pending: list = []

    def submit(self, job, done, failed=None) -> None:
        self._pending.append((self._pool.submit(job), done, failed))

    def poll(self) -> int:
        """Deliver every finished result; returns how many."""
        finished, waiting = [], []
        for entry in self._pending:  # one look at each future: one that finishes meanwhile waits for the next poll
            (finished if entry[0].done() else waiting).append(entry)
        self._pending = waiting
        for future, done, failed in finished:
            error = future.exception()
            if error is None:
                done(future.result())
            else:
                report_failure(failed, error)
        return len(finished)

    @property
    def busy(self) -> bool:
        return bool(self._pending)

    def shutdown(self) -> None:
        self._pool.shutdown(wait=True)
