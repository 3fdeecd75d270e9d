"""The editor meshing on the GPU (software adapter): the same picture as CPU culled meshes, light included."""

from dataclasses import replace

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.demo import hills_world
from voxedit.edit import Brush
from voxedit.jobs import MeshRequest
from voxedit.meshing import ChunkMesher, ChunkRenderer
from voxedit.render import NullRenderer
from voxedit.render_settings import RenderSettings
from voxedit.world import World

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
    offscreen.session.feed.gpu_queue.run()  # what waits for the GPU mesher first, as the window's frames do
    return [offscreen.render(camera, SIZE, settings) for camera in CAMERAS]


def test_gpu_meshes_draw_what_cpu_culled_meshes_draw(lit_hills):
    session = lit_hills.session
    session.feed.set_mesh_method("culled")
    cpu = frames(lit_hills)
    session.feed.set_mesher("gpu")
    gpu = frames(lit_hills)
    for (a, sa), (b, sb) in zip(cpu, gpu):
        np.testing.assert_array_equal(a, b)
        assert (sa.triangles, sa.draw_calls, sa.chunks_occluded) == (sb.triangles, sb.draw_calls, sb.chunks_occluded)
        assert sa.culled_triangles == sb.culled_triangles and sa.naive_triangles == sb.naive_triangles
    # an edit is meshed on the GPU too, torch light and all
    session.apply(Brush("sphere", 3, "remove", "air"), (0, 44, 0))
    session.world.set_voxel(0, 42, 0, "torch")
    edited_gpu = frames(lit_hills)
    session.feed.set_mesher("cpu")
    edited_cpu = frames(lit_hills)
    for (a, _), (b, _) in zip(edited_gpu, edited_cpu):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(edited_gpu[0][0], gpu[0][0])


def test_the_null_renderer_meshes_what_the_gpu_would(lit_hills):
    null = NullRenderer(SIZE)
    session = lit_hills.session
    session.feed.attach(null)
    session.feed.set_mesher("gpu")
    session.feed.gpu_queue.run()  # one queue for both: each chunk is meshed by the GPU and by the stand-in
    for camera in CAMERAS:
        _, real = lit_hills.render(camera, SIZE)
        counted = null.draw(None, camera, RenderSettings())
        assert (counted.triangles, counted.draw_calls) == (real.triangles, real.draw_calls)


def test_both_renderers_declare_what_the_core_may_ask_of_them(lit_hills):
    for renderer in (lit_hills.renderer, NullRenderer()):
        assert isinstance(renderer, ChunkRenderer) and isinstance(renderer.gpu_mesher, ChunkMesher)


def test_an_unknown_mesher_is_refused(lit_hills):
    with pytest.raises(ValueError, match="mesher"):
        lit_hills.session.feed.set_mesher("quantum")


def test_the_gpu_mesher_works_through_the_cores_queue_in_slices(lit_hills):
    renderer, session = lit_hills.renderer, lit_hills.session
    world, queue = session.world, session.feed.gpu_queue
    keys = [key for key in world.chunk_keys() if key in renderer.store.entries]  # chunks that draw something
    renderer.clear()

    def request(key):
        return MeshRequest(key, world.chunk_version(key), *world.padded_chunk(*key), "culled", world.palette.tables)

    queue.schedule([request(key) for key in keys])
    queue.schedule([request(keys[0])])  # a newer snapshot of a waiting chunk takes the older one's place
    assert queue.pending == len(keys) > 3
    assert queue.run(budget_ms=0.0) == len(keys) - 1  # one chunk a slice at least, whatever the budget
    assert set(renderer.store.entries) == {keys[0]}
    queue.discard([keys[1]])  # streamed out (or its mesh came another way) while it waited: never meshed here
    stale = replace(request(keys[2]), version=world.chunk_version(keys[2]) - 1)  # from before the chunk's last change
    queue.schedule([stale])
    assert queue.pending == len(keys) - 2
    assert queue.run() == 0
    assert set(renderer.store.entries) == set(keys) - {keys[1], keys[2]}


def test_a_delivered_mesh_or_another_world_ends_the_waiting_gpu_work(lit_hills):
    feed = lit_hills.session.feed
    feed.set_mesher("gpu")  # every chunk waits for the GPU mesher: nothing but the frames works it off
    assert feed.meshes_pending == feed.gpu_queue.pending > 3
    feed.set_mesher("cpu")  # meshed at once on this thread (the synchronous executor): the waiting work is moot
    assert feed.meshes_pending == 0
    feed.set_mesher("gpu")
    lit_hills.session.replace_world(World())  # another world: nothing of this one is meshed
    assert feed.meshes_pending == 0
