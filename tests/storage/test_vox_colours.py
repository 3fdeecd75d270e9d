"""Exact .vox colours: import gives every colour an entry, export gives every voxel its RGBA back."""

from pathlib import Path

import numpy as np
import pytest

from tests.session.test_colours import colourful_vox
from voxedit.blocks import block_id
from voxedit.storage import ImportResult, export_vox, import_vox
from voxedit.storage.models import file_colours, merge_indices, nearest_blocks
from voxedit.vox import read_vox, write_vox
from voxedit.world import World

SHARED_VOX = Path(__file__).resolve().parents[3] / "shared" / "data" / "vox"
REAL_FILES = sorted(SHARED_VOX.glob("*.vox"))


def voxel_colours(path) -> dict:
    """(position from the scene's lowest corner) -> (RGBA, emission) of every voxel a file shows."""
    models = read_vox(path)
    _, indices = merge_indices(models)
    colours = file_colours(models[0].palette, models[0].materials)
    return {tuple(int(v) for v in p): colours[indices[tuple(p)]] for p in np.argwhere(indices)}


def round_trip(world: World, path, tmp_path, at=(3, 40, -7)) -> tuple[ImportResult, dict]:
    result = import_vox(world, path, at)
    _, indices = merge_indices(read_vox(path))
    export_vox(world, tmp_path / "back.vox", at, tuple(a + s for a, s in zip(at, indices.shape)))
    return result, voxel_colours(tmp_path / "back.vox")


@pytest.mark.parametrize("path", REAL_FILES, ids=lambda p: p.name)
def test_real_files_come_back_with_every_voxel_and_colour(path, tmp_path):
    world = World()
    result, back = round_trip(world, path, tmp_path)
    original = voxel_colours(path)
    assert back == original and len(original) == result.edit.changed
    assert not result.merged and len(result.added) == len({c.rgba for c in original.values()})
    for position, colour in original.items():  # and the world itself holds those colours
        block = world.palette[world.get_voxel(*np.add((3, 40, -7), position))]
        assert block.rgba == colour.rgba


@pytest.fixture
def knight(tmp_path) -> Path:
    """MagicaVoxel's chr_knight.vox where it lies beside the checkout (CI), else a stand-in of 12 colours
    written with the project's writer (a fresh clone)."""
    real = SHARED_VOX / "chr_knight.vox"
    return real if real.is_file() else colourful_vox(tmp_path / "knight.vox")


def test_a_second_import_reuses_the_entries_of_the_first(knight):
    world = World()
    first = import_vox(world, knight, (0, 10, 0))
    second = import_vox(world, knight, (40, 10, 0))
    assert first.added and second.added == () and second.merged == {}
    np.testing.assert_array_equal(
        world.get_region((0, 10, 0), (20, 31, 20)), world.get_region((40, 10, 0), (60, 31, 20))
    )


def hand_made(path, colours, materials=None, shape=(16, 16, 16)) -> Path:
    """A file of one model whose first voxels (along z, then y, then x) use `colours` in turn (RGBA rows:
    palette index i + 1 for row i)."""
    palette = np.zeros((256, 4), np.uint8)
    palette[1 : len(colours) + 1] = colours
    voxels = np.zeros(shape, np.uint8)
    flat = voxels.reshape(-1)
    flat[: len(colours)] = np.arange(1, len(colours) + 1)
    write_vox(path, voxels, palette, materials)
    return path


def test_hand_made_colours_with_materials_map_both_ways(tmp_path):
    rgba = [(200, 20, 20, 255), (20, 200, 220, 255), (250, 240, 120, 255), (40, 40, 40, 90), (125, 125, 125, 255)]
    materials = {
        2: {"_type": "_glass", "_trans": "0.25", "_rough": "0.1"},
        3: {"_type": "_emit", "_emit": "0.8", "_flux": "1"},
        5: {"_type": "_diffuse"},
    }
    path = hand_made(tmp_path / "m.vox", rgba, materials)
    world = World()
    result, back = round_trip(world, path, tmp_path)
    glass, lamp, tint, grey = (world.palette[int(world.get_voxel(3, 40, -7 + i))] for i in (1, 2, 3, 4))
    assert glass.see_through and not glass.opaque and glass.rgba == (20, 200, 220, 191)
    assert lamp.emission == 12 and lamp.opaque
    assert tint.rgba == (40, 40, 40, 90) and tint.see_through
    assert grey.id == block_id("stone")  # an equal colour already in the palette is reused
    assert len(result.added) == 4
    assert back == voxel_colours(path)
    written = read_vox(tmp_path / "back.vox")[0].materials
    assert written[glass.id]["_type"] == "_glass" and written[lamp.id] == {
        "_type": "_emit",
        "_emit": "0.8",
        "_flux": "0",
    }
    assert written[tint.id]["_type"] == "_glass" and block_id("stone") not in written


def test_an_export_of_our_own_entries_writes_matl_and_reads_back(tmp_path):
    world = World()
    ids = [
        world.palette.add((250, 200, 100), emission=7),
        world.palette.add((10, 20, 30, 100)),
        block_id("torch"),
        block_id("water"),
    ]
    for i, block in enumerate(ids):
        world.set_voxel(i, 5, 0, block)
    export_vox(world, tmp_path / "own.vox", (0, 5, 0), (4, 6, 1))
    back = World()
    result = import_vox(back, tmp_path / "own.vox", (0, 5, 0))
    for i, block in enumerate(ids):
        a, b = world.palette[block], back.palette[back.get_voxel(i, 5, 0)]
        assert (a.rgba, a.emission, a.see_through) == (b.rgba, b.emission, b.see_through)
    assert back.get_voxel(2, 5, 0) == block_id("torch")  # equal colour and emission: the built-in torch
    assert back.get_voxel(3, 5, 0) == block_id("water")
    assert len(result.added) == 2


def test_more_colours_than_free_entries_merge_the_least_used_and_say_so(tmp_path):
    rgba = [(i, 255 - i, (7 * i) % 256, 255) for i in range(255)]
    path = hand_made(tmp_path / "many.vox", rgba, shape=(32, 16, 16))
    world = World()
    result = import_vox(world, path, (0, 10, 0))
    assert len(world.palette) == 256 and len(result.added) == 240
    assert len(result.merged) == 15 and result.message and "15 colours" in result.message
    merged = set(result.merged)
    assert merged == {c for c in rgba[240:]}  # all used once: the last indices wait
    for colour, taken in result.merged.items():
        assert taken == world.palette.nearest(colour)
    again = import_vox(world, path, (0, 40, 0))  # a full palette: nothing added, nothing more merged
    assert again.added == () and set(again.merged) == merged
    assert ImportResult(result.edit).message is None


def test_the_most_used_colours_get_entries_first(tmp_path):
    world = World()
    while world.palette.free > 1:
        world.palette.add((0, 0, world.palette.free))
    palette = np.zeros((256, 4), np.uint8)
    palette[1], palette[2] = (250, 0, 0, 255), (0, 250, 0, 255)
    voxels = np.zeros((4, 4, 4), np.uint8)
    voxels[0, 0, 0] = 1
    voxels[1:, :, :] = 2
    write_vox(tmp_path / "two.vox", voxels, palette)
    result = import_vox(world, tmp_path / "two.vox", (0, 0, 0))
    assert world.palette[result.added[0]].color == (0, 250, 0) and list(result.merged) == [(250, 0, 0, 255)]


def test_nearest_colours_keep_the_palette_as_it_was(knight):
    world = World()
    result = import_vox(world, knight, (0, 10, 0), colours="nearest")
    assert len(world.palette) == 16 and result.added == () and not result.merged
    models = read_vox(knight)
    _, indices = merge_indices(models)
    expected = nearest_blocks(models[0].palette)[indices]
    placed = world.get_region((0, 10, 0), tuple(np.add((0, 10, 0), indices.shape)))
    np.testing.assert_array_equal(placed[indices != 0], expected[indices != 0])
    with pytest.raises(ValueError):
        import_vox(world, knight, (0, 10, 0), colours="closest")


def test_masked_out_cells_are_written_empty(tmp_path):
    world = World()
    red = world.palette.add((200, 0, 0))
    world.set_region((0, 0, 0), np.full((3, 2, 2), red, np.uint8))
    mask = np.zeros((3, 2, 2), bool)
    mask[1] = True
    export_vox(world, tmp_path / "masked.vox", (0, 0, 0), (3, 2, 2), mask=mask)
    model = read_vox(tmp_path / "masked.vox")[0]
    np.testing.assert_array_equal(model.voxels != 0, mask)
    with pytest.raises(ValueError):
        export_vox(world, tmp_path / "bad.vox", (0, 0, 0), (3, 2, 2), mask=np.ones((2, 2, 2), bool))


@pytest.mark.parametrize("seed", range(4))
def test_random_hand_made_files_round_trip(seed, tmp_path):
    rng = np.random.default_rng(seed)
    rgba = np.concatenate([rng.integers(0, 256, (60, 3)), rng.choice([255, 255, 255, 80], (60, 1))], axis=1)
    materials = {int(i): {"_type": "_emit", "_emit": f"{rng.random():.3f}"} for i in rng.choice(60, 5) + 1}
    path = hand_made(tmp_path / "r.vox", rgba.astype(np.uint8), materials)
    _, back = round_trip(World(), path, tmp_path)
    assert back == voxel_colours(path)


def test_a_box_wider_than_256_is_several_models_placed_by_a_scene_graph(tmp_path):
    world = World()
    rng = np.random.default_rng(5)
    ids = [world.palette.add(tuple(int(c) for c in rng.integers(0, 256, 3))) for _ in range(5)]
    lo, hi = (-40, 30, 7), (-40 + 300, 50, 7 + 520)
    cells = rng.choice([0] * 20 + ids, (300, 20, 520)).astype(np.uint8)
    cells[0, 0, 0] = cells[-1, -1, -1] = ids[0]  # the corners are set: the scene's box is the whole box
    world.set_region(lo, cells)
    mask = rng.random(cells.shape) < 0.9
    export_vox(world, tmp_path / "wide.vox", lo, hi, mask | (cells == ids[0]))
    models = read_vox(tmp_path / "wide.vox")
    assert len(models) == 2 * 3 and max(max(m.voxels.shape) for m in models) == 256
    back = World()
    import_vox(back, tmp_path / "wide.vox", lo)
    expected = np.where(mask | (cells == ids[0]), cells, 0)
    got = back.get_region(lo, hi)
    np.testing.assert_array_equal(got != 0, expected != 0)
    np.testing.assert_array_equal(rgba_of(back)[got], rgba_of(world)[expected])  # every voxel, where it was


def rgba_of(world: World) -> np.ndarray:
    """RGBA by id, (0, 0, 0, 0) for air and unused ids."""
    table = np.zeros((256, 4), np.uint8)
    for block in world.palette.blocks()[1:]:
        table[block.id] = block.rgba
    return table
