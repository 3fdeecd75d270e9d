"""The GPU mesher's queue in the core: its order, its staleness rule and its share of a frame, with no GPU."""

from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.jobs import GpuMeshQueue, MeshRequest, gpu_queue
from voxedit.jobs.gpu_queue import MESH_BUDGET_MS
from voxedit.meshing import ChunkMesher
from voxedit.world import World

KEYS = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)]


class Recorder:
    """A renderer's mesher that only notes what it was asked to mesh, each chunk taking `ms` of `clock`."""

    def __init__(self, clock: list | None = None, ms: float = 0.0):
        self.meshed = []
        self.clock, self.ms = clock, ms

    def mesh_chunk(self, key, snapshot, tables) -> None:
        self.meshed.append((key, snapshot.blocks[1:33, 1:33, 1:33].max()))
        if self.clock is not None:
            self.clock[0] += self.ms / 1000


@pytest.fixture
def world():
    world = World()
    for cx, _, _ in KEYS:
        world.set_region((cx * 32, 0, 0), np.full((32, 4, 32), block_id("stone"), np.uint8))
    return world


def request(world, key):
    return MeshRequest(key, world.chunk_version(key), *world.padded_chunk(*key), "culled", world.palette.tables)


def queue_of(world, *meshers) -> GpuMeshQueue:
    queue = GpuMeshQueue(world.chunk_version)
    queue.meshers.extend(meshers)
    return queue


def test_the_recorder_is_a_mesher_as_the_renderers_are():
    assert isinstance(Recorder(), ChunkMesher)


def test_chunks_are_meshed_oldest_first_by_every_mesher_and_a_newer_request_keeps_the_older_ones_place(world):
    first, second = Recorder(), Recorder()
    queue = queue_of(world, first, second)
    queue.schedule([request(world, key) for key in KEYS])
    world.set_voxel(40, 10, 5, "brick")  # chunk (1, 0, 0) changes: its newer snapshot replaces the waiting one
    queue.schedule([request(world, (1, 0, 0))])
    assert queue.pending == len(KEYS) and queue.run() == 0
    assert [key for key, _ in first.meshed] == KEYS and first.meshed == second.meshed
    assert dict(first.meshed)[(1, 0, 0)] == block_id("brick")


def test_stale_work_is_skipped_and_dropped_work_never_runs(world):
    mesher = Recorder()
    queue = queue_of(world, mesher)
    stale = replace(request(world, (0, 0, 0)), version=world.chunk_version((0, 0, 0)) - 1)
    queue.schedule([stale] + [request(world, key) for key in KEYS[1:]])
    queue.discard([(2, 0, 0)])  # its mesh came another way, or it was streamed out
    assert queue.run() == 0 and [key for key, _ in mesher.meshed] == [(1, 0, 0), (3, 0, 0)]
    queue.schedule([request(world, key) for key in KEYS])
    queue.clear()  # another world
    assert queue.pending == 0 and queue.run() == 0 and len(mesher.meshed) == 2


def test_a_slice_meshes_until_its_budget_is_spent_and_one_chunk_at_least(world, monkeypatch):
    now = [0.0]
    monkeypatch.setattr(gpu_queue, "clock", lambda: now[0])
    queue = queue_of(world, Recorder(now, ms=4.0))
    queue.schedule([request(world, key) for key in KEYS])
    assert queue.run(budget_ms=0.0) == 3  # one chunk however small the budget
    assert queue.run(budget_ms=6.0) == 1  # the second chunk spends it
    assert queue.run(budget_ms=None) == 0


def test_a_frames_share_is_8_ms_or_half_a_slow_frame():
    assert GpuMeshQueue.frame_budget_ms(0.0) == MESH_BUDGET_MS == 8.0
    assert GpuMeshQueue.frame_budget_ms(10.0) == 8.0
    assert GpuMeshQueue.frame_budget_ms(300.0) == 150.0
