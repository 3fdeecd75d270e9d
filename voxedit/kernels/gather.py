"""Copying a chunk and the one-cell border it needs out of its 26 neighbours.

Meshing a chunk reads one cell beyond each side (culling, AO and light
across borders). Doing that with numpy slices costs dozens of small copies;
this kernel takes the 27 chunk arrays at once and fills the padded box in
one pass.
"""

from numba import njit


@njit(cache=True, nogil=True)
def gather_padded(sources, out):
    """Fill `out` (side n + 2, z rows possibly longer) from `sources`, 27 arrays
    of side n ordered (dx, dy, dz) in -1..1, x slowest: out[p] is cell p - 1
    of the middle one."""
    n = sources[13].shape[0]
    side = n + 2
    for px in range(side):
        cx = 0 if px == 0 else (2 if px == side - 1 else 1)
        lx = (px - 1) % n
        for py in range(side):
            cy = 0 if py == 0 else (2 if py == side - 1 else 1)
            ly = (py - 1) % n
            row_x = cx * 9 + cy * 3
            middle = sources[row_x + 1][lx, ly]
            out[px, py, 0] = sources[row_x][lx, ly, n - 1]
            for pz in range(1, side - 1):
                out[px, py, pz] = middle[pz - 1]
            out[px, py, side - 1] = sources[row_x + 2][lx, ly, 0]
    return out
