"""Meshing off the main thread: immutable requests in, packed arrays out, stale results dropped.

On the main thread the scheduler snapshots a chunk with the border it needs
(blocks and light, `World.padded_chunk`) and its version. A worker meshes
and packs the copy; the numba kernel releases the GIL. Back on the main
thread a result is kept only if the chunk's version is still the one it was
made from. The results of one change are delivered together, so a frame
never shows half an edit.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from voxedit.blocks import ALPHA, OPAQUE
from voxedit.kernels.meshing import mesh_padded
from voxedit.meshing import as_quads, method_code
from voxedit.packing import pack_quads
from voxedit.world import CHUNK_SIZE, ChunkKey, World
from voxedit.world.chunk import CHUNKS_HIGH


@dataclass(frozen=True)
class MeshRequest:
    key: ChunkKey
    version: int
    blocks: np.ndarray
    light: np.ndarray
    method: str


@dataclass(frozen=True)
class MeshResult:
    key: ChunkKey
    version: int
    opaque: np.ndarray  # packed quads, uint32 rows
    translucent: np.ndarray
    naive_faces: int
    culled_faces: int


class Executor(Protocol):
    def submit(self, job: Callable[[], MeshResult], done: Callable[[MeshResult], None]) -> None:
        """Run `job` somewhere; call `done(result)` on the main thread."""


class SyncExecutor:
    """Runs each job at once on the calling thread: deterministic, for tests and `voxedit render`."""

    def submit(self, job, done) -> None:
        done(job())


def run_mesh_job(request: MeshRequest) -> MeshResult:
    """Mesh and pack one snapshot; touches nothing shared, so any thread may run it."""
    rows, faces, filled = mesh_padded(
        request.blocks, request.light, CHUNK_SIZE, OPAQUE, method_code(request.method), True
    )
    quads = as_quads(rows)
    see_through = ALPHA[quads["block"]] < 1  # drawn blended, after everything opaque
    return MeshResult(
        request.key,
        request.version,
        pack_quads(quads[~see_through]),
        pack_quads(quads[see_through]),
        6 * int(filled),
        int(faces),
    )


def _mesh_or_drop(request: MeshRequest, current_version: Callable[[ChunkKey], int]) -> MeshResult:
    """`run_mesh_job`, unless the chunk changed again before the job started (its result would be thrown
    away); a failure comes back as a stale result too, so its batch still completes."""
    empty = np.zeros((0, 3), np.uint32)
    if current_version(request.key) != request.version:
        return MeshResult(request.key, -1, empty, empty, 0, 0)
    try:
        return run_mesh_job(request)
    except Exception:
        logging.getLogger(__name__).exception("meshing chunk %s failed", request.key)
        return MeshResult(request.key, -1, empty, empty, 0, 0)


class MeshScheduler:
    """Keeps meshes in step with a world: snapshots changed chunks, runs jobs, delivers fresh results.

    `deliver(results)` receives a dict key -> MeshResult, one call per change
    once all its chunks are meshed (results made stale meanwhile are left out).
    """

    def __init__(self, world: World, executor: Executor, deliver: Callable[[dict], None], method: str = "greedy"):
        self.world = world
        self.executor = executor
        self.deliver = deliver
        self.method = method
        self._batches: list[dict] = []  # each: {"waiting": set of keys, "results": {}}
        world.add_listener(self.request)

    def close(self) -> None:
        self.world.remove_listener(self.request)

    @property
    def pending(self) -> int:
        """Chunks still being meshed."""
        return sum(len(b["waiting"]) for b in self._batches)

    def request(self, keys) -> None:
        """Mesh these chunks again (called by the world after every change)."""
        keys = [k for k in keys if 0 <= k[1] < CHUNKS_HIGH]
        if not keys:
            return
        batch = {"waiting": set(keys), "results": {}}
        self._batches.append(batch)
        for key in keys:
            if self.world.surely_empty(key):  # air in and around it: no faces, no job
                empty = np.zeros((0, 3), np.uint32)
                self._done(batch, MeshResult(key, self.world.chunk_version(key), empty, empty, 0, 0))
                continue
            blocks, light = self.world.padded_chunk(*key)
            request = MeshRequest(key, self.world.chunk_version(key), blocks, light, self.method)
            self.executor.submit(
                lambda r=request: _mesh_or_drop(r, self.world.chunk_version),
                lambda result, b=batch: self._done(b, result),
            )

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

    def submit(self, job, done) -> None:
        self._pending.append((self._pool.submit(job), done))

    def poll(self) -> int:
        """Deliver every finished result; returns how many."""
        finished = [(f, d) for f, d in self._pending if f.done()]
        self._pending = [(f, d) for f, d in self._pending if not f.done()]
        for future, done in finished:
            done(future.result())
        return len(finished)

    @property
    def busy(self) -> bool:
        return bool(self._pending)

    def shutdown(self) -> None:
        self._pool.shutdown(wait=True)
