"""Selections, the clipboard, the selection and paste tools, the camera and the canvas, through the session."""

from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.edit import Box, Selection
from voxedit.session import EditorSession
from voxedit.world import World

STONE, DIRT = block_id("stone"), block_id("dirt")


def floor_session() -> EditorSession:
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    return EditorSession(world=world)


def ray_down(x, z, y=60.0):
    return np.array([x + 0.5, y, z + 0.5]), np.array([0.0, -1.0, 0.0])


def ray_from(origin, target):
    origin, target = np.asarray(origin, float), np.asarray(target, float)
    return origin, (target - origin) / np.linalg.norm(target - origin)


def test_the_session_operations_are_the_api_recorded_in_the_history():
    s = floor_session()
    s.select(Selection(Box((2, 10, 2), (6, 11, 6))))
    clip = s.copy()
    assert s.clipboard is clip and (clip.voxels == STONE).all()
    s.fill_selection(block="dirt")
    s.replace_in_selection(None, "dirt", "glass")
    s.move(offset=(10, 0, 0))
    assert s.selection.box == Box((12, 10, 2), (16, 11, 6))
    assert s.world.get_voxel(13, 10, 3) == block_id("glass") and s.world.get_voxel(3, 10, 3) == 0
    s.paste(clip, (2, 10, 2), "replace")
    s.cut()
    s.delete(Selection(Box((20, 10, 20), (22, 11, 22))))
    assert [step.text for step in s.history.steps] == ["Fill selection", "Replace", "Move", "Paste", "Cut", "Delete"]
    while s.history.undo():
        pass
    assert (s.world.get_region((0, 10, 0), (32, 11, 32)) == STONE).all()
    with pytest.raises(ValueError, match="nothing is selected"):
        s.deselect() or s.copy()


def test_the_selection_tool_draws_a_base_on_a_face_then_a_height():
    s = floor_session()
    s.tools.name = "select"
    tool = s.tool
    tool.press(ray_down(3, 4))
    tool.drag(ray_down(8, 9))
    tool.release()
    assert s.selection.box == Box((3, 10, 4), (9, 11, 10))  # the base: the floor's layer under the face
    eye = (6.0, 14.0, 40.0)  # beside the base, looking at the line up from its centre
    tool.press(ray_from(eye, (6.0, 11.0, 7.0)))
    tool.drag(ray_from(eye, (6.0, 15.0, 7.0)))
    tool.release()
    assert s.selection.box == Box((3, 10, 4), (9, 15, 10))  # raised 4 cells above the floor's layer


def test_ctrl_adds_to_the_selection_and_the_wand_selects_a_body():
    s = floor_session()
    s.world.set_region((0, 11, 0), np.full((2, 1, 2), DIRT, np.uint8))
    s.tools.name = "select"
    for x in (1, 20):
        s.tool.press(ray_down(x, 20), () if x == 1 else ("ctrl",))
        s.tool.release()
        s.tool.press(ray_down(x, 20))  # the height step: a click keeps one layer
        s.tool.release()
    assert s.selection.count == 2 and s.selection.box == Box((1, 10, 20), (21, 11, 21))
    s.tools.selection_shape = "wand"
    s.tool.press(ray_down(0, 0))
    s.tool.release()
    assert s.selection.count == 4 and s.selection.box == Box((0, 11, 0), (2, 12, 2))


def test_the_paste_tool_rests_the_clip_on_the_face_under_the_cursor_and_turns_it():
    s = floor_session()
    s.set_clipboard(None)
    seen = []
    s.events.paste_preview_changed.connect(lambda clip, at: seen.append(at))
    s.select(Selection(Box((0, 10, 0), (3, 11, 1))))
    s.copy()
    s.start_paste()
    tool = s.tool
    tool.hover(ray_down(10, 10))
    assert seen[-1] == (9, 11, 10)  # centred on the cell above the floor, resting on it
    tool.turn(1)
    assert tool.clip.shape == (1, 1, 3)
    tool.press(ray_down(10, 10))
    assert s.tools.name == "brush" and seen[-1] is None
    assert (s.world.get_region((10, 11, 9), (11, 12, 12)) == STONE).all() and s.history.steps[-1].text == "Paste"


def test_an_empty_canvas_adds_the_first_voxel_on_its_grid_in_orbit_mode():
    s = EditorSession(world=World())
    s.new_canvas((16, 16, 16), ground=20)
    assert s.view.camera_mode == "orbit" and s.canvas.ground == 20 and s.document.metadata["canvas"]
    s.tools.brush = replace(s.tools.brush, radius=0)
    s.tool.press(ray_down(3, 3))
    s.tool.release()
    assert s.world.get_voxel(3, 20, 3) == STONE


def test_orbit_pan_zoom_frame_and_home():
    s = floor_session()
    start = s.view.camera
    pivot = np.array([16.0, 10.0, 16.0])
    s.view.camera = Camera(x=16, y=30, z=40, pitch=-30)
    distance = np.linalg.norm(s.view.camera.position - pivot)
    s.view.camera = s.view.camera.orbited(pivot, 90, 0)
    assert np.linalg.norm(s.view.camera.position - pivot) == pytest.approx(distance)
    s.view.camera = s.view.camera.zoomed(pivot, 0.5)
    assert np.linalg.norm(s.view.camera.position - pivot) == pytest.approx(distance / 2)
    s.select(Selection(Box((0, 10, 0), (32, 11, 32))))
    s.frame()
    direction = np.asarray(s.selection.box.centre) - s.view.camera.position
    assert np.allclose(direction / np.linalg.norm(direction), s.view.camera.forward(), atol=1e-6)
    s.home()
    assert s.view.camera == start


def test_horizontal_flight_keeps_the_height():
    camera = Camera(y=50.0, pitch=-60.0)
    assert camera.moved(10, 0, 0, horizontal=True).y == 50.0 and camera.moved(10, 0, 0).y < 45.0


def test_tab_cycles_the_brush_modes_and_the_preview_is_tinted_by_mode():
    s = floor_session()
    tints = []
    for _ in range(3):
        s.tool.hover(ray_down(5, 5))
        tints.append(s.view.render.preview[5])
        s.tools.next_brush_mode()
    assert s.tools.brush.mode == "add" and len(set(tints)) == 3
    assert tints[2] == tuple(c / 255 for c in (125, 125, 125))  # paint: the block's own colour


@pytest.mark.parametrize("ground", [0, 20])
def test_on_an_empty_canvas_a_box_selects_the_grids_layer_and_fill_and_the_wand_take_nothing(ground):
    s = EditorSession(world=World())
    s.new_canvas((16, 16, 16), ground=ground)
    s.tools.name = "select"  # at ground 0 the cell under the grid is below the world: this raised
    s.tool.press(ray_down(3, 3))
    s.tool.drag(ray_down(6, 5))
    s.tool.release()
    assert s.selection.box == Box((3, ground, 3), (7, ground + 1, 6))
    s.tools.name = "fill"  # at ground 20 this flooded the air under the grid
    s.tool.press(ray_down(3, 3))
    s.tool.release()
    assert not s.world.get_region((-70, 0, -70), (70, 40, 70)).any() and len(s.history.steps) == 0
    s.tools.name = "select"
    s.tools.selection_shape = "wand"
    s.tool.press(ray_down(9, 9))  # the grid is no body of blocks: the selection stays
    assert s.selection.box == Box((3, ground, 3), (7, ground + 1, 6))


def test_a_base_dragged_down_a_side_face_stops_at_the_bottom_of_the_world():
    world = World()
    world.set_region((0, 0, 0), np.full((4, 4, 4), STONE, np.uint8))
    s = EditorSession(world=world)
    s.tools.name = "select"
    s.tool.press(((10.0, 2.5, 2.5), (-1.0, 0.0, 0.0)))  # the +x face of the cube, cell (3, 2, 2)
    s.tool.drag(((10.0, -5.0, 2.5), (-1.0, -0.3, 0.0)))  # the plane x = 4 well below y = 0
    s.tool.release()
    assert s.selection.box == Box((3, 0, 2), (4, 3, 3))
