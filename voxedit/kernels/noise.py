"""Gradient (Perlin) noise in numba, 2-D and 3-D, vectorised over whole grids.

A seed shuffles a 256-entry permutation table; everything else is fixed,
so the same seed gives the same value at the same point in any order of
evaluation. Values lie roughly in [-1, 1]. The octave sums (fractal noise)
add layers of doubling frequency and halving amplitude.
"""

import numpy as np
from numba import njit

_GRAD3 = np.array(
    [
        [1, 1, 0],
        [-1, 1, 0],
        [1, -1, 0],
        [-1, -1, 0],
        [1, 0, 1],
        [-1, 0, 1],
        [1, 0, -1],
        [-1, 0, -1],
        [0, 1, 1],
        [0, -1, 1],
        [0, 1, -1],
        [0, -1, -1],
        [1, 1, 0],
        [0, -1, 1],
        [-1, 1, 0],
        [0, -1, -1],
    ],
    np.float64,
)


def permutation(seed: int) -> np.ndarray:
    """The doubled permutation table (512 entries) for a seed."""
    table = np.random.default_rng(seed & 0xFFFFFFFF).permutation(256).astype(np.int64)
    return np.concatenate([table, table])


@njit(cache=True, nogil=True, inline="always")
def _fade(t):
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


@njit(cache=True, nogil=True, inline="always")
def _lerp(a, b, t):
    return a + t * (b - a)


@njit(cache=True, nogil=True, inline="always")
def _grad(perm_hash, x, y, z):
    h = perm_hash & 15
    return _GRAD3[h, 0] * x + _GRAD3[h, 1] * y + _GRAD3[h, 2] * z


@njit(cache=True, nogil=True)
def perlin2(perm, x, y):
    xi, yi = int(np.floor(x)), int(np.floor(y))
    xf, yf = x - xi, y - yi
    xi &= 255
    yi &= 255
    u, v = _fade(xf), _fade(yf)
    a = _grad(perm[perm[xi] + yi], xf, yf, 0.0)
    b = _grad(perm[perm[xi + 1] + yi], xf - 1, yf, 0.0)
    c = _grad(perm[perm[xi] + yi + 1], xf, yf - 1, 0.0)
    d = _grad(perm[perm[xi + 1] + yi + 1], xf - 1, yf - 1, 0.0)
    return _lerp(_lerp(a, b, u), _lerp(c, d, u), v)


@njit(cache=True, nogil=True)
def perlin3(perm, x, y, z):
    xi, yi, zi = int(np.floor(x)), int(np.floor(y)), int(np.floor(z))
    xf, yf, zf = x - xi, y - yi, z - zi
    xi &= 255
    yi &= 255
    zi &= 255
    u, v, w = _fade(xf), _fade(yf), _fade(zf)
    a, b = perm[xi] + yi, perm[xi + 1] + yi
    aa, ab, ba, bb = perm[a] + zi, perm[a + 1] + zi, perm[b] + zi, perm[b + 1] + zi
    x00 = _lerp(_grad(perm[aa], xf, yf, zf), _grad(perm[ba], xf - 1, yf, zf), u)
    x10 = _lerp(_grad(perm[ab], xf, yf - 1, zf), _grad(perm[bb], xf - 1, yf - 1, zf), u)
    x01 = _lerp(_grad(perm[aa + 1], xf, yf, zf - 1), _grad(perm[ba + 1], xf - 1, yf, zf - 1), u)
    x11 = _lerp(_grad(perm[ab + 1], xf, yf - 1, zf - 1), _grad(perm[bb + 1], xf - 1, yf - 1, zf - 1), u)
    return _lerp(_lerp(x00, x10, v), _lerp(x01, x11, v), w)


@njit(cache=True, nogil=True)
def fractal2_grid(perm, x0, z0, nx, nz, scale, octaves):
    """Fractal 2-D noise over the grid (x0 + i, z0 + j), i < nx, j < nz; features about `scale` cells."""
    out = np.zeros((nx, nz))
    for i in range(nx):
        for j in range(nz):
            total = 0.0
            amplitude = 1.0
            frequency = 1.0 / scale
            norm = 0.0
            for _ in range(octaves):
                total += amplitude * perlin2(perm, (x0 + i) * frequency, (z0 + j) * frequency)
                norm += amplitude
                amplitude *= 0.5
                frequency *= 2.0
            out[i, j] = total / norm
    return out


@njit(cache=True, nogil=True)
def noise3_grid(perm, x0, y0, z0, nx, ny, nz, scale):
    """One octave of 3-D noise over a grid of cells."""
    out = np.zeros((nx, ny, nz))
    inv = 1.0 / scale
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                out[i, j, k] = perlin3(perm, (x0 + i) * inv, (y0 + j) * inv, (z0 + k) * inv)
    return out
