from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import EMISSION, OPAQUE, block_id, get_block


def test_required_blocks_have_their_properties():
    assert block_id("air") == 0
    expected = {
        "stone": (True, 0),
        "dirt": (True, 0),
        "grass": (True, 0),
        "sand": (True, 0),
        "snow": (True, 0),
        "water": (False, 0),
        "wood": (True, 0),
        "leaves": (False, 0),
        "torch": (False, 14),
        "glowstone": (True, 15),
    }
    for name, (opaque, emission) in expected.items():
        block = get_block(name)
        assert block.name == name
        assert (block.opaque, block.emission) == (opaque, emission)
        assert OPAQUE[block.id] == opaque and EMISSION[block.id] == emission
        assert get_block(block.id) is block
        assert len(block.color) == 3


def test_ids_are_distinct():
    ids = [b.id for b in BUILTIN.blocks()]
    assert ids == list(range(len(ids)))


@pytest.mark.parametrize("key", ["obsidian", "", -1, 999, 2.0, None, True])
def test_unknown_block_raises(key):
    with pytest.raises(ValueError):
        get_block(key)


def test_unknown_name_raises():
    with pytest.raises(ValueError, match="obsidian"):
        block_id("obsidian")


def test_numpy_ids_accepted():
    assert get_block(np.uint8(1)).name == "stone"


# ------------------------------------------------------------------ palettes
from voxedit.blocks import BUILTIN, Palette  # noqa: E402


def test_a_palette_starts_with_the_built_in_blocks():
    palette = Palette()
    assert [b.name for b in palette] == [b.name for b in BUILTIN.blocks()]
    assert [b.id for b in palette] == list(range(len(palette)))
    assert palette["stone"] == get_block("stone") and palette[block_id("lava")].emission == 15
    assert len(palette) == 16 and palette.free == 240
    np.testing.assert_array_equal(palette.opaque, OPAQUE)
    np.testing.assert_array_equal(palette.emission, EMISSION)


def test_add_takes_rgb_or_rgba_and_names_by_hex():
    palette = Palette()
    red = palette.add((255, 0, 0))
    assert palette[red].name == "#ff0000" and palette[red].opaque and not palette[red].see_through
    tint = palette.add((0, 128, 255, 128))
    block = palette[tint]
    assert block.name == "#0080ff80" and block.rgba == (0, 128, 255, 128)
    assert not block.opaque and block.see_through and block.alpha == 128 / 255
    again = palette.add((255, 0, 0))  # the same colour twice is two entries, the second name numbered
    assert again != red and palette[again].name == "#ff0000 2"
    lamp = palette.add((255, 240, 200), "lamp", emission=12)
    assert palette["lamp"].id == lamp and palette.emission[lamp] == 12 and palette.opaque[lamp] == 1
    leaf = palette.add((20, 90, 20), opaque=False)
    assert not palette[leaf].opaque and not palette[leaf].see_through
    assert palette.alpha[tint] == np.float32(128 / 255) and palette.alpha[red] == 1


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (((256, 0, 0),), {}),
        (((1, 2),), {}),
        (((1.5, 2, 3),), {}),
        (("red",), {}),
        (((1, 2, 3, 0),), {}),
        (((1, 2, 3),), {"name": "stone"}),
        (((1, 2, 3),), {"name": ""}),
        (((1, 2, 3),), {"name": " padded"}),
        (((1, 2, 3),), {"emission": 16}),
        (((1, 2, 3, 100),), {"opaque": True}),
    ],
)
def test_bad_entries_raise(args, kwargs):
    palette = Palette()
    with pytest.raises(ValueError):
        palette.add(*args, **kwargs)
    assert len(palette) == 16


def test_a_full_palette_raises():
    palette = Palette()
    for i in range(palette.free):
        palette.add((i, 1, 2))
    assert len(palette) == 256 and palette.free == 0
    with pytest.raises(ValueError, match="full"):
        palette.add((1, 2, 3))
    assert palette[255].color == (239, 1, 2)


def test_lookups_of_unknown_entries_raise():
    palette = Palette()
    for key in (16, -1, "obsidian", None, 2.0, True):
        with pytest.raises(ValueError):
            palette[key]
        assert key not in palette
    assert "stone" in palette and 15 in palette


def changes_of(palette):
    heard = []
    palette.events.changed.connect(heard.append)
    return heard


def test_update_tells_colour_changes_from_light_and_mesh_changes():
    palette = Palette()
    glass = palette.add((10, 20, 30, 100))
    heard = changes_of(palette)
    tables = palette.tables
    palette.update("stone", color=(1, 2, 3))
    assert heard[-1].colours_only and heard[-1].ids == {block_id("stone")}
    assert tuple(tables.colors[block_id("stone")]) == (125, 125, 125)  # an old snapshot never changes
    assert tuple(palette.colors[block_id("stone")]) == (1, 2, 3) and palette.revision == 2
    palette.update(glass, color=(10, 20, 30, 200))  # more or less see-through, still blended
    assert heard[-1].colours_only
    palette.update(glass, color=(10, 20, 30, 255))  # leaves the blended pass, and so becomes opaque
    assert heard[-1].passes == {glass} and heard[-1].opacity == {glass} and palette[glass].opaque
    palette.update("water", color=(40, 90, 200))  # RGB keeps the alpha (and the built-in's own value)
    assert heard[-1].colours_only and palette["water"].alpha == get_block("water").alpha
    palette.update("stone", emission=9)
    assert heard[-1].emission == {block_id("stone")} and not heard[-1].opacity
    palette.update("leaves", opaque=True)
    assert heard[-1].opacity == {block_id("leaves")} and not heard[-1].passes
    count = len(heard)
    palette.update("stone", emission=9)  # nothing new: no change
    assert len(heard) == count
    palette.update(glass, name="window")
    assert palette["window"].id == glass and "#0a141e64" not in palette and heard[-1].colours_only
    assert heard[-1].added == set()
    added = palette.add((9, 9, 9))
    assert heard[-1].added == {added} and heard[-1].colours_only


def test_air_and_built_in_names_do_not_change():
    palette = Palette()
    with pytest.raises(ValueError):
        palette.update("air", color=(1, 2, 3))
    with pytest.raises(ValueError):
        palette.update("stone", name="rock")
    with pytest.raises(ValueError):
        palette.update("stone", color=(1, 2, 3, 100), opaque=True)
    with pytest.raises(ValueError):
        palette.update(palette.add((1, 1, 1)), name="stone")


def test_packed_colors_are_the_shader_palette():
    palette = Palette()
    tint = palette.add((0, 128, 255, 64))
    packed = palette.packed_colors()
    assert packed.shape == (256, 4) and packed.dtype == np.float32 and packed.flags.c_contiguous
    np.testing.assert_allclose(packed[:, :3], palette.colors / 255)
    np.testing.assert_allclose(packed[:, 3], palette.alpha)
    assert packed[tint, 3] == np.float32(64 / 255) and packed[block_id("water"), 3] == np.float32(0.62)
    assert (packed[len(palette) :] == [0, 0, 0, 1]).all()
    palette.update(tint, color=(1, 2, 3))
    assert palette.packed_colors()[tint, 0] == np.float32(1 / 255) and packed[tint, 0] == 0


def test_records_round_trip_and_bad_ones_raise():
    palette = Palette()
    palette.add((0, 128, 255, 64), "tint")
    palette.add((255, 200, 0), "lamp", emission=13)
    palette.update("water", color=(1, 2, 3))
    again = Palette.from_records(palette.to_records())
    assert again.blocks() == palette.blocks()
    assert again["water"].alpha == 0.62  # the built-in's own alpha, not its byte's rounding
    good = palette.to_records()
    bad = [
        good[:3] + [dict(good[3], name="rock")] + good[4:],  # a built-in renamed
        good + [dict(good[-1])],  # a name twice
        [dict(good[0], color=[0, 0, 0, 255], opaque=True)] + good[1:],  # air changed
        good[:5] + [dict(good[5], color=[1, 2, 3])] + good[6:],
        good[:5] + [dict(good[5], emission=99)] + good[6:],
        good[:5] + [dict(good[5], opaque=1)] + good[6:],
        good[:5] + [dict(good[5], extra=1)] + good[6:],
        good[:5] + ["stone"] + good[6:],
        good * 20,
        [],
        "palette",
    ]
    for records in bad:
        with pytest.raises(ValueError):
            Palette.from_records(records)


def test_the_built_in_palette_does_not_change():
    with pytest.raises(ValueError):
        BUILTIN.add((1, 2, 3))
    with pytest.raises(ValueError):
        BUILTIN.update("stone", color=(1, 2, 3))
    assert [b.id for b in BUILTIN.blocks()] == list(range(len(BUILTIN)))
    assert not OPAQUE.flags.writeable


def test_find_and_nearest():
    palette = Palette()
    assert palette.find((125, 125, 125)) == block_id("stone")
    assert palette.find((255, 200, 80), emission=14) == block_id("torch")  # either opacity by default
    assert palette.find((255, 200, 80), emission=14, opaque=True) is None
    assert palette.find((125, 125, 125, 254)) is None
    assert palette.nearest((120, 120, 121)) == block_id("stone")
    assert palette.nearest((255, 205, 85), plain=True) != block_id("torch")


def test_a_removed_entry_frees_its_id_for_the_next_colour():
    palette = Palette()
    heard = []
    palette.events.changed.connect(heard.append)
    red, green, blue = (palette.add(c) for c in ((200, 0, 0), (0, 200, 0), (0, 0, 200)))
    removed = palette.remove(green)
    assert removed.name == "#00c800" and green not in palette and "#00c800" not in palette
    assert [b.id for b in palette] == [*range(16), red, blue] and len(palette) == blue + 1
    assert palette.free == 256 - 18 and palette.colors[green].tolist() == [0, 0, 0]
    assert heard[-1].removed == {green} and heard[-1].colours_only  # no voxel holds it: nothing to relight
    assert palette.add((9, 9, 9)) == green  # the lowest free id
    palette.remove(blue)
    assert len(palette) == blue  # no free ids at the end
    with pytest.raises(ValueError, match="built-in"):
        palette.remove("stone")
    with pytest.raises(ValueError, match="unknown block id"):
        palette[blue]


def test_restore_puts_entries_back_exactly_as_one_change():
    palette = Palette()
    red = palette.add((200, 0, 0), "red")
    glow = palette.add((250, 250, 0), "glow", emission=9)
    before = {red: palette[red], glow: palette[glow]}
    palette.update("red", color=(10, 10, 10), name="black")
    palette.remove(glow)
    heard = []
    palette.events.changed.connect(heard.append)
    palette.restore(before)
    assert palette.blocks()[16:] == (before[red], before[glow]) and len(heard) == 1
    assert heard[0].emission == frozenset() and heard[0].added == {glow}
    with pytest.raises(ValueError, match="built-in"):
        palette.restore({block_id("stone"): None})
    with pytest.raises(ValueError, match="cannot go back"):
        palette.restore({glow: replace(before[red], id=glow)})  # "red" is taken by id red
    assert palette.blocks()[16:] == (before[red], before[glow])  # a refused restore changes nothing


def test_records_keep_free_ids():
    palette = Palette()
    ids = [palette.add((i, 0, 0)) for i in range(1, 4)]
    palette.remove(ids[1])
    records = palette.to_records()
    assert records[ids[1]] is None and len(records) == ids[2] + 1
    back = Palette.from_records(records)
    assert back.blocks() == palette.blocks() and ids[1] not in back
    with pytest.raises(ValueError):
        Palette.from_records([None, *records[1:]])  # air is no free id
    with pytest.raises(ValueError):
        Palette.from_records(records[:3] + [None] + records[4:])  # nor is a built-in block
