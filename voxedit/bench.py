"""`voxedit bench`: medians of the core's hot paths after JIT warm-up, beside their targets.

Run as `voxedit bench` or `python -m voxedit.bench`; `--quick` takes fewer
repetitions (for smoke tests), `--json` prints the rows as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from voxedit.blocks import block_id
from voxedit.meshing import mesh_voxels
from voxedit.world import CHUNK_SIZE, WORLD_HEIGHT, World


@dataclass
class Row:
    name: str
    value: float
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


def bench_column(origin_x: int = 0, origin_z: int = 0) -> np.ndarray:
    """A 32 x 256 x 32 column of rolling hills: stone, dirt, grass, sea water
    and a few caves, smooth across columns so neighbours join up."""
    xs = np.arange(origin_x, origin_x + CHUNK_SIZE)[:, None]
    zs = np.arange(origin_z, origin_z + CHUNK_SIZE)[None, :]
    height = (44 + 6 * np.sin(xs / 5.0) + 5 * np.cos(zs / 4.0) + 2 * np.sin((xs + zs) / 2.3)).astype(int)[:, None, :]
    y = np.arange(WORLD_HEIGHT)[None, :, None]
    column = np.zeros((CHUNK_SIZE, WORLD_HEIGHT, CHUNK_SIZE), np.uint8)
    column[y < height] = block_id("stone")
    column[(y >= height - 4) & (y < height - 1)] = block_id("dirt")
    column[y == height - 1] = block_id("grass")
    column[(y >= height) & (y < 42)] = block_id("water")
    cave = (np.sin(xs / 3.0)[:, None, :] + np.cos(y / 3.0) + np.sin(zs / 3.5)[:, None, :]) > 2.2
    column[cave & (y > 2) & (y < height - 6)] = 0
    return column


def bench_world(radius: int = 1) -> World:
    """Terrain columns around chunk column (0, 0)."""
    world = World()
    for cx in range(-radius, radius + 1):
        for cz in range(-radius, radius + 1):
            world.set_region((cx * CHUNK_SIZE, 0, cz * CHUNK_SIZE), bench_column(cx * CHUNK_SIZE, cz * CHUNK_SIZE))
    return world


def _row(name, value, unit, target=None, higher_is_better=False) -> Row:
    if target is None:
        return Row(name, value, unit)
    met = value >= target if higher_is_better else value <= target
    return Row(name, value, unit, f"{'>=' if higher_is_better else '<='} {target:g}", met)


def core_rows(repeat: int) -> list[Row]:
    world = bench_world()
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
    rows += _light_rows(world, repeat)
    rows += _memory_rows(world)
    return rows


def _light_rows(world: World, repeat: int) -> list[Row]:
    column_x = iter(range(10, 10_000))

    def new_column():
        cx = next(column_x)
        world.set_region((cx * CHUNK_SIZE, 0, 0), bench_column(cx * CHUNK_SIZE, 0))

    rows = [Row("sunlight+blocklight for a new chunk column", median_us(new_column, max(5, repeat // 10)) / 1000, "ms")]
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


def format_table(rows: list[Row]) -> str:
    width = max(len(r.name) for r in rows)
    lines = [f"{'benchmark':<{width}}  {'median':>12}  {'unit':<8} {'target':<10} ok", "-" * (width + 40)]
    for r in rows:
        ok = "" if r.met is None else ("yes" if r.met else "NO")
        value = f"{r.value:,.1f}" if isinstance(r.value, float) else f"{r.value:,}"
        lines.append(f"{r.name:<{width}}  {value:>12}  {r.unit:<8} {r.target:<10} {ok}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="voxedit bench", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few repetitions, for a smoke test")
    parser.add_argument("--json", action="store_true", help="print rows as JSON")
    args = parser.parse_args(argv)
    rows = core_rows(repeat=5 if args.quick else 200)
    print(json.dumps([asdict(r) for r in rows], indent=1) if args.json else format_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
