"""A frame's draw records from the table of uploaded meshes, in one pass over arrays.

The reference is plain numpy (`draw_records_reference`); the renderer calls
the numba kernel because a frame's CPU time is measured in microseconds and
each numpy call costs some. A record is wgpu's draw-indirect layout
[vertex count, instance count, first vertex, first instance], here
[6, quads, 6 x slot, first quad] (see voxedit.render.chunk_store).
"""

import numpy as np
from numba import njit

from voxedit.kernels.visibility import boxes_inside, unreached_rows

#: the figures `draw_records` counts, in order
COUNTS = ("loaded", "visible", "culled", "occluded", "naive", "culled_faces", "quads", "ghost_quads")


@njit(cache=True, nogil=True, inline="always")
def _record(out, row, first, count, slot):
    out[row, 0] = 6
    out[row, 1] = count
    out[row, 2] = 6 * slot
    out[row, 3] = first


@njit(cache=True, nogil=True)
def _far_first(rows, lo, hi, eye):
    distance = np.empty(rows.shape[0])
    for k in range(rows.shape[0]):
        i = rows[k]
        d = 0.0
        for a in range(3):
            c = 0.5 * (lo[i, a] + hi[i, a]) - eye[a]
            d += c * c
        distance[k] = -d
    return rows[np.argsort(distance, kind="mergesort")]


@njit(cache=True, nogil=True)
def draw_records(start, opaque, blended, slot, naive, culled, ghost, lo, hi, inside, occluded, eye, with_ghosts):
    """(records, lengths, counts): the draw records of the three passes one after another, as the indirect
    buffer holds them, and how many each pass has: the world's meshes `inside` the frustum and not
    `occluded`, opaque quads in row order, then see-through quads and then ghosts furthest from `eye`
    first; `counts` as COUNTS names them."""
    n = start.shape[0]
    counts = np.zeros(len(COUNTS), np.int64)
    visible = np.zeros(n, np.bool_)
    solid, see_through, ghosts = 0, 0, 0
    for i in range(n):
        if ghost[i]:
            if with_ghosts:
                ghosts += 1
                counts[7] += opaque[i] + blended[i]
            continue
        counts[0] += 1
        if not inside[i]:
            counts[2] += 1
        elif occluded[i]:
            counts[3] += 1
        else:
            visible[i] = True
            counts[1] += 1
            counts[4] += naive[i]
            counts[5] += culled[i]
            counts[6] += opaque[i] + blended[i]
            solid += opaque[i] > 0
            see_through += blended[i] > 0
    records = np.empty((solid + see_through + ghosts, 4), np.uint32)
    blended_rows = np.empty(see_through, np.int64)
    ghost_rows = np.empty(ghosts, np.int64)
    k, b, g = 0, 0, 0
    for i in range(n):
        if visible[i]:
            if opaque[i] > 0:
                _record(records, k, start[i], opaque[i], slot[i])
                k += 1
            if blended[i] > 0:
                blended_rows[b] = i
                b += 1
        elif ghost[i] and with_ghosts:
            ghost_rows[g] = i
            g += 1
    blended_rows = _far_first(blended_rows, lo, hi, eye)
    for k in range(see_through):
        i = blended_rows[k]
        _record(records, solid + k, start[i] + opaque[i], blended[i], slot[i])
    ghost_rows = _far_first(ghost_rows, lo, hi, eye)
    for k in range(ghosts):
        i = ghost_rows[k]
        _record(records, solid + see_through + k, start[i], opaque[i] + blended[i], slot[i])
    return records, np.array([solid, see_through, ghosts], np.int64), counts


@njit(cache=True, nogil=True)
def frame_records(
    start,
    opaque,
    blended,
    slot,
    naive,
    culled,
    ghost,
    lo,
    hi,
    keys,
    grid,
    planes,
    reached,
    reached_lo,
    eye,
    with_ghosts,
):
    """`draw_records` for the rows inside the frustum `planes` (0 planes: no frustum test) that the
    occlusion walk reached (`reached`, the walk's grid from chunk key `reached_lo`; an empty grid: no
    occlusion, and chunks outside the grid are never occluded), in one call."""
    if planes.shape[0]:
        inside = boxes_inside(planes, lo, hi)
    else:
        inside = np.ones(start.shape[0], np.bool_)
    occluded = unreached_rows(keys, grid, reached, reached_lo)
    return draw_records(start, opaque, blended, slot, naive, culled, ghost, lo, hi, inside, occluded, eye, with_ghosts)


def draw_records_reference(
    start, opaque, blended, slot, naive, culled, ghost, lo, hi, inside, occluded, eye, with_ghosts
):
    """`draw_records` in numpy."""

    def records(first, count, slots):
        return np.stack([np.full(len(first), 6), count, 6 * slots, first], axis=1).astype(np.uint32).reshape(-1, 4)

    def far_first(rows):
        centres = (lo[rows] + hi[rows]) / 2
        return rows[np.argsort(-np.sum((centres - eye) ** 2, axis=1), kind="stable")]

    world = ~ghost
    visible = world & inside & ~occluded
    rows = np.flatnonzero(visible)
    solid = rows[opaque[rows] > 0]
    see_through = far_first(rows[blended[rows] > 0])
    ghosts = far_first(np.flatnonzero(ghost)) if with_ghosts else np.zeros(0, np.int64)
    counts = np.array(
        [
            world.sum(),
            visible.sum(),
            (world & ~inside).sum(),
            (world & inside & occluded).sum(),
            naive[rows].sum(),
            culled[rows].sum(),
            (opaque[rows] + blended[rows]).sum(),
            (opaque[ghost] + blended[ghost]).sum() if with_ghosts else 0,
        ],
        np.int64,
    )
    passes = (
        records(start[solid], opaque[solid], slot[solid]),
        records(start[see_through] + opaque[see_through], blended[see_through], slot[see_through]),
        records(start[ghosts], opaque[ghosts] + blended[ghosts], slot[ghosts]),
    )
    return np.concatenate(passes), np.array([len(p) for p in passes], np.int64), counts


@njit(cache=True, nogil=True)
def frame_matrices(x, y, z, yaw, pitch, fov, aspect, near, far, width, height):
    """A camera's view projection (4 x 4, clip = M @ p, depth 0..1), its frustum planes (6 x 4, as
    voxedit.camera.frustum_planes gives them) and its pixel rays (3 x 4: the ray through framebuffer point
    (fx, fy) of a width x height target is r0 * fx + r1 * fy + r2), in one call: the same numbers as
    `Camera.view_projection` and friends, without numpy's per-call costs on every frame."""
    cy, sy = np.cos(np.radians(yaw)), np.sin(np.radians(yaw))
    cp, sp = np.cos(np.radians(pitch)), np.sin(np.radians(pitch))
    f = np.array([cp * sy, sp, -cp * cy])
    r = np.array([-f[2], 0.0, f[0]])
    r /= np.sqrt(r[0] * r[0] + r[2] * r[2])
    u = np.array([r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]])
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = r, u, -f
    eye = np.array([x, y, z])
    for i in range(3):
        view[i, 3] = -(view[i, 0] * eye[0] + view[i, 1] * eye[1] + view[i, 2] * eye[2])
    t = 1.0 / np.tan(np.radians(fov) / 2)
    projection = np.zeros((4, 4))
    projection[0, 0] = t / aspect
    projection[1, 1] = t
    projection[2, 2] = far / (near - far)
    projection[2, 3] = near * far / (near - far)
    projection[3, 2] = -1.0
    m = np.zeros((4, 4))  # projection @ view, by hand (numba's @ needs scipy's BLAS)
    for i in range(4):
        for j in range(4):
            for k in range(4):
                m[i, j] += projection[i, k] * view[k, j]
    planes = np.empty((6, 4))
    planes[0], planes[1], planes[2], planes[3] = m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1]
    planes[4], planes[5] = m[2], m[3] - m[2]
    for p in range(6):
        planes[p] /= np.sqrt(planes[p, 0] ** 2 + planes[p, 1] ** 2 + planes[p, 2] ** 2)
    tan_half = 1.0 / t
    rays = np.zeros((3, 4))
    rays[0, :3] = r * (2 * tan_half * aspect / width)
    rays[1, :3] = u * (-2 * tan_half / height)
    rays[2, :3] = f - r * (tan_half * aspect) + u * tan_half
    return m, planes, rays
