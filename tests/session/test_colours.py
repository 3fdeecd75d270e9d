"""The session's colours: palette edits as undo steps, the dock's order, palette files, the eyedropper."""

import colorsys
from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.edit import Box, Selection
from voxedit.session import EditorSession, MemoryStore, Preferences
from voxedit.vox import write_vox
from voxedit.world import World

from .test_selecting import floor_session, ray_down

STONE = block_id("stone")


def colourful_vox(path, colours: int = 12):
    """A .vox file of a 6³ model in `colours` colours of its own, written with the project's writer."""
    voxels = (np.arange(6**3).reshape(6, 6, 6) % colours + 1).astype(np.uint8)
    palette = np.zeros((256, 4), np.uint8)
    palette[1 : colours + 1] = [(20 * i + 7, 250 - 17 * i, 90 + 3 * i, 255) for i in range(colours)]
    write_vox(path, voxels, palette)
    return path


def test_add_edit_delete_are_one_undo_step_each_and_the_brush_follows():
    s = floor_session()
    s.tools.brush = replace(s.tools.brush, radius=0)
    heard = []
    s.events.palette_changed.connect(heard.append)
    red = s.colours.add((200, 20, 20), "red")
    assert s.tools.brush.block == red and s.history.steps[-1].text == "Add colour red" and heard[-1].added == {red}
    s.apply(s.tools.brush.brush(), (3, 11, 3))
    s.colours.edit(red, color=(220, 0, 0), emission=7)
    assert s.history.steps[-1].text == "Edit colour red" and s.world.blocklight(3, 12, 3) == 6
    s.history.undo()
    assert s.palette[red].color == (200, 20, 20) and s.world.blocklight(3, 12, 3) == 0
    with pytest.raises(ValueError, match="say which colour"):
        s.colours.delete(red)
    assert s.colours.in_use(red)
    s.colours.delete(red, "brick")
    assert s.history.steps[-1].text == "Delete colour red" and s.tools.brush.block == block_id("brick")
    assert red not in s.palette and s.world.get_voxel(3, 11, 3) == block_id("brick")
    s.history.undo()  # the colour comes back, and the brush that painted with it takes it up again
    assert s.palette[red].name == "red" and s.world.get_voxel(3, 11, 3) == red and s.tools.brush.block == red
    s.history.redo()
    assert s.tools.brush.block == block_id("brick")
    s.history.undo()
    steps = len(s.history.steps)
    s.history.undo()
    s.history.undo()  # the brush dab, then the colour itself: the brush goes back to what it had before
    assert red not in s.palette and s.tools.brush.block == STONE and len(s.history.steps) == steps


def test_undoing_an_added_colour_gives_back_the_block_the_brush_had():
    s = floor_session()
    s.set_block("grass")
    pink = s.colours.add((255, 0, 255))
    assert s.tools.brush.block == pink
    s.history.undo()
    assert pink not in s.palette and s.tools.brush.block == block_id("grass")
    s.history.redo()
    assert s.tools.brush.block == pink and s.palette[pink].rgba == (255, 0, 255, 255)


def test_the_dock_order_by_hue_puts_greys_last_and_keys_follow_it():
    s = EditorSession(World())
    blue, red, grey = s.colours.add((0, 0, 255)), s.colours.add((255, 0, 0)), s.colours.add((128, 128, 128))
    assert s.colours.swatch_ids()[-3:] == [blue, red, grey]
    s.colours.sort = "hue"
    order = s.colours.swatch_ids()
    assert order.index(red) < order.index(blue) < order.index(grey)
    hsv = [colorsys.rgb_to_hsv(*(c / 255 for c in s.palette[i].color)) for i in order]
    greys = [i for i, (_, saturation, _) in zip(order, hsv) if saturation < 0.12]
    assert set(greys) == {STONE, block_id("snow"), block_id("gravel"), grey}
    assert order[-len(greys) :] == greys  # after every colour, dark to light
    assert [v for _, _, v in hsv[-len(greys) :]] == sorted(v for _, _, v in hsv[-len(greys) :])
    hues = [round(h * 36) for h, _, _ in hsv[: -len(greys)]]
    assert hues == sorted(hues)
    store = MemoryStore()
    s.preferences().save(store)
    assert Preferences.load(store).palette_sort == "hue"
    with pytest.raises(ValueError):
        s.colours.sort = "random"


def test_importing_a_palette_adds_what_is_missing_as_one_step_and_says_so(tmp_path):
    lines = "".join(f"{i} {255 - i} 100 colour {i}\n" for i in range(250))
    (tmp_path / "big.gpl").write_text("GIMP Palette\n" + lines)
    s = EditorSession(World())
    s.colours.add((0, 255, 100))  # the file's first colour is there already
    message = s.colours.import_palette(tmp_path / "big.gpl")
    assert s.palette.free == 0 and s.history.steps[-1].text == "Import palette big.gpl"
    assert message == "big.gpl: 239 of 250 colours added, 1 already in the palette, 10 left out: the palette is full"
    assert s.palette["colour 1"].color == (1, 254, 100)  # the file's names come along
    s.history.undo()
    assert s.palette.free == 239


def test_eyedropper_takes_the_block_under_the_cursor_and_hands_back_the_tool():
    s = floor_session()
    s.world.set_voxel(5, 11, 5, "lava")
    s.tools.name = "fill"
    s.tools.name = "eyedropper"
    s.tool.press(ray_down(5, 5))
    assert s.tools.brush.block == block_id("lava") and s.tools.name == "fill"
    assert s.colours.pick(ray_down(9, 9)) == STONE and s.tools.brush.block == STONE
    assert s.colours.pick((np.array([0.5, 60, 0.5]), np.array([0.0, 1.0, 0.0]))) is None  # sky: nothing changes
    assert s.tools.brush.block == STONE


def test_undoing_an_import_or_a_paste_takes_the_colours_it_added_too(tmp_path):
    s = EditorSession(World())
    start = len(s.palette)
    result = s.import_vox(colourful_vox(tmp_path / "model.vox"), (0, 40, 0))
    assert len(result.added) == 12 and len(s.palette) == start + len(result.added)
    s.history.undo()
    assert len(s.palette) == start and not s.world.get_region((0, 40, 0), (40, 80, 40)).any()
    s.history.redo()
    clip = s.copy(Selection(Box((0, 40, 0), (40, 80, 40))))
    other = EditorSession(World())
    other.paste(clip, (0, 40, 0))
    assert len(other.palette) == start + len(result.added)
    other.history.undo()
    assert len(other.palette) == start


def test_a_new_world_never_leaves_the_tools_on_an_entry_it_lacks():
    s = EditorSession(World())
    red = s.colours.add((200, 0, 0))
    s.colours.add((250, 240, 200), "lamp", emission=11)
    s.tools.light = replace(s.tools.light, block=s.palette.id_of("lamp"))
    s.set_block(red)
    s.new_canvas()
    assert s.tools.brush.block == STONE and s.tools.light.block == block_id("torch")
    s.preferences()  # the brush's block is an entry of this world: the preferences can be written


def test_the_light_tool_places_nothing_when_no_entry_gives_off_light():
    s = floor_session()
    for name in ("torch", "glowstone", "lava"):
        s.colours.edit(name, emission=0)
    assert s.tools.light.block is None and s.colours.emitters() == []
    heard = []
    s.events.message.connect(heard.append)
    s.tools.name = "light"
    s.tool.press(ray_down(4, 4))
    s.tool.release()
    assert s.world.get_voxel(4, 11, 4) == 0 and "gives off light" in heard[-1]
    s.history.undo()
    assert s.tools.light.block == block_id("lava")  # an emitter again (the last one made dark comes back first)


def test_the_eyedropper_shows_no_preview_where_there_is_nothing_to_take():
    s = EditorSession(World())
    s.new_canvas()
    s.tools.name = "eyedropper"
    s.tool.hover(ray_down(3, 3))  # the ground grid of the empty canvas
    assert s.view.render.preview is None
    s.world.set_voxel(3, 0, 3, "dirt")
    s.tool.hover(ray_down(3, 3))
    assert s.view.render.preview[:3] == (3, 0, 3)


def test_the_eyedropper_chosen_while_pasting_hands_back_to_the_brush():
    s = floor_session()
    s.select(Selection(Box((0, 10, 0), (2, 11, 2))))
    s.copy()
    s.start_paste()
    s.tools.name = "eyedropper"
    s.tool.press(ray_down(9, 9))
    assert s.tools.name == "brush"


def test_a_renderer_attached_twice_hears_each_palette_change_once_and_checks_its_shape():
    from voxedit.render import NullRenderer

    session, renderer, writes = EditorSession(World()), NullRenderer(), []
    real = renderer.set_palette
    renderer.set_palette = lambda colors: (writes.append(1), real(colors))
    session.feed.attach(renderer)
    session.feed.attach(renderer)
    writes.clear()
    red = session.colours.add((250, 0, 0))
    assert writes == [1] and renderer.palette[red].tolist() == pytest.approx([250 / 255, 0, 0, 1])
    with pytest.raises(ValueError, match="256, 4"):
        real(np.zeros((3, 4)))
