"""The renderer's rows: frame times of the draw paths, occlusion culling and the GPU mesher.

Frames are drawn off-screen (`OffscreenRenderer`), on whatever adapter wgpu
picks; the first row of each group names it, since a CPU adapter and a GPU
give figures of another order. Everything from `voxedit.render` is imported
late: the core rows must run where wgpu is missing (`--no-render`).
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

import numpy as np

from voxedit.bench.common import Row, hills_world, median_us, target_row
from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.demo import START_CAMERA
from voxedit.meshing import mesh_snapshot, mesh_voxels
from voxedit.world import CHUNK_SIZE, World

#: a camera on a hillside of the seed-1 world, a few blocks above the grass, looking along the slope
LOW_VIEW = Camera(x=-3.9, y=63.5, z=-9.0, yaw=240, pitch=0)
#: a camera in a tunnel of the seed-1 world, 11 blocks up and 57 under the surface (found with the generator)
CAVE_VIEW = Camera(x=84.5, y=11.5, z=-20.5, yaw=90, pitch=0)

TODAY = "today's path (a draw per chunk), frustum only"
DEFAULT = "indirect draws + occlusion (the default)"
SIZE = (1280, 720)


def render_rows(radius: int, frames: int) -> list[Row]:
    """Frame time, CPU time and draws of a fixed view over `radius` chunk columns (the demo scene from its
    start camera), each draw path beside today's, then greedy beside culled meshes."""
    from voxedit.demo import demo_world
    from voxedit.render.gpu import adapter_summary, get_device
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    session = EditorSession(demo_world(radius))
    session.feed.attach(offscreen.renderer)
    settings = RenderSettings(fog_chunks=radius)
    rows = [Row(f"render 1280x720, distance {radius}: {adapter_summary(get_device()[0])}", None, "")]
    rows += _draw_path_rows(offscreen, START_CAMERA, settings, frames)
    for method in ("greedy", "culled"):
        session.feed.set_mesh_method(method)
        offscreen.frame_ms(START_CAMERA, SIZE, settings, 2)  # upload and warm up
        ms = statistics.median(offscreen.frame_ms(START_CAMERA, SIZE, settings, frames))
        _, stats = offscreen.render(START_CAMERA, SIZE, settings)
        rows.append(Row(f"  frame time, {method} meshes", ms, "ms"))
        rows.append(Row(f"  triangles drawn, {method} meshes", stats.triangles, "tris"))
        rows.append(Row(f"  draw calls, {method} meshes (API calls / draws behind them)", stats.draw_calls, "draws"))
    session.close()
    return rows


def _draw_path_rows(offscreen, camera: Camera, settings, frames: int) -> list[Row]:
    """Today's path (per chunk: bind its origin, its quads, draw; the frame planned in Python) beside
    indirect draws (a multi-draw per pass, planned over arrays), frustum only and with occlusion. CPU time
    is the time to cull and record a frame, before its submit (where the OpenGL backend does the frame's GL
    work)."""
    from voxedit.render.renderer import available_draw_modes

    renderer = offscreen.renderer
    modes = available_draw_modes(renderer.device)
    if {"per_chunk", "indirect"} - set(modes):
        return [Row(f"  draw paths: only {', '.join(modes)} on this adapter", None, "")]
    frustum_only = replace(settings, occlusion_culling=False)
    paths = {
        TODAY: ("per_chunk", frustum_only),
        "indirect draws, frustum only": ("indirect", frustum_only),
        DEFAULT: ("indirect", settings),
    }
    target = offscreen.target(SIZE)  # one target for every frame, so that no frame pays for a texture
    figures = _interleaved_frames(offscreen, target, camera, paths, frames)
    turning = []
    for frame in range(frames + 2):  # a camera that moves: the uniform and the records change every frame
        stats = renderer.draw(target, replace(camera, yaw=camera.yaw + frame), settings, time=0.0)
        offscreen.finish(target)
        turning.append(stats.cpu_ms)
    renderer.draw_mode = "indirect"
    return _draw_path_table(figures, statistics.median(turning[2:]))


def _interleaved_frames(offscreen, target, camera: Camera, paths: dict, frames: int) -> dict:
    """Per path: the CPU ms and wall ms of `frames` frames after two warm-up rounds, and the last frame's
    stats. The paths take turns frame by frame, so that the machine's drift falls on all alike."""
    renderer = offscreen.renderer
    figures = {name: ([], [], None) for name in paths}
    for frame in range(frames + 2):
        for name, (mode, frame_settings) in paths.items():
            renderer.draw_mode = mode
            start = time.perf_counter()
            stats = renderer.draw(target, camera, frame_settings, time=0.0)
            offscreen.finish(target)
            if frame >= 2:
                cpu, wall, _ = figures[name]
                cpu.append(stats.cpu_ms)
                wall.append((time.perf_counter() - start) * 1000)
                figures[name] = (cpu, wall, stats)
    return figures


def _draw_path_table(figures: dict, turning_cpu: float) -> list[Row]:
    """The rows of each draw path, then today's path against the default one."""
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
    today, default = medians[TODAY], medians[DEFAULT]
    rows.append(Row("    the same, camera turning 1 degree a frame: CPU", turning_cpu, "ms"))
    rows.append(target_row("  CPU to record: today's path / indirect + occlusion", today[0] / default[0], "x", 5, True))
    rows.append(target_row("  frame time: indirect + occlusion / today's path", default[1] / today[1], "x", 1.05))
    return rows


def occlusion_rows(distance: int, frames: int, seed: int = 1) -> list[Row]:
    """Cave culling beside frustum culling alone, in the same run: triangles (the lever on a CPU adapter),
    draws and frame times in the seed-1 world at `distance` around the origin, at a low view over the hills
    and in a cave, with CPU (greedy) and GPU (culled) meshing; then the bench camera's figure, and the
    median over random low views (counted without drawing, by the null renderer)."""
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.render_settings import RenderSettings
    from voxedit.session import EditorSession
    from voxedit.terrain import TerrainGenerator

    r = distance * CHUNK_SIZE
    world = World(generator=TerrainGenerator(seed=seed))
    world.columns.ensure((-r, 0, -r), (r, 1, r))
    views = {"low view over the hills": (LOW_VIEW, 25), "cave": (CAVE_VIEW, 75)}
    rows = [Row(f"occlusion culling, seed {seed}, distance {distance}, 1280x720: with it / frustum only", None, "")]
    offscreen = OffscreenRenderer()
    session = EditorSession(world)
    session.feed.attach(offscreen.renderer)
    settings = RenderSettings(fog_chunks=distance)
    for mesher in ("cpu", "gpu"):
        session.feed.set_mesher(mesher)
        session.feed.gpu_queue.run()  # the chunks waiting for the GPU mesher, before the frames
        meshes = "CPU greedy" if mesher == "cpu" else "GPU culled"
        for name, (camera, target) in views.items():
            rows += _occlusion_pair(offscreen, camera, settings, frames, f"{name}, {meshes} meshes", target)
    session.close()
    rows += _bench_view_occlusion_rows(offscreen, distance, frames)
    return rows + _random_view_rows(world, settings)


def _bench_view_occlusion_rows(offscreen, distance: int, frames: int) -> list[Row]:
    """The demo scene from the bench camera, with CPU and then GPU meshes: a view with little to hide."""
    from voxedit.demo import demo_world
    from voxedit.render_settings import RenderSettings
    from voxedit.session import EditorSession

    bench = EditorSession(demo_world(distance))
    bench.feed.attach(offscreen.renderer)
    rows = _occlusion_pair(offscreen, START_CAMERA, RenderSettings(fog_chunks=distance), frames, "bench view", None)
    bench.feed.set_mesher("gpu")
    bench.feed.gpu_queue.run()
    rows += _occlusion_pair(
        offscreen, START_CAMERA, RenderSettings(fog_chunks=distance), frames, "bench view, GPU culled meshes", None
    )
    bench.close()
    return rows


def _random_view_rows(world: World, settings) -> list[Row]:
    """Triangles saved over 40 random low views of `world`, counted by the null renderer (no frames drawn)."""
    from voxedit.render import NullRenderer
    from voxedit.session import EditorSession

    null = NullRenderer(SIZE)
    EditorSession(world).feed.attach(null)
    saved = [_saved(null, camera, settings) for camera in _low_views(world, 40)]
    return [
        Row(
            f"  triangles saved, median of {len(saved)} random low views (2-10 blocks up)",
            100 * statistics.median(saved),
            "%",
        ),
        Row("    the best of them", 100 * max(saved), "%"),
    ]


def _occlusion_pair(offscreen, camera: Camera, settings, frames: int, name: str, target) -> list[Row]:
    """One view with occlusion culling and with the frustum only: triangles, draws and frame times."""
    without = replace(settings, occlusion_culling=False)
    offscreen.frame_ms(camera, SIZE, settings, 1)  # warm up
    on = statistics.median(offscreen.frame_ms(camera, SIZE, settings, frames))
    off = statistics.median(offscreen.frame_ms(camera, SIZE, without, frames))
    _, with_walk = offscreen.render(camera, SIZE, settings)
    _, frustum_only = offscreen.render(camera, SIZE, without)
    saved = 100 * (1 - with_walk.triangles / max(1, frustum_only.triangles))
    return [
        Row(f"  {name}: triangles", with_walk.triangles, "tris"),
        Row("    frustum only", frustum_only.triangles, "tris"),
        target_row("    triangles saved", saved, "%", target, True)
        if target
        else Row("    triangles saved", saved, "%"),
        Row("    draws", with_walk.draw_calls, "draws"),
        Row("    draws, frustum only", frustum_only.draw_calls, "draws"),
        Row("    frame time", on, "ms"),
        Row("    frame time, frustum only", off, "ms"),
    ]


def _saved(null, camera: Camera, settings) -> float:
    """The share of triangles the occlusion walk saves from `camera`, as the null renderer counts them."""
    on = null.draw(None, camera, settings)
    off = null.draw(None, camera, replace(settings, occlusion_culling=False))
    return 1 - on.triangles / max(1, off.triangles)


def _low_views(world: World, count: int, seed: int = 5) -> list[Camera]:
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

    world = hills_world(radius)
    rows = [Row(f"GPU culled mesher: {adapter_summary(get_device()[0])}", None, "")]
    rows += _gpu_chunk_rows(world, repeat)
    rows += _gpu_reload_rows(world, repeat)
    rows += _editor_mesher_rows(world, repeat)
    return rows


def _gpu_chunk_rows(world: World, repeat: int) -> list[Row]:
    """One terrain chunk and one random chunk through the CPU mesher and both GPU paths."""
    from voxedit.kernels.meshing import pad_box
    from voxedit.render.gpu_mesher import mesh_voxels_gpu, shared_mesher

    mesher = shared_mesher()
    chunk_size = (CHUNK_SIZE,) * 3
    random_chunk = (np.random.default_rng(0).random(chunk_size) < 0.5).astype(np.uint8) * block_id("stone")
    samples = {"terrain": world.get_region((0, 32, 0), (32, 64, 32)), "50% random": random_chunk}
    rows = []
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
    return rows


def _gpu_reload_rows(world: World, repeat: int) -> list[Row]:
    """Every non-empty chunk of `world` remeshed, culled and unlit, on the CPU and on the GPU."""
    from voxedit.render.gpu_mesher import shared_mesher

    mesher = shared_mesher()
    chunks = [world.padded_chunk(*key)[0] for key in world.chunk_keys() if not world.surely_empty(key)]
    reloads = {
        "CPU": lambda: [mesh_snapshot(b, None, "culled") for b in chunks],
        "GPU, to GPU": lambda: [mesher.mesh_padded(b, CHUNK_SIZE) for b in chunks],
        "GPU, read back": lambda: [mesher.mesh_box(b, CHUNK_SIZE) for b in chunks],
    }
    rows = []
    for label, reload in reloads.items():
        seconds = median_us(reload, max(3, repeat // 10), warmup=1) / 1e6
        rows.append(Row(f"  full reload of {len(chunks)} chunks, culled, {label}", len(chunks) / seconds, "chunks/s"))
    return rows


def _editor_mesher_rows(world: World, repeat: int) -> list[Row]:
    """The editor's two mesh paths for a full reload of `world`, light and face connectivity included: the
    mesh job of a worker thread (CPU, greedy, here on the calling thread) beside the renderer's GPU path
    (culled quads lit on the GPU from the uploaded light and copied into the chunk store, nothing read back
    but the counts)."""
    from voxedit.jobs import GpuMeshQueue, MeshRequest, run_mesh_job
    from voxedit.render.offscreen import OffscreenRenderer

    renderer = OffscreenRenderer().renderer
    keys = [key for key in world.chunk_keys() if not world.surely_empty(key)]
    tables = world.palette.tables
    requests = [MeshRequest(k, world.chunk_version(k), *world.padded_chunk(*k), "greedy", tables) for k in keys]
    runs = max(3, repeat // 10)
    cpu = median_us(lambda: [run_mesh_job(r) for r in requests], runs, warmup=1) / 1e6
    queue = GpuMeshQueue(world.chunk_version)  # the core's queue, as the session's feed keeps it
    queue.meshers.append(renderer.gpu_mesher)
    culled = [replace(r, method="culled") for r in requests]

    def gpu_reload() -> None:
        queue.schedule(culled)
        queue.run()

    gpu = median_us(gpu_reload, runs, warmup=1) / 1e6
    queue.schedule(culled)
    slices = []
    while queue.pending:  # as the window meshes them: a slice of 8 ms before each frame
        start = time.perf_counter()
        queue.run(8.0)
        slices.append((time.perf_counter() - start) * 1000)
    return [
        Row(f"  the editor's full reload of {len(keys)} chunks, light and connectivity included:", None, ""),
        Row("    CPU mesh job (greedy), one thread", len(keys) / cpu, "chunks/s"),
        Row("    GPU (culled), into the chunk store", len(keys) / gpu, "chunks/s"),
        Row("    per chunk, CPU mesh job", cpu / len(keys) * 1e6, "us"),
        Row("    per chunk, GPU", gpu / len(keys) * 1e6, "us"),
        Row("    the window's slice of a frame for it (8 ms budget), longest", max(slices), "ms"),
    ]
