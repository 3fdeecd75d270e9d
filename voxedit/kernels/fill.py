"""Flood fill: the cells of one block joined to a start cell through faces.

A breadth-first walk over a box of blocks with an explicit queue of flat
indices, so a fill of a quarter of a million cells costs no Python per cell.
`fill_reference.flood_fill_reference` is the plain-Python yardstick.
"""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def flood_fill(blocks, start, limit):
    """The cells holding the start cell's block and joined to it through faces
    inside the box, at most `limit` of them, taken in breadth-first order
    (neighbours -x, +x, -y, +y, -z, +z). Returns the mask (shaped like
    `blocks`), how many cells it holds, and whether the limit cut it short."""
    nx, ny, nz = blocks.shape
    flat = np.ascontiguousarray(blocks).reshape(-1)
    mask = np.zeros(flat.size, np.bool_)
    queue = np.empty(max(1, min(limit, flat.size)), np.int64)
    first = (start[0] * ny + start[1]) * nz + start[2]
    target = flat[first]
    mask[first] = True
    queue[0] = first
    head, tail = 0, 1
    cut_short = False
    steps = (-ny * nz, ny * nz, -nz, nz, -1, 1)
    while head < tail:
        cell = queue[head]
        head += 1
        x, y, z = cell // (ny * nz), (cell // nz) % ny, cell % nz
        inside = (x > 0, x < nx - 1, y > 0, y < ny - 1, z > 0, z < nz - 1)
        for i in range(6):
            if not inside[i]:
                continue
            neighbour = cell + steps[i]
            if mask[neighbour] or flat[neighbour] != target:
                continue
            if tail == limit:
                cut_short = True
                continue
            mask[neighbour] = True
            queue[tail] = neighbour
            tail += 1
    return mask.reshape(blocks.shape), tail, cut_short
