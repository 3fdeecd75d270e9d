import numpy as np
import pytest

from voxedit.blocks import OPAQUE, block_id
from voxedit.kernels.mesh_reference import face_light
from voxedit.meshing import LIT_QUAD_DTYPE, mesh_voxels
from voxedit.world import World

STONE, DIRT, TORCH = block_id("stone"), block_id("dirt"), block_id("torch")
AXES = ((1, 2), (1, 2), (0, 2), (0, 2), (0, 1), (0, 1))


def world_faces(quads, origin):
    faces = {}
    for q in quads:
        ua, va = AXES[q["face"]]
        for i in range(q["du"]):
            for j in range(q["dv"]):
                p = [int(q["x"]) + origin[0], int(q["y"]) + origin[1], int(q["z"]) + origin[2]]
                p[ua] += i
                p[va] += j
                faces[(*p, int(q["face"]))] = (int(q["block"]), tuple(int(a) for a in q["ao"]))
    return faces


def test_chunk_meshes_agree_across_borders():
    world = World()
    rng = np.random.default_rng(2)
    blocks = rng.choice([0, 0, STONE, DIRT], size=(20, 12, 20)).astype(np.uint8)
    world.set_region((22, 26, 22), blocks)  # straddles chunks x, y and z 0/1
    joined = {}
    for cx in (0, 1):
        for cy in (0, 1):
            for cz in (0, 1):
                joined.update(world_faces(world.mesh_chunk(cx, cy, cz, "culled"), (32 * cx, 32 * cy, 32 * cz)))
    whole = world_faces(mesh_voxels(world.get_region((0, 0, 0), (64, 64, 64)), "culled"), (0, 0, 0))
    assert joined == whole


def test_no_face_between_solid_voxels_across_a_border():
    world = World()
    world.set_region((31, 0, 0), np.full((2, 1, 1), STONE, np.uint8))
    left = world.mesh_chunk(0, 0, 0)
    assert left.dtype == LIT_QUAD_DTYPE
    assert 0 not in left["face"]  # its +X face touches the stone in chunk (1, 0, 0)
    assert len(left) == 5


def test_open_ground_is_fully_sunlit_and_torch_lights_corners():
    world = World()
    world.set_region((0, 0, 0), np.full((32, 10, 32), STONE, np.uint8))
    top = [q for q in world.mesh_chunk(0, 0, 0) if q["face"] == 2]
    assert len(top) == 1 and (top[0]["sun"] == 15).all() and (top[0]["blocklight"] == 0).all()
    world.set_voxel(10, 10, 10, "torch")
    lit = [
        q
        for q in world.mesh_chunk(0, 0, 0)
        if q["face"] == 2 and q["y"] == 9 and q["x"] <= 10 < q["x"] + q["du"] and q["z"] <= 10 < q["z"] + q["dv"]
    ]
    assert len(lit) == 1
    floor_under_torch = lit[0]
    assert floor_under_torch["du"] == 1 and floor_under_torch["dv"] == 1
    # corners average the torch cell (14) with three neighbours at 13
    assert (floor_under_torch["blocklight"] == 13).all()


def test_mesh_chunk_of_empty_chunk_is_empty_and_bad_y_raises():
    world = World()
    assert len(world.mesh_chunk(3, 2, -7)) == 0
    with pytest.raises(ValueError):
        world.mesh_chunk(0, 8, 0)
    with pytest.raises(ValueError):
        world.mesh_chunk(0, 0, 0, "fancy")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_corner_light_matches_reference(seed):
    """Every face of every merged quad carries the smooth light the reference
    computes for it, in caves, under leaves, in water and next to torches."""
    world = World()
    rng = np.random.default_rng(seed)
    names = ["air"] * 6 + ["stone", "dirt", "leaves", "water", "torch", "glowstone"]
    ids = np.array([block_id(n) for n in names], np.uint8)
    world.set_region((20, 20, 20), rng.choice(ids, size=(24, 24, 24)))
    blocks, light = world.padded_chunk(0, 0, 0)
    checked = 0
    for q in world.mesh_chunk(0, 0, 0):
        ua, va = AXES[q["face"]]
        for i in range(q["du"]):
            for j in range(q["dv"]):
                p = [int(q["x"]) + 1, int(q["y"]) + 1, int(q["z"]) + 1]
                p[ua] += i
                p[va] += j
                sun, block = face_light(blocks, light, OPAQUE, tuple(p), int(q["face"]))
                assert (tuple(q["sun"]), tuple(q["blocklight"])) == (sun, block)
                checked += 1
    assert checked > 1000
