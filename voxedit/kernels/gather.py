"""Copying a chunk and the one-cell border it needs out of its 26 neighbours.

Meshing a chunk reads one cell beyond each side (culling, AO and light
across borders). Doing that with numpy slices costs dozens of small copies;
this kernel reads the 27 chunks out of their pool (see `ChunkPool`) and fills
the padded box in one pass.
"""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def gather_padded(pool, slots, values, out):
    """Fill `out` (side n + 2, z rows possibly longer) from 27 chunks ordered
    (dx, dy, dz) in -1..1, x slowest: chunk i is pool[slots[i]], or all
    values[i] where slots[i] < 0. out[p] is cell p - 1 of the middle one.

    It copies chunk by chunk, so a uniform chunk is a fill that never
    touches the pool.
    """
    n = pool.shape[1]
    source = pool.reshape(-1)
    target = out.reshape(-1)
    oy, ox = out.shape[2], out.shape[1] * out.shape[2]
    for i in range(27):
        x0, x1, sx = _span(i // 9, n)
        y0, y1, sy = _span((i // 3) % 3, n)
        z0, z1, sz = _span(i % 3, n)
        slot = slots[i]
        # flat, unsigned offsets: no negative-index checks, so the z runs vectorise
        for x in range(x0, x1):
            for y in range(y0, y1):
                dst = np.uint64(x * ox + y * oy)
                if slot < 0:
                    fill = values[i]
                    for z in range(np.uint64(z0), np.uint64(z1)):
                        target[dst + z] = fill
                else:
                    src = np.uint64(((slot * n + x - sx) * n + y - sy) * n - sz)
                    for z in range(np.uint64(z0), np.uint64(z1)):
                        target[dst + z] = source[src + z]
    return out


@njit(cache=True, nogil=True, inline="always")
def _span(d, n):
    """For neighbour offset d - 1 along an axis: the range of padded cells it
    fills and the shift from padded to chunk coordinates."""
    if d == 0:
        return 0, 1, 1 - n
    if d == 1:
        return 1, n + 1, 1
    return n + 1, n + 2, n + 1
