"""Streaming in the real window: columns load on the pool around the camera and drop as it leaves."""

from dataclasses import replace

from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.world import World


def test_window_streams_terrain_around_the_camera(qtbot, make_window):
    generator = TerrainGenerator(seed=3, tree_density=0.2)
    window = make_window(World(generator=generator), spawn_camera(generator))
    session = window.session
    session.view.render_distance = 2
    streamer = session.feed.streamer
    qtbot.waitUntil(lambda: streamer.loaded_fraction == 1.0 and not streamer.in_flight, timeout=60_000)
    qtbot.waitUntil(lambda: session.feed.meshes_pending == 0, timeout=30_000)
    window.viewport.canvas.force_draw()
    assert window.viewport.last_stats.triangles > 0
    qtbot.waitUntil(lambda: not window.stream_status.progress.isVisible(), timeout=5_000)  # the first area is in
    start = {c for c in session.world.columns.generated()}
    camera = session.view.camera
    session.view.camera = replace(camera, x=camera.x + 32 * 12)  # fly far east
    moved = streamer.centre[0] + 12
    qtbot.waitUntil(
        lambda: streamer.centre[0] == moved and streamer.loaded_fraction == 1.0 and not streamer.in_flight,
        timeout=60_000,
    )
    now = set(session.world.columns.generated())
    assert now - start and not (start & now)  # new land came in, the old columns were dropped
    assert not session.modified
