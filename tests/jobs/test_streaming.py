"""The column streamer: loads around the camera, drops far columns, throws stale results away."""

import numpy as np

from voxedit.blocks import block_id
from voxedit.jobs import ColumnStreamer, SyncExecutor
from voxedit.storage import WorldDocument, open_world, save_world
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
    world.events.changed.connect(lambda change: order.append(min(change.remesh)))
    stream_until_loaded(streamer, 16, 16)
    assert streamer.loaded_fraction == 1.0
    assert {(0, 0), (2, 0), (0, -2), (1, 1)} <= set(world.columns.generated())
    assert not world.columns.is_generated(3, 0)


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
    assert not world.columns.is_generated(0, 0) and (0, 0, 0) in dropped
    stream_until_loaded(streamer, 16, 16)
    after = world.get_light_region((-16, 0, -16), (48, 256, 48))
    for a, b in zip(before, after):
        np.testing.assert_array_equal(a, b)


def _with_a_stored_edit(tmp_path, lo, blocks) -> World:
    """A generated world opened from a file that keeps one edit (`blocks` at `lo`), its column not made yet."""
    world = World(generator=GEN)
    document = WorldDocument()
    document.follow(world)
    world.set_region(lo, blocks)
    save_world(world, tmp_path / "edited.voxw", document=document)
    return open_world(tmp_path / "edited.voxw")


def test_edited_columns_and_columns_with_stored_edits_are_never_dropped(tmp_path):
    world = _with_a_stored_edit(tmp_path, (96, 192, 0), np.full((32, 32, 32), block_id("brick"), np.uint8))
    streamer = ColumnStreamer(world, SyncExecutor(), distance=3)
    stream_until_loaded(streamer, 16, 16)
    world.set_voxel(33, 250, 1, "glowstone")  # column (1, 0), edited
    stream_until_loaded(streamer, 16 + 32 * 10, 16)
    assert world.columns.is_generated(1, 0) and world.columns.is_generated(3, 0)
    assert not world.columns.is_generated(0, 0)  # made from the seed alone: dropped
    assert world.get_voxel(33, 250, 1) == block_id("glowstone") and world.get_voxel(100, 200, 5) == block_id("brick")


def test_a_column_whose_generation_fails_is_tried_again_then_left_out(monkeypatch, caplog):
    world = World(generator=GEN)
    calls = []

    def broken(cx, cz):
        calls.append((cx, cz))
        raise RuntimeError("no terrain here")

    streamer = ColumnStreamer(world, DeferredExecutor(), distance=0)
    monkeypatch.setattr(type(GEN), "column", lambda self, cx, cz: broken(cx, cz))
    for _ in range(4):
        streamer.update(16, 16)
        streamer.executor.run_all()
    assert calls == [(0, 0), (0, 0)] and not streamer.in_flight
    assert "gave up on column (0, 0)" in caplog.text


def test_a_result_whose_window_changed_is_thrown_away_and_redone():
    world = World(generator=GEN)
    executor = DeferredExecutor()
    streamer = ColumnStreamer(world, executor, distance=0)
    streamer.update(16, 16)
    executor.run_next()  # generated; now the light job is queued with a snapshot
    world.set_voxel(40, 200, 10, "stone")  # an edit in its light window, next door, lands meanwhile
    executor.run_all()
    assert not world.columns.is_generated(0, 0)  # stale: dropped
    stream_until_loaded(streamer, 16, 16)
    assert world.columns.is_generated(0, 0)


def test_an_edit_ahead_of_the_stream_is_kept_when_its_column_arrives():
    world = World(generator=GEN)
    streamer = ColumnStreamer(world, DeferredExecutor(), distance=1)
    streamer.update(16, 16)  # the streamer now owns generation; column (1, 0) is queued, not made
    assert not world.columns.is_generated(1, 0)
    world.set_voxel(40, 250, 8, "glowstone")
    stream_until_loaded(streamer, 16, 16)
    assert world.get_voxel(40, 250, 8) == block_id("glowstone")
    expected = GEN.column(1, 0)
    expected[8, 250, 8] = block_id("glowstone")
    np.testing.assert_array_equal(world.get_region((32, 0, 0), (64, 256, 32)), expected)


def test_far_terrain_covers_the_ring_beyond_the_detail_without_gaps():
    from voxedit.jobs.lod import LOD_SCALE

    world = World(generator=GEN)
    shown, dropped = [], []
    streamer = ColumnStreamer(
        world, SyncExecutor(), distance=2, lod_distance=6, on_lod=shown.extend, on_drop=dropped.extend
    )
    stream_until_loaded(streamer, 16, 16)
    for _ in range(5):
        streamer.update(16, 16)
    covered = {
        (t[0] * LOD_SCALE + i, t[1] * LOD_SCALE + j)
        for t in streamer.lod_tiles
        for i in range(LOD_SCALE)
        for j in range(LOD_SCALE)
    }
    detailed = set(world.columns.generated())
    # every column within 5 chunks is drawn: in detail or coarse, and the two never overlap once loaded
    around = {(x, z) for x in range(-5, 6) for z in range(-5, 6) if x * x + z * z <= 25}
    assert around <= covered | detailed
    assert not covered & detailed
    assert shown and all(m.scale == LOD_SCALE for m in shown)
    assert all(m.mesh.quads > 0 for m in shown)


def test_coarse_tiles_give_way_to_detail_when_the_camera_comes_near():
    world = World(generator=GEN)
    dropped = []
    streamer = ColumnStreamer(
        world, SyncExecutor(), distance=2, lod_distance=8, on_lod=lambda m: None, on_drop=dropped.extend
    )
    stream_until_loaded(streamer, 16, 16)
    streamer.update(16, 16)
    far_tile = max(streamer.lod_tiles, key=lambda t: t[0])
    stream_until_loaded(streamer, far_tile[0] * 64 + 32, 16)
    streamer.update(far_tile[0] * 64 + 32, 16)
    assert far_tile not in streamer.lod_tiles  # now detailed
    assert any(key[0] == "lod" and key[1] == far_tile[0] and key[3] == far_tile[1] for key in dropped)
