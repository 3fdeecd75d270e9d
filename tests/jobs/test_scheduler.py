"""The mesh scheduler: results arrive together per change, stale ones are dropped."""

import numpy as np

from voxedit.blocks import block_id
from voxedit.jobs import MeshScheduler, SyncExecutor
from voxedit.world import World

from .helpers import DeferredExecutor


def test_a_change_is_delivered_as_one_batch():
    world = World()
    batches = []
    MeshScheduler(world, SyncExecutor(), batches.append)
    changed = world.set_voxel(31, 40, 31, "stone")
    assert len(batches) == 1 and set(batches[0]) == changed
    own = batches[0][(0, 1, 0)]
    assert len(own.opaque) == 6 and own.naive_faces == 6 and own.culled_faces == 6


def test_water_goes_to_the_blended_pass():
    world = World()
    batches = []
    MeshScheduler(world, SyncExecutor(), batches.append)
    world.set_region((0, 0, 0), np.full((2, 1, 1), block_id("water"), np.uint8))
    mesh = batches[-1][(0, 0, 0)]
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
    mesh = batches[0][(0, 0, 0)]
    assert mesh.version == world.chunk_version((0, 0, 0))
    assert mesh.culled_faces == 10 and len(mesh.opaque) == 6  # both stones: the newest state


def test_closed_scheduler_ignores_changes():
    world = World()
    batches = []
    scheduler = MeshScheduler(world, SyncExecutor(), batches.append)
    scheduler.close()
    world.set_voxel(0, 0, 0, "stone")
    assert batches == []


def test_an_air_chunk_gets_an_empty_mesh_without_a_job():
    world = World()
    executor = DeferredExecutor()
    batches = []
    MeshScheduler(world, executor, batches.append)
    world.set_voxel(31, 5, 5, "stone")  # chunk (0, 0, 0); its neighbour (1, 0, 0) stays air
    jobs = {job.__defaults__[0].key for job, _ in executor.queue}
    assert (0, 0, 0) in jobs and (1, 0, 0) not in jobs
    executor.run_all()
    assert len(batches[0][(1, 0, 0)].opaque) == 0 and len(batches[0][(0, 0, 0)].opaque) == 6
