"""Cave culling's kernels against their plain-Python references: face connectivity, the walk, boxes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from voxedit.blocks import OPAQUE, block_id
from voxedit.camera import Camera, boxes_in_frustum, frustum_planes
from voxedit.kernels.visibility import ALL_CONNECTED, boxes_inside, face_connectivity, occlusion_walk, pair_bit
from voxedit.kernels.visibility_reference import PAIRS, connectivity_reference, walk_reference
from voxedit.packing import chunk_connectivity
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

STONE, WATER, LEAVES, GLASS = (block_id(n) for n in ("stone", "water", "leaves", "glass"))
X_PLUS, X_MINUS, Y_PLUS, Y_MINUS, Z_PLUS, Z_MINUS = range(6)


def padded(cells: np.ndarray) -> np.ndarray:
    """A cubic box inside a border of stone (the kernel must not read the border)."""
    return np.pad(cells, 1, constant_values=STONE)


def connectivity(cells: np.ndarray) -> int:
    return int(face_connectivity(padded(cells), OPAQUE, cells.shape[0]))


def cubes(max_side=7):
    blocks = st.sampled_from([0, 0, STONE, STONE, STONE, WATER, LEAVES, GLASS])
    return st.integers(1, max_side).flatmap(lambda n: arrays(np.uint8, (n, n, n), elements=blocks))


# ------------------------------------------------------------- connectivity
def test_pair_bits_match_the_reference():
    assert {pair_bit(a, b) for a in range(6) for b in range(a + 1, 6)} == set(PAIRS.values())
    assert all(pair_bit(a, b) == PAIRS[(a, b)] == pair_bit(b, a) for a, b in PAIRS)


def test_air_joins_everything_and_rock_nothing():
    assert connectivity(np.zeros((8, 8, 8), np.uint8)) == ALL_CONNECTED
    assert connectivity(np.full((8, 8, 8), STONE, np.uint8)) == 0


def test_a_tunnel_joins_only_its_two_ends():
    cells = np.full((8, 8, 8), STONE, np.uint8)
    cells[:, 3, 4] = 0  # along x
    assert connectivity(cells) == pair_bit(X_PLUS, X_MINUS)
    cells[3, 3, :5] = 0  # a branch to -z
    assert connectivity(cells) == pair_bit(X_PLUS, X_MINUS) | pair_bit(X_PLUS, Z_MINUS) | pair_bit(X_MINUS, Z_MINUS)


def test_water_and_leaves_let_the_walk_through_but_separate_bodies_do_not_join():
    cells = np.full((6, 6, 6), STONE, np.uint8)
    cells[:, :, 0] = WATER  # a sheet on the -z face touching x and y faces
    cells[2, 2, 2:] = LEAVES  # a shaft from inside to +z, not joined to the sheet
    sheet = {
        (a, b)
        for a in (X_PLUS, X_MINUS, Y_PLUS, Y_MINUS, Z_MINUS)
        for b in (X_PLUS, X_MINUS, Y_PLUS, Y_MINUS, Z_MINUS)
        if a < b
    }
    assert connectivity(cells) == sum(PAIRS[p] for p in sheet)


@settings(max_examples=60, deadline=None)
@given(cubes())
def test_connectivity_matches_the_reference(cells):
    assert connectivity(cells) == connectivity_reference(cells, OPAQUE)


def test_terrain_chunks_match_the_reference():
    world = World(generator=TerrainGenerator(seed=1))
    world.columns.ensure((0, 0, 0), (32, 1, 32))
    for cy in range(4):
        blocks, _ = world.padded_chunk(0, cy, 0)
        assert chunk_connectivity(blocks) == connectivity_reference(blocks[1:33, 1:33, 1:33], OPAQUE)


# --------------------------------------------------------------------- walk
def grids(max_side=5):
    return st.tuples(st.integers(1, max_side), st.integers(1, 3), st.integers(1, max_side)).flatmap(
        lambda shape: st.tuples(
            arrays(np.uint16, shape, elements=st.sampled_from([0, ALL_CONNECTED, 0x1, 0x30, 0x4210, 0x2A5, 0x1FF])),
            st.tuples(*(st.integers(0, n - 1) for n in shape)),
        )
    )


def reference_walk(connectivity, start, planes):
    def inside(cell):
        if not len(planes):
            return True
        lo = np.array([cell], float) * 32
        return bool(boxes_in_frustum(planes, lo, lo + 32)[0])

    return walk_reference(connectivity, start, inside)


@settings(max_examples=80, deadline=None)
@given(grids(), st.floats(0, 360), st.floats(-60, 60), st.booleans())
def test_the_walk_matches_the_reference(grid_start, yaw, pitch, framed):
    connectivity, start = grid_start
    eye = (np.array(start) + 0.5) * 32
    camera = Camera(x=eye[0], y=eye[1], z=eye[2], yaw=yaw, pitch=pitch, aspect=1.5)
    planes = frustum_planes(camera.view_projection()) if framed else np.zeros((0, 4))
    reached = occlusion_walk(connectivity, np.array(start), np.zeros(3), 32.0, planes)
    np.testing.assert_array_equal(reached.astype(bool), reference_walk(connectivity, start, planes))


def test_an_open_grid_is_reached_everywhere_and_a_wall_stops_the_walk():
    grid = np.full((6, 2, 6), ALL_CONNECTED, np.uint16)
    assert occlusion_walk(grid, np.array([0, 0, 0]), np.zeros(3), 32.0, np.zeros((0, 4))).all()
    grid[3] = 0  # a wall of solid chunks at x = 3: they are reached (drawn), what lies behind them is not
    reached = occlusion_walk(grid, np.array([0, 0, 0]), np.zeros(3), 32.0, np.zeros((0, 4)))
    assert reached[:4].all() and not reached[4:].any()


def test_the_walk_never_turns_back_toward_the_camera():
    """A bend that leads on only by stepping back toward the camera's column is not followed."""
    grid = np.zeros((2, 1, 3), np.uint16)  # solid: reached chunks lead nowhere
    grid[1, 0, 0] = pair_bit(X_MINUS, Z_PLUS)
    grid[1, 0, 1] = pair_bit(Z_MINUS, Z_PLUS)
    grid[1, 0, 2] = pair_bit(Z_MINUS, X_MINUS)  # on to (0, 0, 2): back toward x = 0
    reached = occlusion_walk(grid, np.array([0, 0, 0]), np.zeros(3), 32.0, np.zeros((0, 4)))
    assert reached[1, 0, 2] and reached[0, 0, 1]  # (0, 0, 1) is the start's neighbour
    assert not reached[0, 0, 2]
    grid[0, 0, 1] = pair_bit(Z_MINUS, Z_PLUS)  # straight on from the start it is reached
    assert occlusion_walk(grid, np.array([0, 0, 0]), np.zeros(3), 32.0, np.zeros((0, 4)))[0, 0, 2]


@pytest.mark.parametrize("seed", range(3))
def test_boxes_inside_matches_the_frustum_test(seed):
    rng = np.random.default_rng(seed)
    camera = Camera(x=0, y=70, z=0, yaw=rng.uniform(0, 360), pitch=rng.uniform(-60, 60))
    planes = frustum_planes(camera.view_projection())
    lo = rng.uniform(-300, 300, (500, 3))
    hi = lo + 32
    np.testing.assert_array_equal(boxes_inside(planes, lo, hi), boxes_in_frustum(planes, lo, hi))
