"""Cave culling (software adapter): chunks the walk never reaches are not drawn, and none of them showed."""

from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import OPAQUE, block_id
from voxedit.camera import Camera
from voxedit.render import NullRenderer
from voxedit.render_settings import RenderSettings
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

from .helpers import showing

SIZE = (192, 108)
#: a small piece of the seed-1 world around a cave (found with the generator: x 70..110 at y 9..12, z -20)
CAVE = Camera(x=84.5, y=11.5, z=-20.5, yaw=90, pitch=0)
ON = RenderSettings(fog_chunks=3)
OFF = replace(ON, occlusion_culling=False)


@pytest.fixture(scope="module")
def caves():
    world = World(generator=TerrainGenerator(seed=1))
    world.columns.ensure((84 - 96, 0, -20 - 96), (84 + 96, 1, -20 + 96))
    offscreen = showing(world)
    yield offscreen
    offscreen.session.close()


def cameras(world: World, count: int, seed: int = 0) -> list[Camera]:
    """`count` cameras: half over the terrain (a few blocks to twenty above it), half in caves (in open cells
    under the ground), looking every way; never inside an opaque cell."""
    rng = np.random.default_rng(seed)
    found = []
    blocks = world.get_region((84 - 64, 0, -20 - 64), (84 + 64, 128, -20 + 64))
    open_cells = ~OPAQUE[blocks].astype(bool)
    sky = np.maximum.accumulate(~open_cells[:, ::-1, :], axis=1)[:, ::-1, :]  # at or under the ground
    cave = np.argwhere(open_cells & sky)
    cave = cave[(cave[:, 1] > 4) & (cave[:, 1] < 60)]
    while len(found) < count:
        if len(found) % 2:
            x, y, z = cave[rng.integers(len(cave))] + (0.5, 0.5, 0.5)
        else:
            x, z = rng.uniform(0, 128, 2)
            column = open_cells[int(x), :, int(z)]
            y = len(column) - np.argmax(~column[::-1]) + rng.uniform(2, 20)
        found.append(Camera(x=x + 84 - 64, y=y, z=z - 20 - 64, yaw=rng.uniform(0, 360), pitch=rng.uniform(-60, 40)))
    return found


def test_twenty_cameras_see_the_same_with_and_without_occlusion(caves):
    occluded = 0
    for camera in cameras(caves.session.world, 20):
        with_walk, stats = caves.render(camera, SIZE, ON)
        without, frustum_only = caves.render(camera, SIZE, OFF)
        np.testing.assert_array_equal(with_walk, without, err_msg=str(camera))
        assert stats.chunks_occluded + stats.chunks_visible + stats.chunks_culled == stats.chunks_loaded
        assert frustum_only.chunks_occluded == 0 and stats.triangles <= frustum_only.triangles
        occluded += stats.chunks_occluded
    assert occluded > 0


def test_a_cave_draws_a_fraction_of_what_the_frustum_holds(caves):
    image, stats = caves.render(CAVE, SIZE, ON)
    same, frustum_only = caves.render(CAVE, SIZE, OFF)
    np.testing.assert_array_equal(image, same)
    assert stats.triangles < 0.25 * frustum_only.triangles
    assert stats.chunks_occluded > 10 and stats.walk_ms < stats.cpu_ms


def test_freezing_culling_freezes_the_walk(caves):
    """The walk starts from the culling camera: from the cave's, a view from above sees holes."""
    above = Camera(x=84.5, y=120, z=-20.5, yaw=90, pitch=-60)
    frozen, stats = caves.render(above, SIZE, ON, cull_camera=CAVE)
    free, free_stats = caves.render(above, SIZE, ON)
    assert stats.chunks_occluded > free_stats.chunks_occluded and not np.array_equal(frozen, free)


def test_solid_rock_blocks_the_walk_though_it_draws_nothing():
    world = World()
    world.set_region((-32, 0, 0), np.full((96, 96, 96), block_id("stone"), np.uint8))  # rock around chunk (0, 1, 1)
    world.set_region((3, 35, 69), np.zeros((6, 6, 6), np.uint8))  # an air pocket in chunk (0, 1, 2)
    world.set_region((4, 36, 70), np.full((4, 4, 4), block_id("glowstone"), np.uint8))
    null = NullRenderer()
    from voxedit.session import EditorSession

    EditorSession(world).feed.attach(null)
    assert (0, 1, 1) not in null.entries and null.visibility._sets[(0, 1, 1)] == 0  # no quads, but it blocks
    camera = Camera(x=16, y=48, z=-10, yaw=180, pitch=0)  # looking along +z at the rock's face
    walked, frustum_only = null.draw(None, camera, ON), null.draw(None, camera, OFF)
    assert (0, 1, 2) in null.entries and walked.chunks_visible < frustum_only.chunks_visible
    assert walked.triangles < frustum_only.triangles


def test_the_null_renderer_walks_as_the_renderer_does(caves):
    null = NullRenderer(SIZE)
    caves.session.feed.attach(null)
    for camera in (CAVE, *cameras(caves.session.world, 4, seed=3)):
        _, real = caves.render(camera, SIZE, ON)
        counted = null.draw(None, camera, ON)
        for field in ("chunks_visible", "chunks_culled", "chunks_occluded", "triangles", "draw_calls"):
            assert getattr(counted, field) == getattr(real, field), field
