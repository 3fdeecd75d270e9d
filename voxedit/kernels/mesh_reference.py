"""Slow, obviously-correct meshing in plain Python: the yardstick for `meshing`.

Everything here loops over cells one by one, straight from the definitions
in `voxedit.meshing`, so tests can compare the numba kernel against it.
"""

import numpy as np

#: face -> (normal axis, sign, U axis, V axis)
FACE_AXES = ((0, 1, 1, 2), (0, -1, 1, 2), (1, 1, 0, 2), (1, -1, 0, 2), (2, 1, 0, 1), (2, -1, 0, 1))


def _offset(axis, amount):
    step = [0, 0, 0]
    step[axis] = amount
    return np.array(step)


def face_ao(padded, opaque, cell, face):
    """AO of the four corners of one face of `cell` (padded coordinates)."""
    axis, sign, ua, va = FACE_AXES[face]
    front = np.array(cell) + _offset(axis, sign)

    def solid(*steps):
        p = front + sum((_offset(a, s) for a, s in steps), np.zeros(3, int))
        return int(opaque[padded[tuple(p)]])

    result = []
    for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        s1, s2, c = solid((ua, su)), solid((va, sv)), solid((ua, su), (va, sv))
        result.append(0 if s1 and s2 else 3 - s1 - s2 - c)
    return tuple(result)


def visible_faces(voxels, opaque, method="culled"):
    """{(x, y, z, face): (block, ao)} for every face the method emits."""
    padded = np.pad(voxels, 1)
    faces = {}
    for x, y, z in zip(*np.nonzero(voxels)):
        cell = (x + 1, y + 1, z + 1)
        block = int(padded[cell])
        for face, (axis, sign, _, _) in enumerate(FACE_AXES):
            neighbour = int(padded[tuple(np.array(cell) + _offset(axis, sign))])
            if method == "culled" and (opaque[neighbour] or neighbour == block):
                continue
            faces[(int(x), int(y), int(z), face)] = (block, face_ao(padded, opaque, cell, face))
    return faces


def greedy_reference(voxels, opaque):
    """The classic slice-by-slice mask scan with key (block, ao).

    For each face and slice: visit cells u-major, v-minor; at each unused cell
    take the widest run along v with the same key, then extend it along u
    while the whole run matches. Returns tuples (x, y, z, face, du, dv, block, ao).
    """
    faces = visible_faces(voxels, opaque)
    quads = []
    for face, (axis, _, ua, va) in enumerate(FACE_AXES):
        for s in range(voxels.shape[axis]):
            grid = {}
            for (x, y, z, f), key in faces.items():
                p = (x, y, z)
                if f == face and p[axis] == s:
                    grid[(p[ua], p[va])] = key
            quads.extend(_scan_slice(grid, voxels.shape[ua], voxels.shape[va], axis, ua, va, s, face))
    return quads


def _scan_slice(grid, nu, nv, axis, ua, va, s, face):
    used = set()
    for u in range(nu):
        for v in range(nv):
            key = grid.get((u, v))
            if key is None or (u, v) in used:
                continue
            v1 = v + 1
            while v1 < nv and grid.get((u, v1)) == key and (u, v1) not in used:
                v1 += 1
            u1 = u + 1
            while u1 < nu and all(grid.get((u1, w)) == key and (u1, w) not in used for w in range(v, v1)):
                u1 += 1
            used.update((a, b) for a in range(u, u1) for b in range(v, v1))
            p = [0, 0, 0]
            p[axis], p[ua], p[va] = s, u, v
            yield (*p, face, u1 - u, v1 - v, key[0], key[1])


def face_light(padded, light, opaque, cell, face):
    """(sun, block light) of the four corners of one face of `cell` (padded
    coordinates), as `World.mesh_chunk` defines them: the rounded mean of the
    open cells around each corner in front of the face, the diagonal only
    when one of the two sides is open. `light` holds sun << 4 | block light."""
    axis, sign, ua, va = FACE_AXES[face]
    front = np.array(cell) + _offset(axis, sign)

    def at(*steps):
        p = tuple(front + sum((_offset(a, s) for a, s in steps), np.zeros(3, int)))
        return int(light[p]), not opaque[padded[p]]

    sun, block = [], []
    for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        side1, side2, corner = at((ua, su)), at((va, sv)), at((ua, su), (va, sv))
        seen = [at()[0]] + [value for value, is_open in (side1, side2) if is_open]
        if corner[1] and (side1[1] or side2[1]):
            seen.append(corner[0])
        for out, values in ((sun, [v >> 4 for v in seen]), (block, [v & 15 for v in seen])):
            out.append((2 * sum(values) + len(values)) // (2 * len(values)))
    return tuple(sun), tuple(block)
