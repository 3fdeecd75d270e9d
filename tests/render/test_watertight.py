"""Watertight frames: no sky or sea floor sparkling through the seams between quads (software adapter)."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.render_settings import RenderSettings
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

from .helpers import showing

SIZE = (640, 360)
#: the issue's views: over the sea of seed 7, and low over the hills of seed 1
SEA = (7, Camera(x=60, y=70, z=60, yaw=200, pitch=-50))
LAND = (1, Camera(x=-64, y=66, z=64, yaw=200, pitch=-50))


def isolated_bright(image: np.ndarray, margin: int = 60) -> int:
    """Pixels brighter than all eight of their neighbours by more than `margin` in summed RGB."""
    total = image[:, :, :3].astype(int).sum(axis=2)
    height, width = total.shape
    centre = total[1:-1, 1:-1]
    bright = np.ones(centre.shape, bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy or dx:
                bright &= centre - total[1 + dy : height - 1 + dy, 1 + dx : width - 1 + dx] > margin
    return int(bright.sum())


def test_isolated_bright_counts_single_pixels_only():
    image = np.full((5, 6, 4), 100, np.uint8)
    image[2, 2, :3] = 130  # 90 brighter in sum
    image[2, 4, :3] = 115  # 45: not enough
    assert isolated_bright(image) == 1
    image[2, 3, :3] = 130  # two bright pixels side by side are a feature, not a sparkle
    assert isolated_bright(image) == 0


def generated(seed: int, camera: Camera, radius: int = 4):
    world = World(generator=TerrainGenerator(seed=seed))
    r = radius * 32
    world.columns.ensure((int(camera.x) - r, 0, int(camera.z) - r), (int(camera.x) + r, 1, int(camera.z) + r))
    return showing(world)


@pytest.mark.parametrize("view", [SEA, LAND], ids=["sea", "land"])
def test_no_sparkles_along_quad_seams(view):
    seed, camera = view
    offscreen = generated(seed, camera)
    image, _ = offscreen.render(camera, SIZE, offscreen.session.view.render)
    assert isolated_bright(image) == 0
    again, _ = offscreen.render(camera, SIZE, offscreen.session.view.render)
    np.testing.assert_array_equal(image, again)  # a fixed time: repeatable
    offscreen.session.close()


def test_the_ripple_follows_the_time_it_is_given():
    seed, camera = SEA
    offscreen = generated(seed, camera, radius=1)
    still, _ = offscreen.render(camera, (160, 90), offscreen.session.view.render)
    later, _ = offscreen.render(camera, (160, 90), offscreen.session.view.render, time=1.0)
    assert not np.array_equal(still, later)
    offscreen.session.close()


def test_see_through_seams_blend_once():
    """A pool whose surface greedy meshing splits into many quads (stone posts change its AO) looks as it
    does meshed cell by cell: no seam blends twice (darker) or lets the floor through."""
    world = World()
    world.set_region((0, 9, 0), np.full((40, 1, 40), block_id("sand"), np.uint8))
    world.set_region((0, 10, 0), np.full((40, 2, 40), block_id("water"), np.uint8))
    for x, z in ((5, 7), (13, 20), (26, 9), (31, 30), (8, 33), (20, 14)):
        world.set_region((x, 10, z), np.full((1, 3, 1), block_id("stone"), np.uint8))
    offscreen = showing(world)
    camera = Camera(x=20, y=40, z=48, yaw=0, pitch=-55)
    images = []
    for method in ("greedy", "culled"):
        offscreen.session.feed.set_mesh_method(method)
        image, _ = offscreen.render(camera, (320, 200), RenderSettings(ao=False, fog_chunks=64))
        images.append(image[:, :, :3].astype(int))
    different = np.abs(images[0] - images[1]).sum(axis=2) > 30
    # inside the pool, away from its rim (where the top and the side faces overlap, and see-through quads
    # blend in the order each mesher gives them); without one owner per pixel ~200 pixels differ here
    assert different[50:140, 80:240].sum() <= 20
