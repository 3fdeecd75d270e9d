"""The terrain generator: deterministic, whole trees across chunk borders, caves, flat sea, beaches."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.terrain import TerrainGenerator
from voxedit.terrain.generator import CROWN

WATER, SAND, WOOD, LEAVES, STONE = (block_id(n) for n in ("water", "sand", "wood", "leaves", "stone"))
GEN = TerrainGenerator(seed=1)


def area(generator, cxs, czs):
    """Columns side by side as one array [x, y, z]."""
    return np.concatenate([np.concatenate([generator.column(cx, cz) for cz in czs], axis=2) for cx in cxs], axis=0)


def test_same_seed_same_blocks_in_any_order():
    keys = [(0, 0), (3, -2), (-5, 7)]
    first = {key: GEN.column(*key) for key in keys}
    again = TerrainGenerator(seed=1)
    for key in reversed(keys):
        np.testing.assert_array_equal(again.column(*key), first[key])
    assert not np.array_equal(TerrainGenerator(seed=2).column(0, 0), first[(0, 0)])


def test_trees_are_whole_across_chunk_borders():
    sites = [s for s in GEN.tree_sites(-64, 0, 64, 128)]
    crossing = [(x, z, t) for x, z, t in sites if x % 32 in (0, 1, 30, 31)]
    assert crossing, "the test needs a tree near a border"
    blocks = area(GEN, (-2, -1, 0, 1), (0, 1, 2, 3))  # x from -64, z from 0
    whole = 0
    for x, z, trunk in crossing:
        column = blocks[x + 64, :, z]
        if WOOD not in column:
            continue  # no grass under this candidate
        ground = int(np.argmax(column == WOOD))
        top = ground + trunk
        # the lower crown is a full square on both sides of the border: no cell of it is left empty
        crown = blocks[x + 64 - CROWN : x + 64 + CROWN + 1, top - 1, z - CROWN : z + CROWN + 1]
        assert (crown != 0).all() and (crown == LEAVES).sum() >= crown.size // 2
        whole += 1
    assert whole > 0


def test_columns_generated_apart_join_without_seams():
    both = area(GEN, (0, 1), (0,))
    np.testing.assert_array_equal(both[:32], GEN.column(0, 0))
    np.testing.assert_array_equal(both[32:], GEN.column(1, 0))
    heights = GEN.heights(0, 0, 64, 32)
    assert np.abs(np.diff(heights, axis=0)).max() <= 4  # the surface runs on across the border


def test_caves_under_land_and_never_at_the_bottom():
    blocks = area(GEN, range(-3, 3), range(-3, 3))
    heights = GEN.heights(-96, -96, 192, 192)
    y = np.arange(256)[None, :, None]
    underground = y < heights[:, None, :] - 6
    assert ((blocks == 0) & underground).sum() > 100  # tunnels carved out of stone
    assert (blocks[:, :5, :] != 0).all()  # the bottom is never opened
    assert not (blocks[:, :, :] == 0)[(heights < GEN.sea_level)[:, None, :] & underground].any()


def test_water_is_flat_at_sea_level_and_only_where_open_to_the_sea():
    blocks = area(GEN, range(-3, 3), range(-3, 3))
    wet = blocks == WATER
    assert wet.any()
    ys = np.nonzero(wet.any(axis=(0, 2)))[0]
    assert ys.max() == GEN.sea_level - 1
    top = blocks[:, GEN.sea_level - 1, :]
    assert not (blocks[:, GEN.sea_level :, :] == WATER).any()
    heights = GEN.heights(-96, -96, 192, 192)
    assert ((top == WATER) == (heights < GEN.sea_level)).all()  # every sea column is full up to sea level


def test_beaches_next_to_water():
    blocks = area(GEN, range(-3, 3), range(-3, 3))
    heights = GEN.heights(-96, -96, 192, 192)
    sea = heights < GEN.sea_level
    land = ~sea
    shore = land & (np.roll(sea, 1, 0) | np.roll(sea, -1, 0) | np.roll(sea, 1, 1) | np.roll(sea, -1, 1))
    shore[[0, -1], :] = shore[:, [0, -1]] = False
    tops = blocks[np.arange(192)[:, None], heights - 1, np.arange(192)[None, :]]
    assert shore.any() and (tops[shore] == SAND).mean() > 0.8


@pytest.mark.parametrize("kwargs", [{"sea_level": 2}, {"tree_density": 2.0}, {"cave_amount": -1}])
def test_bad_settings_raise(kwargs):
    with pytest.raises(ValueError):
        TerrainGenerator(**kwargs)
