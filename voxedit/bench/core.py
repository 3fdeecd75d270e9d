"""The core's rows: meshing, the terrain generator, light and chunk memory, with no GPU and no file.

These come first in the table: they time the numba kernels and the World
alone, so a slower figure here points at the core and not at the renderer.
"""

from __future__ import annotations

import numpy as np

from voxedit.bench.common import Row, hills_column, hills_world, median_us, target_row
from voxedit.blocks import block_id
from voxedit.meshing import mesh_voxels
from voxedit.world import CHUNK_SIZE, World
from voxedit.world.columns import light_column, put_column


def core_rows(repeat: int) -> list[Row]:
    """Meshing sample chunks and world chunks, then the generator, light and memory rows."""
    world = hills_world()
    terrain_chunk = world.get_region((0, 32, 0), (32, 64, 32))
    random_chunk = _random_chunk()
    rows = _mesh_voxels_rows(terrain_chunk, random_chunk, repeat)
    rows += _mesh_chunk_rows(world, random_chunk, repeat)
    counts = {m: len(mesh_voxels(terrain_chunk, m)) for m in ("naive", "culled", "greedy")}
    for method, n in counts.items():
        rows.append(Row(f"terrain quads, {method}", n, "quads"))
    rows.append(Row("  greedy saves vs culled", 100 * (1 - counts["greedy"] / counts["culled"]), "%"))
    rows.append(Row("  greedy saves vs naive", 100 * (1 - counts["greedy"] / counts["naive"]), "%"))
    rows += _generated_rows(repeat)
    rows += _light_rows(world, repeat)
    rows += _memory_rows(world)
    return rows


def _random_chunk() -> np.ndarray:
    """A chunk of stone with half its cells, at random, empty: the mesher's worst case for face count."""
    return (np.random.default_rng(0).random((32, 32, 32)) < 0.5).astype(np.uint8) * block_id("stone")


def _mesh_voxels_rows(terrain_chunk: np.ndarray, random_chunk: np.ndarray, repeat: int) -> list[Row]:
    """The mesher alone (no light) on four kinds of chunk, each with its quad count."""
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
        rows.append(target_row(f"mesh_voxels greedy+AO, {label} chunk", us, "us", target))
        rows.append(Row(f"  quads, {label} chunk", len(mesh_voxels(voxels)), "quads"))
    return rows


def _mesh_chunk_rows(world: World, random_chunk: np.ndarray, repeat: int) -> list[Row]:
    """A world chunk meshed with its border and light, as the mesh jobs do."""
    rows = []
    for label, key in (("terrain", (0, 1, 0)), ("empty", (0, 5, 0)), ("full", (0, 0, 0))):
        us = median_us(lambda k=key: world.mesh_chunk(*k), repeat)
        target = 150 if label == "terrain" else None
        rows.append(target_row(f"mesh_chunk greedy+AO+light, {label} chunk", us, "us", target))
    world_random = World()
    world_random.set_region((0, 0, 0), random_chunk)
    us = median_us(lambda: world_random.mesh_chunk(0, 0, 0), max(5, repeat // 4))
    rows.append(Row("mesh_chunk greedy+AO+light, 50% random chunk", us, "us"))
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
    """Lighting a new column (as an edit and as streaming installs it), then single edits with relight."""
    column_x = iter(range(10, 10_000))

    def new_column():
        cx = next(column_x)
        world.set_region((cx * CHUNK_SIZE, 0, 0), hills_column(cx * CHUNK_SIZE, 0))

    def streamed_column():
        cx = next(column_x)
        blocks = hills_column(cx * CHUNK_SIZE, 0)
        put_column(world, cx, 0, blocks, light_column(world, cx, 0, blocks))

    runs = max(5, repeat // 10)
    rows = [
        Row("sunlight+blocklight for a new chunk column (as an edit)", median_us(new_column, runs) / 1000, "ms"),
        Row("  the same, as streaming installs a column", median_us(streamed_column, runs) / 1000, "ms"),
    ]
    return rows + _torch_rows(world, repeat) + [_edit_rate_row(world, repeat)]


def _torch_rows(world: World, repeat: int) -> list[Row]:
    """A torch placed and removed in the hills: the block light spreads and is taken back each time."""
    spot = (16, 60, 16)
    place = median_us(lambda: (world.set_voxel(*spot, "torch"), world.set_voxel(*spot, "air")), repeat)
    place_only = median_us(lambda: world.set_voxel(*spot, "torch"), 1, warmup=0)
    world.set_voxel(*spot, "air")
    return [
        target_row("place + remove a torch, relight included", place, "us"),
        target_row("  one torch edit (half of that)", place / 2, "us", 1000),
        Row("  first torch edit after warm-up", place_only, "us"),
    ]


def _edit_rate_row(world: World, repeat: int) -> Row:
    """Single-voxel edits per second in open air, each with its sunlight update."""
    stone = block_id("stone")
    positions = [(x, 120, z) for x in range(8) for z in range(8)]

    def many_edits():
        for p in positions:
            world.set_voxel(*p, stone)
        for p in positions:
            world.set_voxel(*p, 0)

    per_edit = median_us(many_edits, max(3, repeat // 20)) / (2 * len(positions))
    return Row("set_voxel rate (open air, relight included)", 1e6 / per_edit, "edits/s")


def _memory_rows(world: World) -> list[Row]:
    """What a chunk costs in memory: a uniform one keeps a byte a layer, a mixed one full arrays."""
    uniform = world.chunk((0, 5, 0))
    mixed = world.chunk((0, 1, 0))
    return [
        Row("bytes per uniform chunk (cell data)", uniform.nbytes, "B"),
        Row("bytes per mixed chunk (blocks + light)", mixed.nbytes, "B"),
    ]
