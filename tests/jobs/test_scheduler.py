"""The mesh scheduler: results arrive together per change, stale ones are dropped, failures don't stall it."""

import logging

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.jobs import MeshScheduler, PoolExecutor, SyncExecutor, mesh_jobs
from voxedit.world import World

from .helpers import DeferredExecutor


def test_a_change_is_delivered_as_one_batch():
    world = World()
    batches = []
    _scheduler = MeshScheduler(world, SyncExecutor(), batches.append)  # held here: a world keeps no subscriber alive
    changed = world.set_voxel(31, 40, 31, "stone")
    assert len(batches) == 1 and set(batches[0]) == changed
    own = batches[0][(0, 1, 0)].mesh
    assert len(own.opaque) == 6 and own.naive_faces == 6 and own.culled_faces == 6


def test_water_goes_to_the_blended_pass():
    world = World()
    batches = []
    _scheduler = MeshScheduler(world, SyncExecutor(), batches.append)  # held here: a world keeps no subscriber alive
    world.set_region((0, 0, 0), np.full((2, 1, 1), block_id("water"), np.uint8))
    mesh = batches[-1][(0, 0, 0)].mesh
    assert len(mesh.opaque) == 0 and len(mesh.translucent) == 6


def test_a_result_for_a_chunk_changed_meanwhile_is_dropped():
    world = World()
    executor = DeferredExecutor()
    batches = []
    scheduler = MeshScheduler(world, executor, batches.append)
    world.set_voxel(5, 5, 5, "stone")
    world.set_voxel(6, 5, 5, "stone")  # the same chunk again before the first job ran
    assert scheduler.pending > 0
    executor.run_all()
    assert scheduler.pending == 0
    assert len(batches) == 1  # the first batch was entirely stale
    result = batches[0][(0, 0, 0)]
    assert result.version == world.chunk_version((0, 0, 0))
    assert result.mesh.culled_faces == 10 and len(result.mesh.opaque) == 6  # both stones: the newest state


def test_closed_scheduler_ignores_changes():
    world = World()
    batches = []
    scheduler = MeshScheduler(world, SyncExecutor(), batches.append)
    scheduler.close()
    world.set_voxel(0, 0, 0, "stone")
    assert batches == []


def test_a_big_change_keeps_only_a_few_snapshots_in_flight_and_arrives_whole(monkeypatch):
    world = World()
    keys = [(cx, 1, cz) for cx in range(6) for cz in range(5)]
    for cx, _, cz in keys:
        world.set_voxel(32 * cx + 3, 40, 32 * cz + 3, "stone")
    executor = DeferredExecutor()
    batches = []
    scheduler = MeshScheduler(world, executor, batches.append, in_flight=4)
    snapshots = []
    padded_chunk = world.padded_chunk
    monkeypatch.setattr(world, "padded_chunk", lambda *key: snapshots.append(key) or padded_chunk(*key))
    scheduler.request(keys)
    assert len(executor.queue) == 4 and len(snapshots) == 4  # the rest waits as keys, not as snapshots
    assert scheduler.pending == len(keys)
    world.set_voxel(32 * 5 + 3, 41, 32 * 4 + 3, "dirt")  # a later change of a chunk still waiting
    executor.run_next()
    assert len(executor.queue) == 4 and len(snapshots) == 5  # one back, the next one out
    executor.run_all()
    assert scheduler.pending == 0 and len(snapshots) == len(keys) + 1  # and the dirt's chunk again
    assert set(batches[0]) == set(keys)  # the big change, whole and first
    assert batches[0][(5, 1, 4)].mesh.culled_faces == 10  # snapshot when sent out: the dirt is in it too


def test_a_closed_scheduler_delivers_nothing_more():
    world = World()
    world.set_voxel(3, 40, 3, "stone")
    world.set_voxel(35, 40, 3, "stone")
    executor = DeferredExecutor()
    batches = []
    scheduler = MeshScheduler(world, executor, batches.append, in_flight=1)
    scheduler.request([(0, 1, 0), (1, 1, 0)])
    assert len(executor.queue) == 1
    scheduler.close()  # the world is replaced while its chunks are meshed
    executor.run_all()
    assert batches == []


def test_an_air_chunk_gets_an_empty_mesh_without_a_job():
    world = World()
    executor = DeferredExecutor()
    batches = []
    _scheduler = MeshScheduler(world, executor, batches.append)  # held here: a world keeps no subscriber alive
    world.set_voxel(31, 5, 5, "stone")  # chunk (0, 0, 0); its neighbour (1, 0, 0) stays air
    assert len(executor.queue) == 1  # one job: the stone's chunk; every other key is air
    executor.run_all()
    assert len(batches[0][(1, 0, 0)].mesh.opaque) == 0 and len(batches[0][(0, 0, 0)].mesh.opaque) == 6


def failing_mesher(monkeypatch, key, failures: int):
    """Make the next `failures` mesh jobs of chunk `key` raise."""
    real = mesh_jobs.run_mesh_job
    left = [failures]

    def flaky(request):
        if request.key == key and left[0] > 0:
            left[0] -= 1
            raise RuntimeError("the mesher broke")
        return real(request)

    monkeypatch.setattr(mesh_jobs, "run_mesh_job", flaky)


def test_a_failed_job_is_retried_once(monkeypatch):
    world = World()
    world.set_voxel(5, 5, 5, "stone")
    batches = []
    scheduler = MeshScheduler(world, SyncExecutor(), batches.append)
    scheduler.request([(0, 0, 0)])
    failing_mesher(monkeypatch, (0, 0, 0), failures=1)
    world.set_voxel(6, 5, 5, "stone")
    assert len(batches[-1][(0, 0, 0)].mesh.opaque) == 6  # the second try gave the new mesh


def test_a_job_failing_twice_keeps_the_old_mesh_and_later_batches_arrive(monkeypatch, caplog):
    world = World()
    executor = DeferredExecutor()
    shown = {}  # what a renderer would show: the latest mesh delivered per chunk
    scheduler = MeshScheduler(world, executor, lambda batch: shown.update(batch))
    world.set_voxel(5, 5, 5, "stone")
    executor.run_all()
    failing_mesher(monkeypatch, (0, 0, 0), failures=2)
    with caplog.at_level(logging.ERROR, logger="voxedit.jobs"):
        world.set_voxel(6, 5, 5, "stone")  # both tries of this batch's one job fail
        world.set_voxel(200, 5, 5, "stone")  # a later change, far away
        executor.run_all()
    assert scheduler.pending == 0
    assert len(shown[(6, 0, 0)].mesh.opaque) == 6  # the later batch arrived
    assert shown[(0, 0, 0)].mesh.culled_faces == 6  # the failed chunk keeps its one-stone mesh
    errors = [r for r in caplog.records if r.levelno == logging.ERROR]
    assert len(errors) == 1 and "the mesher broke" in str(errors[0].exc_info[1])


class _Future:
    """A future that finishes between two looks at it: first not done, then done."""

    def __init__(self):
        self.looks = 0

    def done(self):
        self.looks += 1
        return self.looks > 1

    def exception(self):
        return None

    def result(self):
        return "meshed"


def test_pool_poll_delivers_a_job_that_finishes_while_it_looks():
    executor = PoolExecutor(1)
    delivered = []
    future = _Future()
    executor._pending.append((future, delivered.append, None))
    executor.poll()  # not done at its one look: waits for the next poll
    assert executor.busy
    executor.poll()
    assert delivered == ["meshed"] and not executor.busy
    executor.shutdown()


@pytest.mark.parametrize("executor_kind", ["sync", "pool"])
def test_executors_report_a_failed_job_to_its_owner(executor_kind):
    executor = SyncExecutor() if executor_kind == "sync" else PoolExecutor(1)
    done, failed = [], []
    executor.submit(lambda: 1 / 0, done.append, failed.append)
    if executor_kind == "pool":
        executor.shutdown()
        executor.poll()
    assert done == [] and isinstance(failed[0], ZeroDivisionError)
