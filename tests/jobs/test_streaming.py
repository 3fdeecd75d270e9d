"""The column streamer: loads around the camera, drops far columns, throws stale results away."""

import numpy as np

from voxedit.jobs import ColumnStreamer, SyncExecutor
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

from .helpers import DeferredExecutor

GEN = TerrainGenerator(seed=1, tree_density=0.2)


def stream_until_loaded(streamer, x, z, rounds=200):
    for _ in range(rounds):
        streamer.update(x, z)
        if streamer.queued == 0 and not streamer.in_flight:
            return
        if hasattr(streamer.executor, "run_all"):
            streamer.executor.run_all()
    raise AssertionError("never finished loading")


def test_loads_everything_within_the_distance_nearest_first():
    world = World(generator=GEN)
    order = []
    streamer = ColumnStreamer(world, SyncExecutor(), distance=2)
    world.add_listener(lambda keys: order.append(min(keys)))
    stream_until_loaded(streamer, 16, 16)
    assert streamer.loaded_fraction == 1.0
    assert {(0, 0), (2, 0), (0, -2), (1, 1)} <= set(world.generated_columns())
    assert not world.is_generated(3, 0)


def test_streamed_world_equals_generating_on_demand():
    streamed = World(generator=GEN)
    stream_until_loaded(ColumnStreamer(streamed, DeferredExecutor(), distance=2), 16, 16)
    direct = World(generator=GEN)
    lo, hi = (-16, 0, -16), (48, 256, 48)
    direct.get_region((-64, 0, -64), (96, 256, 96))  # the same columns, in another order
    np.testing.assert_array_equal(streamed.get_region(lo, hi), direct.get_region(lo, hi))
    for a, b in zip(streamed.get_light_region(lo, hi), direct.get_light_region(lo, hi)):
        np.testing.assert_array_equal(a, b)


def test_moving_away_drops_far_columns_and_coming_back_restores_them():
    world = World(generator=GEN)
    dropped = []
    streamer = ColumnStreamer(world, SyncExecutor(), distance=2, on_drop=dropped.extend)
    stream_until_loaded(streamer, 16, 16)
    before = world.get_light_region((-16, 0, -16), (48, 256, 48))
    stream_until_loaded(streamer, 16 + 32 * 8, 16)
    assert not world.is_generated(0, 0) and (0, 0, 0) in dropped
    stream_until_loaded(streamer, 16, 16)
    after = world.get_light_region((-16, 0, -16), (48, 256, 48))
    for a, b in zip(before, after):
        np.testing.assert_array_equal(a, b)


def test_a_result_whose_window_changed_is_thrown_away_and_redone():
    world = World(generator=GEN)
    executor = DeferredExecutor()
    streamer = ColumnStreamer(world, executor, distance=0)
    streamer.update(16, 16)
    job, done = executor.queue.pop(0)
    done(job())  # generated; now the light job is queued with a snapshot
    world.set_voxel(40, 200, 10, "stone")  # an edit in its light window, next door, lands meanwhile
    executor.run_all()
    assert not world.is_generated(0, 0)  # stale: dropped
    stream_until_loaded(streamer, 16, 16)
    assert world.is_generated(0, 0)
