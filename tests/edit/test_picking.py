"""Picking by DDA against an exact reference: the least entry distance into any solid cell."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from voxedit.blocks import block_id
from voxedit.edit import pick
from voxedit.world import World

STONE = block_id("stone")


def entry_distance(origin, direction, cell) -> float | None:
    """Where a ray enters a cell's unit box (the slab method), or None when it misses it: exact, where a march
    in small steps can step past a corner the ray just clips."""
    near, far = 0.0, math.inf
    for o, v, c in zip(origin, direction, cell):
        if abs(v) < 1e-12:
            if not c <= o < c + 1:
                return None
            continue
        a, b = (c - o) / v, (c + 1 - o) / v
        near, far = max(near, min(a, b)), min(far, max(a, b))
    return near if near <= far else None


def first_entry(world, origin, direction, lo, hi, max_distance=60.0) -> float | None:
    """The least entry distance of the ray into any solid cell of the box [lo, hi): what picking must find."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    solid = np.argwhere(world.get_region(lo, hi)) + lo
    distances = [t for cell in solid if (t := entry_distance(origin, d, cell)) is not None and t <= max_distance]
    return min(distances, default=None)


def test_ray_down_hits_the_top_face():
    world = World()
    world.set_region((0, 10, 0), np.full((16, 1, 16), STONE, np.uint8))
    hit = pick(world, (8.5, 30.0, 8.5), (0, -1, 0))
    assert hit.voxel == (8, 10, 8) and hit.face == 2 and hit.outside == (8, 11, 8)
    assert abs(hit.distance - 19.0) < 1e-9


def test_ray_along_x_enters_by_the_minus_x_face_and_misses_are_none():
    world = World()
    world.set_voxel(-5, 100, 3, "stone")
    hit = pick(world, (-20.5, 100.5, 3.5), (1, 0, 0))
    assert hit.voxel == (-5, 100, 3) and hit.face == 1 and hit.outside == (-6, 100, 3)
    assert pick(world, (-20.5, 100.5, 3.5), (-1, 0, 0), max_distance=50) is None
    assert pick(world, (0.5, 200.5, 0.5), (0, 1, 0)) is None


@given(
    st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda d: sum(v * v for v in d) > 0.01),
    st.integers(0, 10_000),
)
def test_dda_finds_the_same_voxel_as_a_fine_march(direction, seed):
    world = World()
    rng = np.random.default_rng(seed)
    world.set_region((-8, 40, -8), (rng.random((16, 16, 16)) < 0.08).astype(np.uint8) * STONE)
    origin = (0.37, 48.61, 0.13)
    if world.get_voxel(0, 48, 0):
        return
    hit = pick(world, origin, direction, max_distance=60)
    expected = first_entry(world, origin, direction, (-8, 40, -8), (8, 56, 8))
    assert (hit is None) == (expected is None)
    if hit is not None:  # the first solid cell the ray enters (where it clips a corner, either of the ties)
        d = np.asarray(direction, float) / np.linalg.norm(direction)
        assert world.get_voxel(*hit.voxel) and abs(entry_distance(origin, d, hit.voxel) - expected) < 1e-9
