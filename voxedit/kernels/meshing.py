"""Numba meshing kernel: bit-parallel face culling, per-face AO and light, greedy merge.

The input is a *padded* voxel array: the box to mesh plus a one-cell border
that is read (for culling, AO and light) but never meshed. Each (x, y) column
of the box becomes two 64-bit words over z: which cells are non-air and which
are opaque. Face visibility for all six directions then costs one word
operation per column (neighbouring columns for X and Y, a shift for Z), so the
kernel only ever touches cells that actually show a face. The greedy merge
walks those visibility bits with count-trailing-zeros in exactly the order of
the classic slice-by-slice mask scan, which makes its output identical to
that scan's (see `mesh_reference.greedy_reference`).

Output rows are int16: x, y, z, face, du, dv, block, ao0..ao3 and, when light
is meshed, sun0..sun3 and blocklight0..blocklight3, so the caller can view
them as a structured array without copying.
"""

import numpy as np
from numba import njit
from numba.cpython.unsafe.numbers import trailing_zeros

NAIVE, CULLED, GREEDY = 0, 1, 2
BASE_COLUMNS = 11
LIGHT_COLUMNS = 19

_ONE = np.uint64(1)


def padded_shape(shape):
    """The array shape that holds a box of `shape` plus its one-cell border,
    z rows rounded up to whole 64-bit words for `_column_masks`."""
    nx, ny, nz = shape
    return (nx + 2, ny + 2, (nz + 2 + 7) // 8 * 8)


_LOW7 = np.uint64(0x7F7F7F7F7F7F7F7F)
_GATHER_LOW_BITS = np.uint64(0x0102040810204080)
_BYTE = np.uint64(0xFF)


@njit(cache=True, nogil=True, inline="always")
def _nonzero_bytes(w):
    """Bit i set where byte i of `w` is not zero (SWAR: eight cells per operation)."""
    high = (((w & _LOW7) + _LOW7) | w) & ~_LOW7
    return ((high >> np.uint64(7)) * _GATHER_LOW_BITS) >> np.uint64(56)


@njit(cache=True, nogil=True, inline="always")
def _place(bits, k):
    """Move the 8 bits of byte word k to bit positions z = 8 k - 1 .. 8 k + 6 (byte 0 is the border)."""
    if k == 0:
        return bits >> _ONE
    return bits << np.uint64(8 * k - 1) if 8 * k - 1 < 64 else np.uint64(0)


@njit(cache=True, nogil=True)
def _column_masks(padded, opaque, nz):
    """Per-cell opacity, and per padded (x, y) column words over the box's z range:
    non-air cells, opaque cells, and cells equal to their +X, +Y and +Z neighbour.

    `padded` rows are a multiple of 8 bytes long (cells beyond z = nz + 1 are
    ignored), so each row is read as 64-bit words and eight cells are tested
    at once. The z border cells are kept apart (`pad_lo`: bit 0 opaque, bit 1
    equal to the first cell; `pad_hi`: opaque) so that a box side may use all
    64 bits.
    """
    nx, ny, nzp = padded.shape
    flat = padded.ravel()
    cells = np.empty(flat.size, np.uint8)
    for i in range(np.uint64(flat.size)):  # unsigned: no negative-index checks
        cells[i] = opaque[flat[i]]
    cells3 = cells.reshape(padded.shape)
    words = np.zeros((5, nx, ny), np.uint64)  # non-air, opaque, same as +X, +Y, +Z
    pad_lo = np.zeros((nx, ny), np.uint8)
    pad_hi = np.zeros((nx, ny), np.uint8)
    full = (_ONE << np.uint64(nz)) - _ONE if nz < 64 else ~np.uint64(0)
    n_words = (nz + 2 + 7) // 8
    row_words = padded.view(np.uint64)
    opaque_words = cells3.view(np.uint64)
    last = nzp // 8 - 1
    for x in range(nx):
        x1 = min(x + 1, nx - 1)
        for y in range(ny):
            y1 = min(y + 1, ny - 1)
            n = np.uint64(0)
            o = np.uint64(0)
            for k in range(n_words):
                n |= _place(_nonzero_bytes(row_words[x, y, k]), k)
                o |= _place((opaque_words[x, y, k] * _GATHER_LOW_BITS) >> np.uint64(56), k)
            ex = np.uint64(0)
            ey = np.uint64(0)
            ez = np.uint64(0)
            # only a see-through cell can equal a neighbour that does not already hide it
            if n & ~o & full:
                for k in range(n_words):
                    w = row_words[x, y, k]
                    following = row_words[x, y, k + 1] if k < last else np.uint64(0)
                    shifted = (w >> np.uint64(8)) | (following << np.uint64(56))
                    ex |= _place(~_nonzero_bytes(w ^ row_words[x1, y, k]) & _BYTE, k)
                    ey |= _place(~_nonzero_bytes(w ^ row_words[x, y1, k]) & _BYTE, k)
                    ez |= _place(~_nonzero_bytes(w ^ shifted) & _BYTE, k)
            words[0, x, y] = n & full
            words[1, x, y] = o & full
            words[2, x, y] = ex & full
            words[3, x, y] = ey & full
            words[4, x, y] = ez & full
            pad_lo[x, y] = cells3[x, y, 0] | (2 if padded[x, y, 1] == padded[x, y, 0] else 0)
            pad_hi[x, y] = cells3[x, y, nz + 1]
    return words, pad_lo, pad_hi, cells


@njit(cache=True, nogil=True, inline="always")
def _hidden_words(face, x, y, words, pad_lo, pad_hi, nz):
    """Bits z of column (x, y) whose `face` is hidden: the cell in front is
    opaque, or is the same block (so no faces inside a body of water)."""
    solid = words[1]
    if face == 0:
        return solid[x + 1, y] | words[2, x, y]
    if face == 1:
        return solid[x - 1, y] | words[2, x - 1, y]
    if face == 2:
        return solid[x, y + 1] | words[3, x, y]
    if face == 3:
        return solid[x, y - 1] | words[3, x, y - 1]
    top = np.uint64(nz - 1)
    if face == 4:
        return (solid[x, y] >> _ONE) | (np.uint64(pad_hi[x, y]) << top) | words[4, x, y]
    lo = np.uint64(pad_lo[x, y])
    return (solid[x, y] << _ONE) | (lo & _ONE) | (words[4, x, y] << _ONE) | (lo >> _ONE)


@njit(cache=True, nogil=True, inline="always")
def _ao(side1, side2, corner):
    """3 minus the opaque cells, or 0 when both sides are opaque; branch-free,
    since AO patterns are too irregular for the branch predictor."""
    s1 = np.int64(side1)
    s2 = np.int64(side2)
    c = np.int64(corner)
    return 3 - s1 - s2 - c - (s1 & s2 & (1 - c))


@njit(cache=True, nogil=True)
def _face_ao(om, op, vm, vp, mm, pm, pp, mp):
    """The four corner AO values packed 2 bits each, from the opacity of the
    eight cells around the front cell (o: along U, v: along V; m/p: minus/plus)."""
    return _ao(om, vm, mm) | (_ao(op, vm, pm) << 2) | (_ao(op, vp, pp) << 4) | (_ao(om, vp, mp) << 6)


_ROUNDED_MEAN = np.array([0, 1 << 17, 1 << 16, 43691, 1 << 15], np.int64)


@njit(cache=True, nogil=True, inline="always")
def _corner_light(front, side1, side2, corner, open1, open2, open_corner):
    """Smooth light at one corner: the mean of the open cells around it, rounded.

    Opaque cells are left out (their darkness is AO's job), and the diagonal
    counts only when it can be seen past at least one of the two sides. The
    rounded mean (2 t + n) // (2 n) is a multiply by a fixed-point reciprocal
    (exact for these small sums): a division per corner would cost more than
    the rest of the face.
    """
    o1 = np.int64(open1)
    o2 = np.int64(open2)
    oc = np.int64(open_corner) & (o1 | o2)
    total = front + o1 * side1 + o2 * side2 + oc * corner
    count = 1 + o1 + o2 + oc
    return ((2 * total + count) * _ROUNDED_MEAN[count]) >> 18


@njit(cache=True, nogil=True, inline="always")
def _face_light(f, um, up, vm, vp, mm, pm, pp, mp, ao_solid):
    """Sun and block light of the four corners, 16 bits each, from the packed
    light bytes (sun << 4 | block) of the front cell and its eight neighbours."""
    om, op, sm, sp, omm, opm, opp, omp = ao_solid
    light = 0
    for shift in (0, 4):  # block light (low nibble) ends up above sun (high nibble)
        a, b, c, d = (f >> shift) & 15, (um >> shift) & 15, (up >> shift) & 15, (vm >> shift) & 15
        e, g, h, i = (vp >> shift) & 15, (mm >> shift) & 15, (pm >> shift) & 15, (pp >> shift) & 15
        j = (mp >> shift) & 15
        c0 = _corner_light(a, b, d, g, 1 - om, 1 - sm, 1 - omm)
        c1 = _corner_light(a, c, d, h, 1 - op, 1 - sm, 1 - opm)
        c2 = _corner_light(a, c, e, i, 1 - op, 1 - sp, 1 - opp)
        c3 = _corner_light(a, b, e, j, 1 - om, 1 - sp, 1 - omp)
        light = (light << 16) | c0 | (c1 << 4) | (c2 << 8) | (c3 << 12)
    return light


@njit(cache=True, nogil=True, inline="always")
def _popcount(w):
    w = w - ((w >> np.uint64(1)) & np.uint64(0x5555555555555555))
    w = (w & np.uint64(0x3333333333333333)) + ((w >> np.uint64(2)) & np.uint64(0x3333333333333333))
    w = (w + (w >> np.uint64(4))) & np.uint64(0x0F0F0F0F0F0F0F0F)
    return (w * np.uint64(0x0101010101010101)) >> np.uint64(56)


@njit(cache=True, nogil=True)
def _visible_words(face, words, pad_lo, pad_hi, method, nz):
    """Per interior column (x, y), the bits z whose `face` is emitted."""
    nx = words.shape[1] - 2
    ny = words.shape[2] - 2
    full = (_ONE << np.uint64(nz)) - _ONE if nz < 64 else ~np.uint64(0)
    out = np.zeros((nx, ny), np.uint64)
    for x in range(nx):
        for y in range(ny):
            own = words[0, x + 1, y + 1]
            if method == NAIVE or own == 0:
                out[x, y] = own
            else:
                out[x, y] = own & ~_hidden_words(face, x + 1, y + 1, words, pad_lo, pad_hi, nz) & full
    return out


@njit(cache=True, nogil=True)
def mesh_padded(padded, light, nz, opaque, method, with_light):
    """Mesh the interior of `padded` (and read `light`, same shape, when `with_light`).

    `padded` is laid out by `padded_shape`: the box sits at [1, n + 1) on
    each axis, and z rows run on to a multiple of 8 bytes; `nz` is the box's
    real depth. Returns an int16 array, one row per quad (see the module
    docstring), the number of faces the method emits before merging, and the
    number of non-air cells.
    Each face direction is laid out as slices s along its normal with rows u
    and bits v (X faces: x, y, z; Y faces: y, x, z; Z faces: z, x, y), and
    keys are computed one slice at a time into a small reused grid.
    """
    nx2, ny2, nzp = padded.shape
    nx, ny = nx2 - 2, ny2 - 2
    masks, pad_lo, pad_hi, cells = _column_masks(padded, opaque, nz)
    sx, sy = ny2 * nzp, nzp
    flat = padded.ravel()
    lflat = light.ravel()
    words = np.zeros((6, nx, ny), np.uint64)
    total = 0
    for face in range(6):
        words[face] = _visible_words(face, masks, pad_lo, pad_hi, method, nz)
        for x in range(nx):
            for y in range(ny):
                total += _popcount(words[face, x, y])
    out = np.empty((total, LIGHT_COLUMNS if with_light else BASE_COLUMNS), np.int16)
    size = max(nx, ny, nz)
    rows = np.zeros((size, size), np.uint64)
    keys = np.empty((size, size), np.int64)
    same = np.zeros((2, size), np.uint64)
    count = 0
    for face in range(6):
        _slice_rows(words[face], face, rows)
        ns = (nx, ny, nz)[face // 2]
        for s in range(ns):
            if _any(rows[s]):
                _slice_keys(rows[s], s, face, flat, cells, lflat, with_light, sx, sy, keys, same)
                count = _emit_quads(rows[s], keys, same, s, face, method == GREEDY, out, count)
    cells_filled = 0
    for x in range(1, nx + 1):
        for y in range(1, ny + 1):
            cells_filled += _popcount(masks[0, x, y])
    return out[:count], total, cells_filled


@njit(cache=True, nogil=True, inline="always")
def _any(words):
    for w in words:
        if w:
            return True
    return False


@njit(cache=True, nogil=True)
def _slice_rows(words, face, rows):
    """Fill rows[s, u] with the visible bits v of `face` (see `mesh_padded` for the axes)."""
    nx, ny = words.shape
    rows[:] = 0
    axis = face // 2
    for x in range(nx):
        for y in range(ny):
            w = words[x, y]
            if axis == 0:
                rows[x, y] = w
            elif axis == 1:
                rows[y, x] = w
            else:
                while w:
                    z = np.int64(trailing_zeros(w))
                    w &= w - _ONE
                    rows[z, x] |= _ONE << np.uint64(y)


@njit(cache=True, nogil=True)
def _slice_keys(rows, s, face, flat, solid, lflat, with_light, sx, sy, keys, same):
    """keys[u, v] for every set bit of one slice (block, AO and optionally light),
    and the same-key words for the greedy scan: same[0, u] bit v where face
    (u, v) matches (u, v - 1), same[1, u] bit v where it matches (u - 1, v)."""
    axis = face // 2
    normal = (sx, -sx, sy, -sy, 1, -1)[face]
    du = np.uint64(sy if axis == 0 else sx)
    dv = np.uint64(sy if axis == 2 else 1)
    for u in range(rows.shape[0]):
        w = rows[u]
        above = rows[u - 1] if u > 0 else np.uint64(0)
        along = np.uint64(0)
        across = np.uint64(0)
        previous_v = -2
        previous_key = np.int64(-1)
        while w:
            v = np.int64(trailing_zeros(w))
            w &= w - _ONE
            if axis == 0:
                c = (s + 1) * sx + (u + 1) * sy + v + 1
            elif axis == 1:
                c = (u + 1) * sx + (s + 1) * sy + v + 1
            else:
                c = (u + 1) * sx + (v + 1) * sy + s + 1
            f = np.uint64(c + normal)
            solid8 = (
                solid[f - du],
                solid[f + du],
                solid[f - dv],
                solid[f + dv],
                solid[f - du - dv],
                solid[f + du - dv],
                solid[f + du + dv],
                solid[f - du + dv],
            )
            key = np.int64(flat[c]) | (np.int64(_face_ao(*solid8)) << 8)
            if with_light:
                light = _face_light(
                    np.int64(lflat[f]),
                    np.int64(lflat[f - du]),
                    np.int64(lflat[f + du]),
                    np.int64(lflat[f - dv]),
                    np.int64(lflat[f + dv]),
                    np.int64(lflat[f - du - dv]),
                    np.int64(lflat[f + du - dv]),
                    np.int64(lflat[f + du + dv]),
                    np.int64(lflat[f - du + dv]),
                    solid8,
                )
                key |= light << 16
            keys[u, v] = key
            bit = _ONE << np.uint64(v)
            if previous_v == v - 1 and previous_key == key:
                along |= bit
            if above & bit and keys[u - 1, v] == key:
                across |= bit
            previous_v = v
            previous_key = key
        same[0, u] = along
        same[1, u] = across


@njit(cache=True, nogil=True)
def _emit_quads(rows, keys, same, s, face, merge, out, count):
    """Classic greedy scan of one slice over its set bits: lowest v first, the
    widest run along v, then extended along u while the whole run matches.

    A run continues along v through unconsumed faces equal to their left
    neighbour, and a row below joins when the whole run is unconsumed and
    equal to the row above it; `same` holds those equalities as words.
    """
    nu = rows.shape[0]
    axis = face // 2
    for u in range(nu):
        while rows[u]:
            v0 = np.int64(trailing_zeros(rows[u]))
            width = 1
            if merge:
                joins = (rows[u] & same[0, u]) >> np.uint64(v0 + 1) if v0 < 63 else np.uint64(0)
                width += np.int64(trailing_zeros(~joins))  # joins' top bit is clear, so ~joins != 0
            run = (((_ONE << np.uint64(width)) - _ONE) if width < 64 else ~np.uint64(0)) << np.uint64(v0)
            u1 = u + 1
            if merge:
                while u1 < nu and (rows[u1] & same[1, u1] & run) == run:
                    u1 += 1
            for uu in range(u, u1):
                rows[uu] &= ~run
            _write_quad(out, count, axis, face, s, u, v0, u1 - u, width, keys[u, v0])
            count += 1
    return count


@njit(cache=True, nogil=True, inline="always")
def _write_quad(out, row, axis, face, s, u, v, du, dv, key):
    if axis == 0:
        x, y, z = s, u, v
    elif axis == 1:
        x, y, z = u, s, v
    else:
        x, y, z = u, v, s
    out[row, 0] = x
    out[row, 1] = y
    out[row, 2] = z
    out[row, 3] = face
    out[row, 4] = du
    out[row, 5] = dv
    out[row, 6] = key & 255
    for i in range(4):
        out[row, 7 + i] = (key >> (8 + 2 * i)) & 3
    if out.shape[1] > BASE_COLUMNS:
        for i in range(8):
            out[row, 11 + i] = (key >> (16 + 4 * i)) & 15
