"""The editor meshing on the GPU (software adapter): the same picture as CPU culled meshes, light included."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.demo import hills_world
from voxedit.edit import Brush
from voxedit.packing import mesh_chunk_snapshot
from voxedit.render import NullRenderer
from voxedit.render_settings import RenderSettings

from .helpers import showing

SIZE = (256, 144)
CAMERAS = (Camera(x=16, y=75, z=70, yaw=0, pitch=-20), Camera(x=-6, y=52, z=6, yaw=135, pitch=-35))


@pytest.fixture
def lit_hills():
    world = hills_world(radius=1)
    for x, z in ((5, 5), (-10, 12), (20, -8)):
        world.set_voxel(x, 46, z, "torch")
    world.set_region((-20, 30, 20), np.full((2, 2, 2), block_id("glowstone"), np.uint8))
    offscreen = showing(world)
    yield offscreen
    offscreen.session.close()


DUSK = RenderSettings(daylight=0.3)


def frames(offscreen, settings=DUSK):
    return [offscreen.render(camera, SIZE, settings) for camera in CAMERAS]


def test_gpu_meshes_draw_what_cpu_culled_meshes_draw(lit_hills):
    session = lit_hills.session
    session.set_mesh_method("culled")
    cpu = frames(lit_hills)
    session.set_mesher("gpu")
    gpu = frames(lit_hills)
    for (a, sa), (b, sb) in zip(cpu, gpu):
        np.testing.assert_array_equal(a, b)
        assert (sa.triangles, sa.draw_calls, sa.chunks_occluded) == (sb.triangles, sb.draw_calls, sb.chunks_occluded)
        assert sa.culled_triangles == sb.culled_triangles and sa.naive_triangles == sb.naive_triangles
    # an edit is meshed on the GPU too, torch light and all
    session.apply(Brush("sphere", 3, "remove", "air"), (0, 44, 0))
    session.world.set_voxel(0, 42, 0, "torch")
    edited_gpu = frames(lit_hills)
    session.set_mesher("cpu")
    edited_cpu = frames(lit_hills)
    for (a, _), (b, _) in zip(edited_gpu, edited_cpu):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(edited_gpu[0][0], gpu[0][0])


def test_the_null_renderer_meshes_what_the_gpu_would(lit_hills):
    null = NullRenderer(SIZE)
    session = lit_hills.session
    session.attach_renderer(null)
    session.set_mesher("gpu")
    for camera in CAMERAS:
        _, real = lit_hills.render(camera, SIZE)
        counted = null.draw(None, camera, RenderSettings())
        assert (counted.triangles, counted.draw_calls) == (real.triangles, real.draw_calls)


def test_an_unknown_mesher_is_refused(lit_hills):
    with pytest.raises(ValueError, match="mesher"):
        lit_hills.session.set_mesher("quantum")


def test_the_gpu_mesher_works_through_its_queue_in_slices(lit_hills):
    renderer, world = lit_hills.renderer, lit_hills.session.world
    keys = [key for key in world.chunk_keys() if key in renderer.store.entries]  # chunks that draw something
    renderer.clear()

    def snapshot(key):
        return (key, *world.padded_chunk(*key), world.palette.tables)

    renderer.mesh_snapshots([snapshot(key) for key in keys])
    renderer.mesh_snapshots([snapshot(keys[0])])  # a newer snapshot of a queued chunk takes the older one's place
    assert renderer.chunks_to_mesh == len(keys) > 3
    assert renderer.mesh_queued(budget_ms=0.0) == len(keys) - 1  # one chunk a slice at least, whatever the budget
    assert set(renderer.store.entries) == {keys[0]}
    renderer.remove([keys[1]])  # dropped (streamed out) while it waited: never shown
    _, blocks, light, tables = snapshot(keys[2])
    renderer.upload(keys[2], mesh_chunk_snapshot(blocks, light, "culled", tables))  # delivered, so current: kept
    assert renderer.chunks_to_mesh == len(keys) - 3
    assert renderer.mesh_queued() == 0
    assert set(renderer.store.entries) == set(keys) - {keys[1]}
    renderer.mesh_snapshots([snapshot(keys[1])])
    renderer.clear()  # another world: nothing of this one is meshed
    assert renderer.chunks_to_mesh == 0 and lit_hills.session.meshes_pending == 0
