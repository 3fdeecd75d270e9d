"""`voxedit bench`: medians of the core's hot paths after JIT warm-up, beside their targets.

Run as `voxedit bench` or `python -m voxedit.bench`; `--quick` takes fewer
repetitions (for smoke tests), `--json` prints the rows as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.demo import START_CAMERA, hills_column, hills_world
from voxedit.kernels.meshing import pad_box
from voxedit.meshing import mesh_snapshot, mesh_voxels
from voxedit.world import CHUNK_SIZE, World


@dataclass
class Row:
    name: str
    value: float | None
    unit: str
    target: str = ""
    met: bool | None = None


def median_us(fn: Callable[[], object], repeat: int, warmup: int = 3) -> float:
    """Median wall time of `fn` in microseconds, after `warmup` untimed calls."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


def _row(name, value, unit, target=None, higher_is_better=False) -> Row:
    if target is None:
        return Row(name, value, unit)
    if isinstance(target, str):  # a target worked out in the run, already judged by the caller
        return Row(name, value, unit, target, higher_is_better)
    met = value >= target if higher_is_better else value <= target
    return Row(name, value, unit, f"{'>=' if higher_is_better else '<='} {target:g}", met)


def core_rows(repeat: int) -> list[Row]:
    world = hills_world()
    terrain_chunk = world.get_region((0, 32, 0), (32, 64, 32))
    random_chunk = (np.random.default_rng(0).random((32, 32, 32)) < 0.5).astype(np.uint8) * block_id("stone")
    samples = {
        "terrain": terrain_chunk,
        "50% random": random_chunk,
        "empty": np.zeros((32, 32, 32), np.uint8),
        "full": np.full((32, 32, 32), block_id("stone"), np.uint8),
    }
    rows = []
    for label, voxels in samples.items():
        target = 80 if label == "terrain" else None
        us = median_us(lambda v=voxels: mesh_voxels(v), repeat)
        rows.append(_row(f"mesh_voxels greedy+AO, {label} chunk", us, "us", target))
        rows.append(Row(f"  quads, {label} chunk", len(mesh_voxels(voxels)), "quads"))
    for label, key in (("terrain", (0, 1, 0)), ("empty", (0, 5, 0)), ("full", (0, 0, 0))):
        us = median_us(lambda k=key: world.mesh_chunk(*k), repeat)
        rows.append(_row(f"mesh_chunk greedy+AO+light, {label} chunk", us, "us", 150 if label == "terrain" else None))
    world_random = World()
    world_random.set_region((0, 0, 0), random_chunk)
    us = median_us(lambda: world_random.mesh_chunk(0, 0, 0), max(5, repeat // 4))
    rows.append(Row("mesh_chunk greedy+AO+light, 50% random chunk", us, "us"))
    counts = {m: len(mesh_voxels(terrain_chunk, m)) for m in ("naive", "culled", "greedy")}
    for method, n in counts.items():
        rows.append(Row(f"terrain quads, {method}", n, "quads"))
    rows.append(Row("  greedy saves vs culled", 100 * (1 - counts["greedy"] / counts["culled"]), "%"))
    rows.append(Row("  greedy saves vs naive", 100 * (1 - counts["greedy"] / counts["naive"]), "%"))
    rows += _generated_rows(repeat)
    rows += _light_rows(world, repeat)
    rows += _memory_rows(world)
    return rows


def _generated_rows(repeat: int) -> list[Row]:
    """The terrain generator's cost, and meshing one of its land chunks (trees included), for comparison."""
    from voxedit.terrain import TerrainGenerator

    generator = TerrainGenerator(seed=1)
    column = generator.column(-4, -4)  # land at 70..82 with trees
    chunk = np.ascontiguousarray(column[:, 64:96, :])
    return [
        Row(
            "terrain generator: one chunk column (blocks only)",
            median_us(lambda: generator.column(-4, -4), max(5, repeat // 10)) / 1000,
            "ms",
        ),
        Row("mesh_voxels greedy+AO, generated land chunk", median_us(lambda: mesh_voxels(chunk), repeat), "us"),
        Row("  quads, generated land chunk", len(mesh_voxels(chunk)), "quads"),
    ]


def _light_rows(world: World, repeat: int) -> list[Row]:
    column_x = iter(range(10, 10_000))

    def new_column():
        cx = next(column_x)
        world.set_region((cx * CHUNK_SIZE, 0, 0), hills_column(cx * CHUNK_SIZE, 0))

    def streamed_column():
        cx = next(column_x)
        world.install_column(cx, 0, hills_column(cx * CHUNK_SIZE, 0))

    runs = max(5, repeat // 10)
    rows = [
        Row("sunlight+blocklight for a new chunk column (as an edit)", median_us(new_column, runs) / 1000, "ms"),
        Row("  the same, as streaming installs a column", median_us(streamed_column, runs) / 1000, "ms"),
    ]
    spot = (16, 60, 16)
    place = median_us(lambda: (world.set_voxel(*spot, "torch"), world.set_voxel(*spot, "air")), repeat)
    place_only = median_us(lambda: world.set_voxel(*spot, "torch"), 1, warmup=0)
    world.set_voxel(*spot, "air")
    rows.append(_row("place + remove a torch, relight included", place, "us"))
    rows.append(_row("  one torch edit (half of that)", place / 2, "us", 1000))
    rows.append(Row("  first torch edit after warm-up", place_only, "us"))
    stone = block_id("stone")
    positions = [(x, 120, z) for x in range(8) for z in range(8)]

    def many_edits():
        for p in positions:
            world.set_voxel(*p, stone)
        for p in positions:
            world.set_voxel(*p, 0)

    per_edit = median_us(many_edits, max(3, repeat // 20)) / (2 * len(positions))
    rows.append(Row("set_voxel rate (open air, relight included)", 1e6 / per_edit, "edits/s"))
    return rows


def _memory_rows(world: World) -> list[Row]:
    uniform = world.chunk((0, 5, 0))
    mixed = world.chunk((0, 1, 0))
    return [
        Row("bytes per uniform chunk (cell data)", uniform.nbytes, "B"),
        Row("bytes per mixed chunk (blocks + light)", mixed.nbytes, "B"),
    ]


def storage_rows(stored: int, edited: int) -> list[Row]:
    """Saving one changed chunk among many stored ones; saving and opening many edited chunks."""
    import tempfile
    from pathlib import Path

    from voxedit.storage import WorldDocument, open_world, save_world

    folder = Path(tempfile.mkdtemp(prefix="voxedit-bench-"))
    big = _filled_world(stored)
    document = WorldDocument()
    document.follow(big)
    save_world(big, folder / "big.voxw", document=document)
    big.set_voxel(5, 5, 5, "glowstone")
    one_chunk = (
        median_us(
            lambda: (
                big.set_voxel(5, 5, 5, "air" if big.get_voxel(5, 5, 5) else "glowstone"),
                save_world(big, folder / "big.voxw", document=document),
            ),
            5,
            warmup=1,
        )
        / 1000
    )
    rows = [Row(f"save one changed chunk in a world of {stored:,} stored chunks", one_chunk, "ms")]
    world = _filled_world(edited)
    path = folder / "edited.voxw"
    save_ms = median_us(lambda: save_world(world, path, as_copy=True), 3, warmup=1) / 1000
    open_ms = median_us(lambda: open_world(path), 3, warmup=1) / 1000
    raw = edited * 2 * CHUNK_SIZE**3
    rows += [
        Row(f"save {edited:,} edited chunks (new file)", save_ms, "ms"),
        Row(f"open {edited:,} edited chunks", open_ms, "ms"),
        Row(
            f"  file size, {edited:,} chunks (raw blocks + light {raw / 2**20:.0f} MiB)",
            path.stat().st_size / 2**20,
            "MiB",
        ),
    ]
    for file in folder.iterdir():
        file.unlink()
    folder.rmdir()
    return rows


def _filled_world(chunks: int) -> World:
    """A world of `chunks` stored chunks of hills, put in place without relighting (the bench's set-up)."""
    world = World()
    side = int(np.ceil(np.sqrt(chunks / 2)))
    count = 0
    for cx in range(side):
        for cz in range(side):
            column = hills_column(cx * CHUNK_SIZE, cz * CHUNK_SIZE)
            for cy in (0, 1):
                if count == chunks:
                    return world
                world.load_chunk((cx, cy, cz), column[:, cy * 32 : cy * 32 + 32], np.full((32, 32, 32), 0xF0, np.uint8))
                count += 1
    return world


#: bump when the layout of the stored-chunk worlds changes: the cached files are then made again
STORED_LAYOUT = 1


def stored_world_file(chunks: int, surface_every: int, folder: Path | None = None) -> Path:
    """A world file of `chunks` stored chunks, made in a few seconds and cached in the temp folder.

    The world is a plain (not generated) land of chunk columns 1 to 3 chunks
    high, of uniform stone, dirt or sand (one byte a layer, as most stored
    chunks are), one column in `surface_every` topped by one of nine hill
    chunks (compressed blocks and light, cut from the demo's lit hills). Rows
    are written directly: the few payloads are compressed once and each row
    only gets its own checksums. The camera looks over the middle.
    """
    import sqlite3
    import zlib

    import zstandard

    from voxedit.storage import WorldDocument, save_world
    from voxedit.storage.chunk_codec import sealed_layer

    folder = folder or Path(tempfile.gettempdir()) / "voxedit-bench"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"stored-{chunks}-{surface_every}-v{STORED_LAYOUT}.voxw"
    if path.exists():
        return path
    hills = hills_world(radius=1)
    compressor = zstandard.ZstdCompressor(level=3)
    surfaces = [
        tuple(
            compressor.compress(np.ascontiguousarray(getattr(hills.chunk((cx, 1, cz)), n).view()).tobytes())
            for n in ("blocks", "light")
        )
        for cx in (-1, 0, 1)
        for cz in (-1, 0, 1)
    ]
    grounds = [bytes([block_id(name)]) for name in ("stone", "dirt", "sand")]
    per_column = 2 + 1 / surface_every
    side = int(np.ceil(np.sqrt(chunks / per_column)))

    def rows():
        made = 0
        for cx in range(side):
            for cz in range(side):
                high = 1 + (zlib.crc32(b"%d %d" % (cx // 3, cz // 3)) % 3)
                column = [(grounds[(cx // 5 + cz // 7) % 3], b"\x00")] * high
                if (cx * 7 + cz * 3) % surface_every == 0:
                    column.append(surfaces[(cx + 3 * cz) % len(surfaces)])
                for cy, (blocks, light) in enumerate(column):
                    if made == chunks:
                        return
                    key = (cx, cy, cz)
                    yield (*key, sealed_layer(key, "blocks", blocks), sealed_layer(key, "light", light))
                    made += 1

    centre = side * CHUNK_SIZE / 2
    camera = {"x": centre, "y": 140.0, "z": centre, "yaw": 90.0, "pitch": -30.0}
    part = path.with_name(path.name + ".part")
    part.unlink(missing_ok=True)
    save_world(World(), part, document=WorldDocument(metadata={"camera": camera}))
    connection = sqlite3.connect(part)
    connection.execute("PRAGMA journal_mode = OFF")
    connection.execute("PRAGMA synchronous = OFF")
    connection.executemany("INSERT INTO chunks (cx, cy, cz, blocks, light) VALUES (?, ?, ?, ?, ?)", rows())
    connection.commit()
    connection.close()
    part.rename(path)
    return path


def lazy_open_rows(stored: int, big: int) -> list[Row]:
    """Opening world files lazily: open time of a `stored`-chunk world and of a `big` one, and the peak
    memory of the first open in a fresh process."""
    from voxedit.storage import open_world

    path = stored_world_file(stored, 8)
    big_path = stored_world_file(big, 64)
    rows = []
    for chunks, file, target in ((stored, path, 1), (big, big_path, 2)):
        seconds = median_us(lambda f=file: open_world(f).source.close(), 3, warmup=1) / 1e6
        size = file.stat().st_size / 2**20
        rows.append(_row(f"open_world, {chunks:,} stored chunks ({size:.1f} MB file)", seconds, "s", target))
    peak = _open_peak_mib(path)
    rows.append(_row(f"  peak memory of that open ({stored:,}), above the process after imports", peak, "MiB", 500))
    world = open_world(path)  # which chunks hold an id: what a colour's delete or opacity change asks first
    seconds = median_us(lambda: world.chunks_using({block_id("glass")}), 3, warmup=0) / 1e6
    rows.append(Row(f"  find the chunks holding a colour, {stored:,} chunks all in the file", seconds, "s"))
    world.source.close()
    return rows


def stored_render_rows(stored: int, fly_seconds: float) -> list[Row]:
    """A lazily opened `stored`-chunk world in a session: the first frame with every stored chunk within
    distance 8 drawn, and frame times while flying over it."""
    path = stored_world_file(stored, 8)
    first = _row(
        f"first frame of the {stored:,}-chunk world, every stored chunk within 8 drawn", _first_frame_s(path), "s", 3
    )
    return [first, *_fly_stored_rows(path, fly_seconds)]


_PEAK_SCRIPT = """
import sys

def status(field):
    with open("/proc/self/status") as lines:
        return next(int(line.split()[1]) * 1024 for line in lines if line.startswith(field))

from voxedit.storage import open_world

try:
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")  # the peak (VmHWM) starts again from here: the imports' own peak is not the open's
except OSError:
    pass
base = status("VmRSS:")
world = open_world(sys.argv[1])
print(status("VmHWM:") - base)
"""


def _open_peak_mib(path: Path) -> float:
    """Peak resident memory of `open_world(path)` in a fresh process, above that process after its imports."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", _PEAK_SCRIPT, str(path)], capture_output=True, text=True, check=True)
    return int(done.stdout.strip()) / 2**20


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
    session.set_render_distance(distance)
    session.attach_renderer(offscreen.renderer)
    while session.meshes_pending:
        if not executor.poll():
            time.sleep(0.0005)
    offscreen.render(session.camera, (1280, 720), session.render)
    seconds = time.perf_counter() - start
    assert session.stored_streamer.queued == 0
    session.close()
    executor.shutdown()
    return seconds


def _fly_stored_rows(path: Path, fly_seconds: float) -> list[Row]:
    """Fly at 40 blocks/s over a lazily opened world, 640x360 frames off-screen, the stored chunks ahead
    read and meshed as they come near (two workers) and the ones behind dropped."""
    from dataclasses import replace

    from voxedit.jobs import PoolExecutor
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    executor = PoolExecutor(2)
    session = EditorSession.open(path, executor=executor)
    session.attach_renderer(offscreen.renderer)
    while session.meshes_pending:
        if not executor.poll():
            time.sleep(0.0005)
    camera = session.camera
    frames, last = [], time.perf_counter()
    start, updated = last, 0.0
    while time.perf_counter() - start < fly_seconds:
        now = time.perf_counter()
        camera = replace(camera, x=camera.x + 40.0 * (now - last))
        last = now
        session.set_camera(camera)
        if now - updated > 0.1:  # as the window's timer does
            session.update_streaming()
            updated = now
        executor.poll()
        frames += offscreen.frame_ms(camera, (640, 360), session.render, 1)
    session.close()
    executor.shutdown()
    frames = frames[len(frames) // 10 :]
    median, p99 = statistics.median(frames), float(np.percentile(frames, 99))
    return [
        Row(f"fly over it at 40 blocks/s, 640x360: median frame ({len(frames)} frames)", median, "ms"),
        Row("  99th-percentile frame", p99, "ms", f"<= {2 * median:.0f}", p99 <= 2 * median),
    ]


def streaming_rows(distance: int, fly_seconds: float) -> list[Row]:
    """Terrain streaming: chunks per second generated + lit + meshed (1 and 2 workers), time to the
    first area, and frame times while flying across new land (frames drawn off-screen on the CPU adapter)."""
    from voxedit.jobs import ColumnStreamer, MeshScheduler, PoolExecutor
    from voxedit.terrain import TerrainGenerator, spawn_camera

    generator = TerrainGenerator(seed=1)
    rows = []
    for workers in (1, 2):
        world, executor = World(generator=generator), PoolExecutor(workers)
        MeshScheduler(world, executor, lambda _batch: None)  # meshing counts; the meshes are not kept
        streamer = ColumnStreamer(world, executor, distance, max_jobs=2 * workers)
        start = time.perf_counter()
        while streamer.loaded_fraction < 1 or executor.busy:
            streamer.update(16, 16)
            if not executor.poll():
                time.sleep(0.001)
        seconds = time.perf_counter() - start
        executor.shutdown()
        chunks = len(world.generated_columns()) * 8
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
            rows.append(_row(f"stream: first area (distance {distance}) complete", seconds, "s", 5))
    rows += _flying_rows(generator, spawn_camera(generator), distance, fly_seconds)
    return rows


def _flying_rows(generator, camera, distance: int, fly_seconds: float) -> list[Row]:
    """Fly at 40 blocks/s over new land for a while, drawing frames off-screen, and time each frame."""
    from voxedit.jobs import ColumnStreamer, MeshScheduler, PoolExecutor
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings

    world = World(generator=generator)
    executor = PoolExecutor(2)
    offscreen = OffscreenRenderer()
    upload = offscreen.renderer.upload
    MeshScheduler(world, executor, lambda results: [upload(key, r.mesh) for key, r in results.items()])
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


def render_rows(radius: int, frames: int) -> list[Row]:
    """Frame time, CPU time and draws of a fixed view over `radius` chunk columns (the demo scene from its
    start camera), each draw path beside today's, then greedy beside culled meshes.

    Imported late: the renderer needs wgpu, the core rows above do not.
    """
    from voxedit.demo import START_CAMERA, demo_world
    from voxedit.render.gpu import adapter_summary, get_device
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    session = EditorSession(demo_world(radius))
    session.attach_renderer(offscreen.renderer)
    settings = RenderSettings(fog_chunks=radius)
    rows = [Row(f"render 1280x720, distance {radius}: {adapter_summary(get_device()[0])}", None, "")]
    rows += _draw_path_rows(offscreen, START_CAMERA, settings, frames)
    for method in ("greedy", "culled"):
        session.set_mesh_method(method)
        offscreen.frame_ms(START_CAMERA, (1280, 720), settings, 2)  # upload and warm up
        ms = statistics.median(offscreen.frame_ms(START_CAMERA, (1280, 720), settings, frames))
        _, stats = offscreen.render(START_CAMERA, (1280, 720), settings)
        rows.append(Row(f"  frame time, {method} meshes", ms, "ms"))
        rows.append(Row(f"  triangles drawn, {method} meshes", stats.triangles, "tris"))
        rows.append(Row(f"  draw calls, {method} meshes (API calls / draws behind them)", stats.draw_calls, "draws"))
    session.close()
    return rows


def _draw_path_rows(offscreen, camera, settings, frames: int) -> list[Row]:
    """Today's path (per chunk: bind its origin, its quads, draw; the frame planned in Python) beside
    indirect draws (a multi-draw per pass, planned over arrays), frustum only and with occlusion, frames
    interleaved so that the machine's drift falls on all alike. CPU time is the time to cull and record a
    frame, before its submit (where the OpenGL backend does the frame's GL work)."""
    from voxedit.render.renderer import available_draw_modes

    renderer = offscreen.renderer
    frustum_only = replace(settings, occlusion_culling=False)
    if {"per_chunk", "indirect"} - set(available_draw_modes(renderer.device)):
        return [Row(f"  draw paths: only {', '.join(available_draw_modes(renderer.device))} on this adapter", None, "")]
    paths = {
        "today's path (a draw per chunk), frustum only": ("per_chunk", frustum_only),
        "indirect draws, frustum only": ("indirect", frustum_only),
        "indirect draws + occlusion (the default)": ("indirect", settings),
    }
    target = offscreen._target((1280, 720))
    figures = {name: ([], [], None) for name in paths}
    for frame in range(frames + 2):
        for name, (mode, frame_settings) in paths.items():
            renderer.draw_mode = mode
            start = time.perf_counter()
            stats = renderer.draw(target, camera, frame_settings, time=0.0)
            offscreen._read(target, (1, 1))  # waits for the frame
            if frame >= 2:
                figures[name][0].append(stats.cpu_ms)
                figures[name][1].append((time.perf_counter() - start) * 1000)
                figures[name] = (*figures[name][:2], stats)
    turning = []
    for frame in range(frames + 2):  # a camera that moves: the uniform and the records change every frame
        stats = renderer.draw(target, replace(camera, yaw=camera.yaw + frame), settings, time=0.0)
        offscreen._read(target, (1, 1))
        turning.append(stats.cpu_ms)
    rows = []
    medians = {}
    for name, (cpu, frame_ms, stats) in figures.items():
        medians[name] = (statistics.median(cpu), statistics.median(frame_ms))
        rows += [
            Row(f"  bench view, {name}: frame time", medians[name][1], "ms"),
            Row("    CPU to cull and record the frame", medians[name][0], "ms"),
            Row("    API draw calls", stats.api_draw_calls, "calls"),
            Row("    draws behind them (one per record on OpenGL)", stats.draw_calls, "draws"),
            Row("    triangles drawn", stats.triangles, "tris"),
            Row("    chunks occluded", stats.chunks_occluded, "chunks"),
        ]
    today, default = (
        medians["today's path (a draw per chunk), frustum only"],
        medians["indirect draws + occlusion (the default)"],
    )
    rows.append(Row("    the same, camera turning 1 degree a frame: CPU", statistics.median(turning[2:]), "ms"))
    rows.append(_row("  CPU to record: today's path / indirect + occlusion", today[0] / default[0], "x", 5, True))
    rows.append(_row("  frame time: indirect + occlusion / today's path", default[1] / today[1], "x", 1.05))
    renderer.draw_mode = "indirect"
    return rows


def occlusion_rows(distance: int, frames: int, seed: int = 1) -> list[Row]:
    """Cave culling beside frustum culling alone, in the same run: triangles (the lever on a CPU adapter),
    draws and frame times in the seed-1 world at `distance` around the origin, at a low view over the hills
    and in a cave, with CPU (greedy) and GPU (culled) meshing; then the bench camera's figure, and the
    median over random low views (counted without drawing, by the null renderer)."""
    from voxedit.demo import START_CAMERA, demo_world
    from voxedit.render import NullRenderer
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings
    from voxedit.session import EditorSession
    from voxedit.terrain import TerrainGenerator

    r = distance * CHUNK_SIZE
    world = World(generator=TerrainGenerator(seed=seed))
    world.ensure_columns((-r, 0, -r), (r, 1, r))
    views = {"low view over the hills": (LOW_VIEW, 25), "cave": (CAVE_VIEW, 75)}
    rows = [Row(f"occlusion culling, seed {seed}, distance {distance}, 1280x720: with it / frustum only", None, "")]
    offscreen = OffscreenRenderer()
    session = EditorSession(world)
    session.attach_renderer(offscreen.renderer)
    settings = RenderSettings(fog_chunks=distance)
    for mesher in ("cpu", "gpu"):
        session.set_mesher(mesher)
        meshes = "CPU greedy" if mesher == "cpu" else "GPU culled"
        for name, (camera, target) in views.items():
            rows += _occlusion_pair(offscreen, camera, settings, frames, f"{name}, {meshes} meshes", target)
    session.close()
    bench = EditorSession(demo_world(distance))
    bench.attach_renderer(offscreen.renderer)
    rows += _occlusion_pair(offscreen, START_CAMERA, RenderSettings(fog_chunks=distance), frames, "bench view", None)
    bench.set_mesher("gpu")
    rows += _occlusion_pair(
        offscreen, START_CAMERA, RenderSettings(fog_chunks=distance), frames, "bench view, GPU culled meshes", None
    )
    bench.close()
    null = NullRenderer((1280, 720))
    EditorSession(world).attach_renderer(null)
    saved = [_saved(null, camera, settings) for camera in _low_views(world, 40)]
    rows.append(
        Row(
            f"  triangles saved, median of {len(saved)} random low views (2-10 blocks up)",
            100 * statistics.median(saved),
            "%",
        )
    )
    rows.append(Row("    the best of them", 100 * max(saved), "%"))
    return rows


#: a camera on a hillside of the seed-1 world, a few blocks above the grass, looking along the slope
LOW_VIEW = Camera(x=-3.9, y=63.5, z=-9.0, yaw=240, pitch=0)
#: a camera in a tunnel of the seed-1 world, 11 blocks up and 57 under the surface (found with the generator)
CAVE_VIEW = Camera(x=84.5, y=11.5, z=-20.5, yaw=90, pitch=0)


def _occlusion_pair(offscreen, camera, settings, frames: int, name: str, target) -> list[Row]:
    without = replace(settings, occlusion_culling=False)
    offscreen.frame_ms(camera, (1280, 720), settings, 1)  # warm up
    on = statistics.median(offscreen.frame_ms(camera, (1280, 720), settings, frames))
    off = statistics.median(offscreen.frame_ms(camera, (1280, 720), without, frames))
    _, with_walk = offscreen.render(camera, (1280, 720), settings)
    _, frustum_only = offscreen.render(camera, (1280, 720), without)
    saved = 100 * (1 - with_walk.triangles / max(1, frustum_only.triangles))
    return [
        Row(f"  {name}: triangles", with_walk.triangles, "tris"),
        Row("    frustum only", frustum_only.triangles, "tris"),
        _row("    triangles saved", saved, "%", target, True) if target else Row("    triangles saved", saved, "%"),
        Row("    draws", with_walk.draw_calls, "draws"),
        Row("    draws, frustum only", frustum_only.draw_calls, "draws"),
        Row("    frame time", on, "ms"),
        Row("    frame time, frustum only", off, "ms"),
    ]


def _saved(null, camera, settings) -> float:
    on = null.draw(None, camera, settings)
    off = null.draw(None, camera, replace(settings, occlusion_culling=False))
    return 1 - on.triangles / max(1, off.triangles)


def _low_views(world: World, count: int, seed: int = 5) -> list:
    """`count` cameras 2-10 blocks above the ground at random places within 100 blocks of the origin, looking
    along it (pitch 0 or -10) in random directions."""
    rng = np.random.default_rng(seed)
    cameras = []
    for _ in range(count):
        x, z = rng.uniform(-100, 100, 2)
        ground = int(world.generator.heights(int(np.floor(x)), int(np.floor(z)), 1, 1)[0, 0])
        y = max(ground, world.generator.sea_level) + rng.uniform(2, 10)
        cameras.append(Camera(x=x, y=y, z=z, yaw=rng.uniform(0, 360), pitch=float(rng.choice([0, -10]))))
    return cameras


def gpu_mesher_rows(repeat: int, radius: int = 2) -> list[Row]:
    """The compute-shader culled mesher beside the CPU one: per chunk, and chunks per second
    for remeshing every non-empty chunk of a hills world of `radius` (a full reload).

    "to GPU" is what a renderer drawing straight from the output pays (upload,
    dispatch, read back the two counts); "read back" adds copying the quads to
    numpy records, as `mesh_voxels_gpu` does. Chunks are gathered beforehand:
    both sides time meshing only, culled and without light.
    """
    from voxedit.render.gpu import adapter_summary, get_device
    from voxedit.render.gpu_mesher import mesh_voxels_gpu, shared_mesher

    mesher = shared_mesher()
    world = hills_world(radius)
    chunk_size = (CHUNK_SIZE,) * 3
    random_chunk = (np.random.default_rng(0).random(chunk_size) < 0.5).astype(np.uint8) * block_id("stone")
    samples = {"terrain": world.get_region((0, 32, 0), (32, 64, 32)), "50% random": random_chunk}
    rows = [Row(f"GPU culled mesher: {adapter_summary(get_device()[0])}", None, "")]
    for label, voxels in samples.items():
        padded = pad_box(voxels)[0]
        cpu = median_us(lambda v=voxels: mesh_voxels(v, "culled"), repeat)
        to_gpu = median_us(lambda p=padded: mesher.mesh_padded(p, CHUNK_SIZE), repeat)
        read_back = median_us(lambda v=voxels: mesh_voxels_gpu(v), repeat)
        rows += [
            Row(f"  mesh_voxels culled (CPU), {label} chunk", cpu, "us"),
            Row(f"  GPU, to GPU, {label} chunk", to_gpu, "us"),
            Row(f"  GPU, read back (mesh_voxels_gpu), {label} chunk", read_back, "us"),
        ]
    chunks = [world.padded_chunk(*key)[0] for key in world.chunk_keys() if not world.surely_empty(key)]
    reloads = {
        "CPU": lambda: [mesh_snapshot(b, None, "culled") for b in chunks],
        "GPU, to GPU": lambda: [mesher.mesh_padded(b, CHUNK_SIZE) for b in chunks],
        "GPU, read back": lambda: [mesher.mesh_box(b, CHUNK_SIZE) for b in chunks],
    }
    for label, reload in reloads.items():
        seconds = median_us(reload, max(3, repeat // 10), warmup=1) / 1e6
        rows.append(Row(f"  full reload of {len(chunks)} chunks, culled, {label}", len(chunks) / seconds, "chunks/s"))
    rows += _editor_mesher_rows(world, repeat)
    return rows


def _editor_mesher_rows(world: World, repeat: int) -> list[Row]:
    """The editor's two mesh paths for a full reload of `world`, light and face connectivity included: the
    mesh job of a worker thread (CPU, greedy, here on the calling thread) beside the renderer's GPU path
    (culled quads lit on the GPU from the uploaded light and copied into the chunk store, nothing read back
    but the counts)."""
    from voxedit.jobs.mesh_jobs import MeshRequest, run_mesh_job
    from voxedit.render.offscreen import OffscreenRenderer

    renderer = OffscreenRenderer().renderer
    keys = [key for key in world.chunk_keys() if not world.surely_empty(key)]
    snapshots = [(key, *world.padded_chunk(*key), world.palette.tables) for key in keys]
    requests = [MeshRequest(key, 0, blocks, light, "greedy", tables) for key, blocks, light, tables in snapshots]
    runs = max(3, repeat // 10)
    cpu = median_us(lambda: [run_mesh_job(r) for r in requests], runs, warmup=1) / 1e6

    def gpu_reload() -> None:
        renderer.mesh_snapshots(snapshots)
        renderer.mesh_queued()

    gpu = median_us(gpu_reload, runs, warmup=1) / 1e6
    renderer.mesh_snapshots(snapshots)
    slices = []
    while renderer.chunks_to_mesh:  # as the window meshes them: a slice of 8 ms before each frame
        start = time.perf_counter()
        renderer.mesh_queued(8.0)
        slices.append((time.perf_counter() - start) * 1000)
    return [
        Row(f"  the editor's full reload of {len(keys)} chunks, light and connectivity included:", None, ""),
        Row("    CPU mesh job (greedy), one thread", len(keys) / cpu, "chunks/s"),
        Row("    GPU (culled), into the chunk store", len(keys) / gpu, "chunks/s"),
        Row("    per chunk, CPU mesh job", cpu / len(keys) * 1e6, "us"),
        Row("    per chunk, GPU", gpu / len(keys) * 1e6, "us"),
        Row("    the window's slice of a frame for it (8 ms budget), longest", max(slices), "ms"),
    ]


def edit_rows(repeat: int) -> list[Row]:
    """Edit-to-drawable latency: brush apply, relight, remesh and pack every affected chunk, upload.

    Meshing runs on the calling thread (the synchronous executor), so the time
    is the whole path from click to GPU buffer. The spot is a chunk corner
    just above the hills, so the sky heights change too.
    """
    from voxedit.edit import Brush
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    world = hills_world()
    # the session follows the world: every edit is remeshed and uploaded before apply returns
    EditorSession(world).attach_renderer(OffscreenRenderer().renderer)
    corner = (32, 64, 32)
    rows = []
    for radius, target in ((4, 8), (8, 30)):
        add, remove = Brush("sphere", radius, "add", "stone"), Brush("sphere", radius, "remove")
        ms = median_us(lambda a=add, r=remove: (a.apply(world, corner), r.apply(world, corner)), repeat) / 2000
        rows.append(_row(f"edit to drawable, radius-{radius} sphere at a chunk corner", ms, "ms", target))
    torch_on, torch_off = Brush("cube", 0, "add", "torch"), Brush("cube", 0, "remove")
    spot = (32, 60, 31)
    ms = median_us(lambda: (torch_on.apply(world, spot), torch_off.apply(world, spot)), repeat) / 2000
    rows.append(_row("edit to drawable, place or remove a torch", ms, "ms", 5))
    return rows


def selection_rows(repeat: int) -> list[Row]:
    """Selections and the clipboard on the hills: copy and rotate 128³, and paste, move and fill to drawable
    (applied, relit, remeshed, packed and uploaded on this thread, as the edit rows), each beside its undo."""
    from voxedit.edit import Box, Selection, copy, fill_selection, move, paste
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    world = hills_world(radius=3)
    big = Selection(Box((-64, 0, -64), (64, 128, 64)))
    rows = [_row("copy a 128³ box", median_us(lambda: copy(world, big), repeat) / 1000, "ms", 20)]
    clip = copy(world, big)
    rows.append(_row("rotate a 128³ clip", median_us(lambda: clip.rotated(1), repeat) / 1000, "ms", 20))
    EditorSession(world).attach_renderer(OffscreenRenderer().renderer)
    small = copy(world, Selection(Box((-80, 10, -80), (-16, 74, -16))))
    cube = Selection(Box((-40, 10, -40), (24, 74, 24)))
    slab = Selection(Box((-64, 20, -64), (64, 84, 64)))
    operations = (
        ("paste a 64³ terrain clip (replace)", 150, lambda: paste(world, small, (16, 10, 16), "replace")),
        ("move a 64³ box by 10 cells", 250, lambda: move(world, cube, (10, 0, 0))),
        ("fill a 128 x 64 x 128 selection with stone", 400, lambda: fill_selection(world, slab, "stone")),
    )
    for name, target, operation in operations:
        done, undone = _timed_with_undo(world, operation, max(3, repeat // 4))
        rows.append(_row(f"{name}, to drawable", done, "ms", target))
        rows.append(_row("  its undo, to drawable", undone, "ms", f"<= {done:.0f}", undone <= done))
    return rows


def _timed_with_undo(world: World, operation, runs: int) -> tuple[float, float]:
    """Median ms of an edit and of its undo, each run once per round after a warm-up round."""
    done, undone = [], []
    for i in range(runs + 1):
        start = time.perf_counter()
        edit = operation()
        middle = time.perf_counter()
        edit.undo(world)
        end = time.perf_counter()
        if i:
            done.append((middle - start) * 1000)
            undone.append((end - middle) * 1000)
    return statistics.median(done), statistics.median(undone)


def palette_rows(repeat: int, gpu: bool) -> list[Row]:
    """Palette work: an exact-colour import made drawable, and colour and emission edits in a big world.

    Meshing runs on this thread (mesh and pack every chunk a change reports),
    as in the edit rows. The big world is 1,000 stored chunks (69 lit hill
    columns and the chunks their light reached); the colour edit is timed up to the renderer's palette buffer
    written (`Renderer.set_palette`, the frame excluded), or with `gpu` False up to the packed colours copied
    into a numpy array of the buffer's layout.
    """
    from pathlib import Path

    from voxedit.packing import mesh_packed
    from voxedit.storage import import_vox

    def drawable(world: World, keys) -> None:
        tables = world.palette.tables
        for key in keys:
            mesh_packed(*world.padded_chunk(*key), tables=tables)

    knight = Path(__file__).resolve().parents[2] / "shared" / "data" / "vox" / "chr_knight.vox"
    rows = []
    if knight.is_file():

        def import_knight() -> None:
            world = World()
            drawable(world, import_vox(world, knight, (0, 64, 0)).edit.chunks)

        ms = median_us(import_knight, max(5, repeat // 10)) / 1000
        rows.append(_row("import chr_knight.vox, exact colours, relit and remeshed", ms, "ms", 150))
    world = World()
    for cx in range(23):
        for cz in range(3):
            world.install_column(cx, cz, hills_column(cx * CHUNK_SIZE, cz * CHUNK_SIZE))
    set_palette = _palette_writer(gpu)
    heard = []

    def on_change(change) -> None:
        heard.append(change)
        if change.palette:
            set_palette(world.palette.packed_colors())

    world.add_listener(on_change)
    shades = iter(range(10**9))
    stone = block_id("stone")
    colour_edit = lambda: world.palette.update(stone, color=(120 + next(shades) % 2, 125, 125))  # noqa: E731
    us = median_us(colour_edit, repeat)
    remeshed = sum(len(c.remesh) for c in heard)
    written = "the GPU palette buffer" if gpu else "the palette array"
    rows.append(_row(f"colour edit, {len(world.chunk_keys()):,} chunks: to {written}", us, "us", 5000))
    rows.append(Row("  chunks it remeshes", remeshed, "chunks"))
    lamp = world.palette.add((255, 230, 160), "lamp", emission=15)
    for i in range(10):
        world.set_voxel(i * 70 + 16, 60, (i % 3) * 32 + 16, lamp)
    heard.clear()
    levels = iter(range(10**9))
    emission_edit = lambda: world.palette.update(lamp, emission=15 - 12 * (next(levels) % 2))  # noqa: E731
    runs = max(5, repeat // 10)
    us = median_us(emission_edit, runs)
    held = len(world.chunks_holding({lamp}))
    rows.append(_row(f"emission edit of an id used in {held} chunks, relit", us / 1000, "ms", 30))
    last = heard[-1].remesh
    rows.append(Row("  chunks it remeshes", len(last), "chunks"))
    both = median_us(lambda: (emission_edit(), drawable(world, heard[-1].remesh)), runs) / 1000
    rows.append(Row("  the same, relit, remeshed and packed on this thread", both, "ms"))
    return rows


def _palette_writer(gpu: bool):
    """What takes a (256, 4) palette after a change: the real renderer's palette buffer, or a numpy copy."""
    if gpu:
        from voxedit.render.offscreen import OffscreenRenderer

        return OffscreenRenderer().renderer.set_palette
    buffer = np.zeros((256, 4), np.float32)

    def copy(colors: np.ndarray) -> None:
        buffer[:] = colors

    return copy


def format_table(rows: list[Row]) -> str:
    width = max(len(r.name) for r in rows)
    lines = [f"{'benchmark':<{width}}  {'median':>12}  {'unit':<8} {'target':<10} ok", "-" * (width + 40)]
    for r in rows:
        ok = "" if r.met is None else ("yes" if r.met else "NO")
        value = "" if r.value is None else f"{r.value:,.1f}" if isinstance(r.value, float) else f"{r.value:,}"
        lines.append(f"{r.name:<{width}}  {value:>12}  {r.unit:<8} {r.target:<10} {ok}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="voxedit bench", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few repetitions, for a smoke test")
    parser.add_argument("--json", action="store_true", help="print rows as JSON")
    parser.add_argument("--no-render", action="store_true", help="skip the rows that need a GPU adapter")
    args = parser.parse_args(argv)
    rows = core_rows(repeat=5 if args.quick else 200)
    rows += palette_rows(repeat=5 if args.quick else 200, gpu=not args.no_render)
    rows += storage_rows(stored=500 if args.quick else 5000, edited=100 if args.quick else 1000)
    rows += lazy_open_rows(stored=10_000 if args.quick else 100_000, big=100_000 if args.quick else 1_000_000)
    if not args.no_render:
        rows += edit_rows(repeat=5 if args.quick else 30)
        rows += selection_rows(repeat=5 if args.quick else 40)
        rows += render_rows(radius=2 if args.quick else 8, frames=3 if args.quick else 20)
        rows += occlusion_rows(distance=3 if args.quick else 8, frames=2 if args.quick else 5)
        rows += gpu_mesher_rows(repeat=5 if args.quick else 30, radius=1 if args.quick else 2)
        rows += streaming_rows(distance=2 if args.quick else 8, fly_seconds=3 if args.quick else 20)
        rows += stored_render_rows(stored=10_000 if args.quick else 100_000, fly_seconds=3 if args.quick else 20)
    print(json.dumps([asdict(r) for r in rows], indent=1) if args.json else format_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
