"""The streaming rows: new land generated as the camera flies, and a big stored world read as it comes near.

Work runs on a `PoolExecutor` of real threads here, as in the window, and
frames are drawn off-screen between polls: the figures include the GIL and
the frame that waits on it. The renderer is imported late (see `render`).
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from voxedit.bench.common import Row, stored_world_file, target_row
from voxedit.demo import START_CAMERA
from voxedit.world import World


def streaming_rows(distance: int, fly_seconds: float) -> list[Row]:
    """Terrain streaming: chunks per second generated + lit + meshed (1 and 2 workers), time to the
    first area, and frame times while flying across new land (frames drawn off-screen on the CPU adapter)."""
    from voxedit.terrain import TerrainGenerator, spawn_camera

    generator = TerrainGenerator(seed=1)
    rows = []
    for workers in (1, 2):
        chunks, seconds = _first_area(generator, distance, workers)
        rows.append(
            Row(
                f"stream: chunks generated + lit + meshed, {workers} worker(s)",
                chunks / seconds,
                "chunks/s",
                ">= 400" if workers == 2 else "",
                chunks / seconds >= 400 if workers == 2 else None,
            )
        )
        if workers == 2:
            rows.append(target_row(f"stream: first area (distance {distance}) complete", seconds, "s", 5))
    rows += _flying_rows(generator, spawn_camera(generator), distance, fly_seconds)
    return rows


def _first_area(generator, distance: int, workers: int) -> tuple[int, float]:
    """Chunks streamed in, and the seconds it took, until every column within `distance` is generated, lit
    and meshed on `workers` threads (the meshes are thrown away: only the work counts)."""
    from voxedit.jobs import ColumnStreamer, MeshScheduler, PoolExecutor

    world, executor = World(generator=generator), PoolExecutor(workers)
    _scheduler = MeshScheduler(world, executor, lambda _batch: None)  # held: a world keeps no subscriber alive
    streamer = ColumnStreamer(world, executor, distance, max_jobs=2 * workers)
    start = time.perf_counter()
    while streamer.loaded_fraction < 1 or executor.busy:
        streamer.update(16, 16)
        if not executor.poll():
            time.sleep(0.001)
    seconds = time.perf_counter() - start
    executor.shutdown()
    return len(world.columns.generated()) * 8, seconds


def _flying_rows(generator, camera, distance: int, fly_seconds: float) -> list[Row]:
    """Fly at 40 blocks/s over new land for a while, drawing frames off-screen, and time each frame."""
    from voxedit.jobs import ColumnStreamer, MeshScheduler, PoolExecutor
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings

    world = World(generator=generator)
    executor = PoolExecutor(2)
    offscreen = OffscreenRenderer()
    upload = offscreen.renderer.upload
    _scheduler = MeshScheduler(world, executor, lambda results: [upload(key, r.mesh) for key, r in results.items()])
    streamer = ColumnStreamer(world, executor, distance, max_jobs=4, on_drop=offscreen.renderer.remove)
    settings = RenderSettings(fog_chunks=distance)
    frames, last = [], time.perf_counter()
    start = last
    while time.perf_counter() - start < fly_seconds:
        now = time.perf_counter()
        camera.x += 40.0 * (now - last)
        last = now
        streamer.update(camera.x, camera.z, (1.0, 0.0))
        executor.poll()
        begin = time.perf_counter()
        offscreen.frame_ms(camera, (640, 360), settings, 1)
        frames.append((time.perf_counter() - begin) * 1000)
    executor.shutdown()
    frames = frames[len(frames) // 10 :]  # skip the first fill
    median, worst = statistics.median(frames), max(frames)
    return [
        Row(f"fly at 40 blocks/s over new land, 640x360: median frame ({len(frames)} frames)", median, "ms"),
        Row("  longest frame while streaming", worst, "ms", f"<= {2 * median:.0f}", worst <= 2 * median),
    ]


def stored_render_rows(stored: int, fly_seconds: float) -> list[Row]:
    """A lazily opened `stored`-chunk world in a session: the first frame with every stored chunk within
    distance 8 drawn, and frame times while flying over it."""
    path = stored_world_file(stored, 8)
    first = target_row(
        f"first frame of the {stored:,}-chunk world, every stored chunk within 8 drawn", _first_frame_s(path), "s", 3
    )
    return [first, *_fly_stored_rows(path, fly_seconds)]


def _first_frame_s(path: Path, distance: int = 8) -> float:
    """Seconds from opening the file to a drawn 1280x720 frame with every stored chunk within `distance`
    of the camera meshed and uploaded (meshing on two workers; the renderer made and warmed up first, as
    the window's is before a file is opened)."""
    from voxedit.jobs import PoolExecutor
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    offscreen.render(START_CAMERA, (1280, 720))
    executor = PoolExecutor(2)
    start = time.perf_counter()
    session = EditorSession.open(path, executor=executor)
    session.view.render_distance = distance
    session.feed.attach(offscreen.renderer)
    _wait_for_meshes(session, executor)
    offscreen.render(session.view.camera, (1280, 720), session.view.render)
    seconds = time.perf_counter() - start
    assert session.feed.stored_streamer.queued == 0
    session.close()
    executor.shutdown()
    return seconds


def _wait_for_meshes(session, executor) -> None:
    """Poll `executor` until `session` has no mesh left to wait for, napping while nothing came back."""
    while session.feed.meshes_pending:
        if not executor.poll():
            time.sleep(0.0005)


def _fly_stored_rows(path: Path, fly_seconds: float) -> list[Row]:
    """Fly at 40 blocks/s over a lazily opened world, 640x360 frames off-screen, the stored chunks ahead
    read and meshed as they come near (two workers) and the ones behind dropped."""
    from voxedit.jobs import PoolExecutor
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    executor = PoolExecutor(2)
    session = EditorSession.open(path, executor=executor)
    session.feed.attach(offscreen.renderer)
    _wait_for_meshes(session, executor)
    camera = session.view.camera
    frames, last = [], time.perf_counter()
    start, updated = last, 0.0
    while time.perf_counter() - start < fly_seconds:
        now = time.perf_counter()
        camera = replace(camera, x=camera.x + 40.0 * (now - last))
        last = now
        session.view.camera = camera
        if now - updated > 0.1:  # as the window's timer does
            session.feed.update()
            updated = now
        executor.poll()
        frames += offscreen.frame_ms(camera, (640, 360), session.view.render, 1)
    session.close()
    executor.shutdown()
    frames = frames[len(frames) // 10 :]
    median, p99 = statistics.median(frames), float(np.percentile(frames, 99))
    return [
        Row(f"fly over it at 40 blocks/s, 640x360: median frame ({len(frames)} frames)", median, "ms"),
        Row("  99th-percentile frame", p99, "ms", f"<= {2 * median:.0f}", p99 <= 2 * median),
    ]
