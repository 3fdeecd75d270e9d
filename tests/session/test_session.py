"""The editor session without Qt or a GPU: the scripting interface, events, preferences and tools."""

import threading
from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.edit import Brush, Fill, FillResult
from voxedit.render import NullRenderer
from voxedit.session import EditorSession, MemoryStore, Preferences
from voxedit.storage import open_world
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

STONE = block_id("stone")


def floor_world() -> World:
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    return world


def test_the_readme_script_edits_a_saved_world_without_qt(tmp_path):
    path = tmp_path / "castle.voxw"
    first = EditorSession(world=floor_world())
    first.save(path)
    first.close()  # it held the file's lock: one editor per file
    s = EditorSession.open(path)
    edit = s.apply(Brush("sphere", 6, "remove", "air"), (10, 10, 4))
    assert edit.changed > 0 and s.world.get_voxel(10, 10, 4) == 0
    s.history.undo()
    assert s.world.get_voxel(10, 10, 4) == STONE
    s.history.redo()
    assert s.modified
    s.save()
    assert not s.modified and open_world(path).get_voxel(10, 10, 4) == 0


def test_a_headless_session_generates_on_demand_and_starts_no_threads():
    threads = threading.active_count()
    s = EditorSession()  # the procedural world of seed 1
    assert s.world.generator == TerrainGenerator(seed=1)
    x, z = int(s.view.camera.x), int(s.view.camera.z)
    assert s.world.get_voxel(x, 1, z) != 0  # generated the first time it is read
    s.apply(Brush("cube", 1, "add", "glowstone"), (x, 200, z))
    assert s.world.blocklight(x, 202, z) == 14
    assert threading.active_count() == threads and s.feed.scheduler is None and s.feed.streamer is None


def test_saving_an_untitled_session_needs_a_path():
    s = EditorSession(world=World())
    with pytest.raises(ValueError, match="needs a path"):
        s.save()


def test_apply_records_any_tool_and_returns_what_it_returns():
    s = EditorSession(world=floor_world())
    result = s.apply(Fill("dirt"), (3, 10, 3))
    assert isinstance(result, FillResult) and result.edit.changed == 32 * 32
    assert [step.text for step in s.history.steps] == ["Fill"]
    s.history.undo()
    assert s.world.get_voxel(3, 10, 3) == STONE


def test_replace_world_is_followed_by_the_renderer_and_the_history():
    s = EditorSession(world=floor_world())
    renderer = NullRenderer()
    s.feed.attach(renderer)
    assert (0, 0, 0) in renderer.meshes
    replaced = []
    s.events.world_replaced.connect(replaced.append)
    s.apply(Brush("cube", 0, "add", "stone"), (1, 11, 1))
    other = World()
    other.set_voxel(100, 5, 100, "stone")
    s.replace_world(other, Camera(x=1.0))
    assert replaced == [other] and s.world is other and s.view.camera.x == 1.0
    assert set(renderer.meshes) == {(3, 0, 3)} and s.history.steps == () and not s.modified
    s.apply(Brush("cube", 0, "add", "stone"), (101, 5, 100))  # the new world's changes are meshed
    assert renderer.meshes[(3, 0, 3)].culled_faces == 10


def test_an_edit_remeshes_only_the_chunks_it_touched():
    s = EditorSession(world=floor_world())
    s.world.set_region((64, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    renderer = NullRenderer()
    s.feed.attach(renderer)
    uploads = renderer.uploads
    s.apply(Brush("cube", 0, "add", "stone"), (5, 11, 5))
    touched = renderer.uploads - uploads
    assert 1 <= touched <= 8 and (2, 0, 0) in renderer.meshes


def test_events_tell_the_title_the_tool_and_the_brush():
    s = EditorSession(world=floor_world())
    heard = []
    s.events.document_changed.connect(lambda: heard.append("document"))
    s.tools.events.name.connect(heard.append)
    s.tools.events.brush.connect(lambda brush: heard.append(brush.radius))
    s.apply(Brush("cube", 0, "add", "stone"), (1, 11, 1))
    s.tools.name = "fill"
    s.tools.brush = replace(s.tools.brush, radius=5)
    assert heard == ["document", "fill", 5]
    with pytest.raises(ValueError):
        s.tools.brush = replace(s.tools.brush, radius=99)
    assert s.tools.brush.radius == 5


def test_preferences_written_and_read_back_are_the_same():
    s = EditorSession(world=World())
    prefs = Preferences(
        render_distance=12, mouse_sensitivity=0.4, invert_y=True, fov=85.0, ao=False, overlay="light",
        wireframe=True, chunk_borders=True, brush_shape="cube", brush_mode="paint", brush_radius=6,
        block="brick", history_budget_mib=128,
    )  # fmt: skip
    s.apply_preferences(prefs)
    store = MemoryStore()
    s.preferences().save(store)
    assert Preferences.load(store) == prefs
    again = EditorSession(world=World())
    again.apply_preferences(Preferences.load(store))
    assert again.preferences() == prefs and again.view.render.fog_chunks == 12


def ray_down(x, z, y=40.0):
    return np.array([x + 0.5, y, z + 0.5]), np.array([0.0, -1.0, 0.0])


def test_a_brush_stroke_with_rays_is_one_undo_step_and_esc_takes_it_back():
    s = EditorSession(world=floor_world())
    s.tools.brush = replace(s.tools.brush, radius=0)
    tool = s.tool
    tool.press(ray_down(4, 4))
    for x in range(5, 12):
        tool.drag(ray_down(x, 4))
    tool.release()
    assert len(s.history.steps) == 1
    assert (s.world.get_region((4, 11, 4), (12, 12, 5)) == STONE).all()
    assert not s.world.get_region((0, 12, 0), (32, 40, 32)).any()  # every dab on the floor's surface
    tool.press(ray_down(20, 20))
    tool.drag(ray_down(21, 20))
    tool.abort()
    assert s.world.get_voxel(20, 11, 20) == 0 and len(s.history.steps) == 1


def test_the_hover_preview_shows_where_a_click_would_act():
    s = EditorSession(world=floor_world())
    s.tools.brush = replace(s.tools.brush, radius=3, shape="cube")
    s.tool.hover(ray_down(6, 7))
    assert s.view.render.preview[:5] == (6, 11, 7, 3, "cube")
    s.tools.name = "fill"
    assert s.view.render.preview is None
    s.tool.hover(ray_down(6, 7))
    assert s.view.render.preview[:5] == (6, 10, 7, 0, "cube")


def test_autosave_goes_to_the_app_data_folder_while_untitled_and_recover_brings_it_back(tmp_path):
    s = EditorSession(world=floor_world(), data_dir=tmp_path / "data")
    assert s.files.autosave() is None  # nothing unsaved yet
    s.apply(Brush("cube", 0, "add", "glowstone"), (3, 11, 3))
    path = s.files.autosave()
    assert path == tmp_path / "data" / "untitled.voxw.recovery" and path.exists()
    later = EditorSession(world=World(), data_dir=tmp_path / "data")
    later.files.recover()
    assert later.world.get_voxel(3, 11, 3) == block_id("glowstone") and later.modified


def test_the_mesher_preference_meshes_on_the_gpu_through_the_renderer():
    """With the mesher preference at "gpu" the session's feed queues snapshots for the renderer's mesher on
    the calling thread, which meshes them when the queue runs (the window: a slice each frame); an unknown
    mesher in a settings file falls back to the CPU."""
    world = World()
    world.set_region((0, 0, 0), np.full((4, 4, 4), 1, np.uint8))
    s = EditorSession(world=world)
    renderer = NullRenderer()
    handed = []
    s.feed.events.snapshots_ready.connect(handed.extend)
    s.feed.attach(renderer)
    assert not handed and renderer.meshes[(0, 0, 0)].culled_faces == 6 * 16
    s.apply_preferences(replace(s.preferences(), mesher="gpu"))
    assert s.feed.mesher == "gpu" and s.preferences().mesher == "gpu"
    assert [request.key for request in handed] == [(0, 0, 0)] and s.feed.meshes_pending == 1
    assert s.feed.gpu_queue.run() == 0
    assert len(renderer.meshes[(0, 0, 0)].opaque) == 6 * 16  # culled quads, one per face
    assert Preferences(mesher="quantum").validated().mesher == "cpu"
