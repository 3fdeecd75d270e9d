"""Rendered frames checked for what a person would see (software adapter, off-screen)."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.demo import hills_world
from voxedit.render import NullRenderer
from voxedit.render.renderer import SKY
from voxedit.render_settings import RenderSettings
from voxedit.world import World

from .helpers import brightness, pixel_of, showing

SIZE = (320, 200)
SKY_RGB = np.array(SKY) * 255


@pytest.fixture(scope="module")
def hills():
    return showing(hills_world(radius=1))


def is_sky(pixel) -> bool:
    return bool(np.abs(pixel[:3].astype(float) - SKY_RGB).max() < 12)


def test_sky_above_ground(hills):
    image, stats = hills.render(Camera(x=16, y=75, z=70, yaw=0, pitch=-20), SIZE)
    assert image.shape == (200, 320, 4)
    top, bottom = image[5], image[-5]
    assert all(is_sky(p) for p in top)
    assert not any(is_sky(p) for p in bottom)
    green = bottom[:, 1].astype(int) - bottom[:, 2].astype(int)
    assert (green > 0).mean() > 0.3  # grass on the hills in front
    assert stats.triangles > 0 and stats.draw_calls > 0


def corner_scene() -> World:
    world = World()
    stone = block_id("stone")
    world.set_region((0, 10, 0), np.full((12, 1, 12), stone, np.uint8))  # a floor
    world.set_region((0, 11, 0), np.full((1, 4, 12), stone, np.uint8))  # a wall along x = 0
    return world


def test_inner_corner_is_darker_with_ao_only():
    offscreen = showing(corner_scene())
    camera = Camera(x=8, y=20, z=6, yaw=-90, pitch=-50)
    near_wall, open_floor = (1.08, 11.0, 6.0), (6.0, 11.0, 6.0)
    for ao in (True, False):
        image, _ = offscreen.render(camera, SIZE, RenderSettings(ao=ao))
        dark = brightness(image, *pixel_of(camera, SIZE, near_wall), radius=1)
        lit = brightness(image, *pixel_of(camera, SIZE, open_floor), radius=1)
        if ao:
            assert dark < 0.8 * lit
        else:
            assert abs(dark - lit) < 0.05 * lit


def test_culling_draws_fewer_chunks_for_the_same_image(hills):
    camera = Camera(x=16, y=70, z=40, yaw=0, pitch=-10, fov=60)
    culled, with_culling = hills.render(camera, SIZE, RenderSettings(frustum_culling=True))
    everything, without = hills.render(camera, SIZE, RenderSettings(frustum_culling=False))
    assert with_culling.chunks_culled > 0
    assert with_culling.draw_calls < without.draw_calls
    assert without.chunks_culled == 0
    different = np.abs(culled.astype(int) - everything.astype(int)).max(axis=2) > 3
    assert different.mean() < 0.002


def test_frozen_culling_camera_hides_what_it_does_not_see(hills):
    camera = Camera(x=16, y=70, z=40, yaw=0, pitch=-10)
    behind = Camera(x=16, y=70, z=40, yaw=180, pitch=-10)
    image, stats = hills.render(camera, SIZE, cull_camera=behind)
    normal, normal_stats = hills.render(camera, SIZE)
    assert stats.chunks_visible != normal_stats.chunks_visible
    assert not np.array_equal(image, normal)


def test_quad_overlay_colours_each_merged_quad(hills):
    camera = Camera(x=16, y=75, z=70, yaw=0, pitch=-20)
    plain, _ = hills.render(camera, SIZE)
    quads, _ = hills.render(camera, SIZE, RenderSettings(overlay="quads"))
    ground = slice(120, 200)
    assert np.abs(plain[ground].astype(int) - quads[ground].astype(int)).mean() > 10
    colours = {tuple(p) for p in quads[ground, ::4, :3].reshape(-1, 3)}
    assert len(colours) > 10 * len({tuple(p) for p in plain[ground, ::4, :3].reshape(-1, 3)}) ** 0.5


def test_quad_overlay_fills_a_quad_with_one_colour():
    world = World()
    world.set_region((0, 10, 0), np.full((12, 1, 12), block_id("stone"), np.uint8))  # its top is one quad
    camera = Camera(x=6, y=30, z=6, yaw=0, pitch=-89)
    image, _ = showing(world).render(camera, SIZE, RenderSettings(overlay="quads"))
    centre = image[80:120, 140:180, :3].reshape(-1, 3)
    assert len({tuple(p) for p in centre}) == 1
    assert not is_sky(image[100, 160])


@pytest.mark.parametrize(
    "settings", [RenderSettings(wireframe=True), RenderSettings(chunk_borders=True), RenderSettings(overlay="light")]
)
def test_each_overlay_changes_the_picture(hills, settings):
    camera = Camera(x=16, y=75, z=70, yaw=0, pitch=-20)
    plain, _ = hills.render(camera, SIZE)
    shown, _ = hills.render(camera, SIZE, settings)
    assert (np.abs(plain.astype(int) - shown.astype(int)).max(axis=2) > 20).mean() > 0.01


def test_edit_is_uploaded_and_shows():
    world = corner_scene()
    offscreen = showing(world)
    camera = Camera(x=8, y=20, z=6, yaw=-90, pitch=-50)
    before, stats_before = offscreen.render(camera, SIZE)
    world.set_region((4, 11, 4), np.full((3, 3, 3), block_id("glowstone"), np.uint8))
    after, stats_after = offscreen.render(camera, SIZE)
    row, col = pixel_of(camera, SIZE, (5.5, 14.0, 5.5))
    assert brightness(after, row, col) > brightness(before, row, col) + 20
    assert stats_after.triangles > stats_before.triangles


def test_drawing_leaves_the_callers_camera_alone(hills):
    camera = Camera(x=16, y=75, z=70, yaw=0, pitch=-20, aspect=0.5)
    hills.render(camera, SIZE)
    assert camera.aspect == 0.5


def test_pick_finds_the_surface_under_a_pixel():
    world = World()
    world.set_region((0, 10, 0), np.full((12, 1, 12), block_id("stone"), np.uint8))  # its top is at y = 11
    offscreen = showing(world)
    camera = Camera(x=6, y=30, z=6, yaw=0, pitch=-89)
    offscreen.render(camera, SIZE)
    point = offscreen.renderer.pick(SIZE[0] / 2, SIZE[1] / 2)
    assert point is not None and abs(point[1] - 11.0) < 0.05 and abs(point[0] - 6) < 0.5 and abs(point[2] - 6) < 0.5
    assert offscreen.renderer.pick(2, 2) is None or offscreen.renderer.pick(2, 2)[1] == pytest.approx(11.0, abs=0.05)
    offscreen.render(Camera(x=6, y=30, z=6, yaw=0, pitch=60), SIZE)  # looking up: only sky
    assert offscreen.renderer.pick(SIZE[0] / 2, SIZE[1] / 2) is None


def test_the_null_renderer_counts_a_frame_as_the_renderer_does(hills):
    null = NullRenderer(SIZE)
    hills.session.feed.attach(null)
    camera = Camera(x=16, y=70, z=40, yaw=0, pitch=-10, fov=60)
    _, real = hills.render(camera, SIZE)
    counted = null.draw(None, camera, RenderSettings())
    for field in ("chunks_loaded", "chunks_visible", "chunks_culled", "triangles", "draw_calls", "greedy_triangles"):
        assert getattr(counted, field) == getattr(real, field), field
    assert null.pick(10, 10) is None


def test_a_colour_edit_shows_in_the_next_frame_without_a_remesh():
    world = World()
    offscreen = showing(world)
    session = offscreen.session
    brick = session.colours.add((200, 40, 40), "terracotta")
    world.set_region((0, 10, 0), np.full((16, 1, 16), brick, np.uint8))
    camera = Camera(x=8, y=30, z=8, yaw=0, pitch=-89)
    row, col = pixel_of(camera, SIZE, (8.0, 11.0, 8.0))
    red, _ = offscreen.render(camera, SIZE)  # a brick-red floor seen from above
    r, g, b = red[row, col, :3].astype(int)
    assert r > g + 60 and r > b + 60
    uploads = []
    offscreen.renderer.upload = lambda *args, **kwargs: uploads.append(args)
    session.colours.edit(brick, color=(40, 40, 200))
    blue, _ = offscreen.render(camera, SIZE)
    r, g, b = blue[row, col, :3].astype(int)
    assert b > r + 60 and b > g + 60
    assert uploads == []  # the colours changed on the GPU; no chunk was meshed again
    session.history.undo()
    again, _ = offscreen.render(camera, SIZE)
    np.testing.assert_array_equal(again[row, col], red[row, col])
