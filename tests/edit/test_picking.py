"""Picking by DDA against a brute-force march in tiny steps."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from voxedit.blocks import block_id
from voxedit.edit import pick
from voxedit.world import World

STONE = block_id("stone")


def slow_pick(world, origin, direction, max_distance=60.0, step=1e-3):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    previous = tuple(math.floor(c) for c in origin)
    t = 0.0
    while t < max_distance:
        t += step
        cell = tuple(math.floor(c) for c in np.asarray(origin) + d * t)
        if cell != previous:
            if 0 <= cell[1] < 256 and world.get_voxel(*cell):
                return cell
            previous = cell
    return None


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
    expected = slow_pick(world, origin, direction)
    assert (hit.voxel if hit else None) == expected
