import numpy as np

from voxedit.camera import MIN_Y, Camera, boxes_in_frustum, frustum_planes
from voxedit.packing import PackedMesh
from voxedit.render.allocator import RangeAllocator
from voxedit.render.chunk_store import SLOT_BYTES, ChunkStore
from voxedit.render.frame import plan_frame
from voxedit.render.gpu import get_device
from voxedit.render.renderer import Renderer


def test_allocator_reuses_and_merges_freed_ranges():
    alloc = RangeAllocator(100)
    a, b, c = alloc.alloc(30), alloc.alloc(30), alloc.alloc(30)
    assert (a, b, c) == (0, 30, 60) and alloc.alloc(20) is None
    alloc.free(a, 30)
    alloc.free(b, 30)
    assert alloc.alloc(60) == 0  # the two freed neighbours merged
    alloc.grow(200)
    assert alloc.alloc(100) == 90 and alloc.used == 190


def test_store_reuses_space_when_a_chunk_is_remeshed():
    _, device = get_device()
    store = Renderer(device, "rgba8unorm").store
    quads = np.arange(300, dtype=np.uint32).reshape(100, 3)
    store.upload((0, 0, 0), PackedMesh(quads, quads[:0]))
    store.upload((1, 0, 0), PackedMesh(quads, quads[:10]))
    used, capacity = store.gpu_bytes, store.gpu_capacity_bytes
    for _ in range(5):
        store.upload((0, 0, 0), PackedMesh(quads, quads[:0]))
    assert store.gpu_bytes == used and store.gpu_capacity_bytes == capacity
    store.remove((1, 0, 0))
    assert store.gpu_bytes == 100 * 12


def test_store_grows_and_keeps_every_chunk():
    _, device = get_device()
    store = Renderer(device, "rgba8unorm").store
    big = np.zeros((40_000, 3), np.uint32)
    for i in range(3):
        store.upload((i, 0, 0), PackedMesh(big, big[:0]))
    assert store.gpu_capacity_bytes >= 3 * 40_000 * 12
    assert len(store.entries) == 3 and store.gpu_bytes == 3 * 40_000 * 12


def test_every_draw_record_lies_inside_the_buffers_and_draws_its_own_mesh():
    """wgpu's check of indirect records is off (voxedit.render.gpu), so the records must be right as built:
    after uploads, replacements, removals and growth, each record reads its own mesh's quads and slot."""
    _, device = get_device()
    store = ChunkStore(device, Renderer(device, "rgba8unorm").pipelines.store_layout, capacity=64)
    rng = np.random.default_rng(3)
    meshes = {}
    for _ in range(300):
        key = tuple(int(v) for v in rng.integers(0, 4, 3))
        if key in meshes and rng.random() < 0.3:
            store.remove(key)
            del meshes[key]
            continue
        solid, see_through = int(rng.integers(0, 40)), int(rng.integers(0, 10))
        words = rng.integers(0, 2**32, (solid + see_through, 3), dtype=np.uint32)
        ghost = (1, 0, 0, 0.5) if rng.random() < 0.1 else None
        store.upload(key, PackedMesh(words[:solid], words[solid:]), ghost=ghost)
        meshes[key] = words
    meshes = {k: w for k, w in meshes.items() if len(w)}
    plan, _ = plan_frame(store.table, None, (0.0, 0.0, 0.0))
    quads = np.frombuffer(device.queue.read_buffer(store.quad_buffer), np.uint32).reshape(-1, 3)
    slots = store.origin_buffer.size // SLOT_BYTES
    drawn: dict = {}
    for vertices, count, first_vertex, first in plan.records.tolist():
        assert vertices == 6 and first_vertex % 6 == 0 and first_vertex // 6 < slots
        assert count > 0 and first + count <= len(quads)
        drawn.setdefault(first_vertex // 6, []).append(quads[first : first + count])
    by_slot = {store.entries[k].slot: words for k, words in meshes.items()}
    assert drawn.keys() == by_slot.keys() and store.gpu_capacity_bytes > 64 * 12
    for slot, parts in drawn.items():
        np.testing.assert_array_equal(np.concatenate(parts), by_slot[slot])


def test_frustum_keeps_boxes_in_front_and_drops_those_behind():
    camera = Camera(x=0, y=0, z=0, yaw=0, pitch=0, aspect=1.0)  # looking along -z
    planes = frustum_planes(camera.view_projection())
    lo = np.array([[-1, -1, -10], [-1, -1, 10], [500, -1, -10]], float)
    assert boxes_in_frustum(planes, lo, lo + 2).tolist() == [True, False, False]


def test_camera_never_falls_through_the_bottom():
    camera = Camera(y=2.0).moved(0, 0, -100)
    assert camera.y == MIN_Y
    assert Camera(pitch=80).turned(0, 30).pitch == 89
