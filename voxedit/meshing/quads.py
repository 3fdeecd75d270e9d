"""Quad records, and the one entry to the meshing kernel.

A quad is one rectangle of faces. Faces are numbered 0..5 for +X, -X, +Y,
-Y, +Z, -Z; a face's in-plane axes (U, V) are the two other axes in
increasing order (X faces: y, z; Y faces: x, z; Z faces: x, y). A quad at
(x, y, z) with extent (du, dv) covers that face of the voxels
(x, y, z) + i*U + j*V for 0 <= i < du, 0 <= j < dv.

`ao` holds its corners (u0, v0), (u0+du, v0), (u0+du, v0+dv), (u0, v0+dv),
each 0 (darkest) to 3 (open), from the two side cells and the corner cell in
front of the face. Meshes of world chunks add `sun` and `blocklight` for the
same four corners (see `World.mesh_chunk`).

Every field is int16, so a kernel's row array is viewed as these records
without a copy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from voxedit.blocks import BUILTIN, OPAQUE, Palette
from voxedit.kernels.meshing import CULLED, GREEDY, NAIVE, mesh_padded, pad_box

MAX_SIDE = 64
METHODS = {"naive": NAIVE, "culled": CULLED, "greedy": GREEDY}

QUAD_DTYPE = np.dtype(
    [
        ("x", np.int16),
        ("y", np.int16),
        ("z", np.int16),
        ("face", np.int16),
        ("du", np.int16),
        ("dv", np.int16),
        ("block", np.int16),
        ("ao", np.int16, (4,)),
    ]
)
LIT_QUAD_DTYPE = np.dtype(QUAD_DTYPE.descr + [("sun", np.int16, (4,)), ("blocklight", np.int16, (4,))])

#: what the kernel reads as light when a mesh carries none
_NO_LIGHT = np.zeros((1, 1, 1), np.uint8)


@dataclass(frozen=True)
class SnapshotMesh:
    """The quads of a padded box, and how many faces the naive and the culled methods would draw there
    (`culled_faces` counts faces before merging)."""

    quads: np.ndarray
    naive_faces: int
    culled_faces: int


def mesh_snapshot(
    blocks: np.ndarray,
    light: np.ndarray | None = None,
    method: str = "greedy",
    depth: int = 32,
    opaque: np.ndarray | None = None,
) -> SnapshotMesh:
    """Mesh a padded snapshot: a box of block ids plus its one-cell border, laid out by `padded_shape`.

    The one entry to the meshing kernel for every caller (chunks, mesh jobs,
    far terrain, export). `depth` is the box's side along z (the layout pads
    z rows past it). With `light` (the same layout: sun in the high nibble,
    block light in the low one) the quads are LIT_QUAD_DTYPE records with
    per-corner light; without, QUAD_DTYPE records. `opaque` is the opacity
    table of the world's palette (`PaletteTables.opaque`; by default the
    built-in palette's).
    """
    code = method_code(method)
    lit = light is not None
    table = OPAQUE if opaque is None else opaque
    rows, faces, filled = mesh_padded(blocks, light if lit else _NO_LIGHT, depth, table, code, lit)
    return SnapshotMesh(as_quads(rows), naive_faces=6 * int(filled), culled_faces=int(faces))


def method_code(method: str) -> int:
    """The kernel's code for a method name; ValueError for an unknown one."""
    try:
        return METHODS[method]
    except (KeyError, TypeError):
        raise ValueError(f"unknown meshing method {method!r}; use one of {sorted(METHODS)}") from None


def as_quads(rows: np.ndarray) -> np.ndarray:
    """View kernel rows (int16, one row per quad) as QUAD_DTYPE or LIT_QUAD_DTYPE records."""
    dtype = LIT_QUAD_DTYPE if rows.shape[1] * 2 == LIT_QUAD_DTYPE.itemsize else QUAD_DTYPE
    return np.ascontiguousarray(rows).view(dtype).reshape(-1)


def mesh_voxels(voxels: np.ndarray, method: str = "greedy", palette: Palette | None = None) -> np.ndarray:
    """Quads for a box of voxels indexed [x, y, z], one record per quad; cells outside the box count as air.

    Parameters
    ----------
    voxels : 3-D integer array of block ids, each side at most 64.
    method : "naive" (every face of every non-air voxel), "culled" (faces whose
        neighbour is neither opaque nor the same block) or "greedy" (culled
        faces merged into rectangles of equal block and AO).
    palette : whose ids the voxels hold (by default the built-in palette).
    """
    method_code(method)
    palette = BUILTIN if palette is None else palette
    voxels, padded = padded_voxels(voxels, palette)
    return mesh_snapshot(padded, None, method, voxels.shape[2], palette.opaque).quads


def padded_voxels(voxels: np.ndarray, palette: Palette | None = None) -> tuple[np.ndarray, np.ndarray]:
    """`voxels` checked as `mesh_voxels` checks them (ValueError otherwise; ids of `palette`, by default
    the built-in one), as uint8, and inside a border of air laid out by `pad_box`: (voxels, padded).
    Other meshers (the GPU one) share it, so their errors are the same."""
    palette = BUILTIN if palette is None else palette
    voxels = _check_array(voxels, MAX_SIDE)
    if voxels.dtype != np.uint8:
        voxels = _check_ids(voxels, palette)
    padded, largest = pad_box(voxels)
    if largest >= len(palette) or (palette.tables.free_ids.size and palette.holds_unknown(voxels)):
        raise ValueError(f"voxels hold unknown block ids (up to {largest})")
    return voxels, padded


def validate_voxels(voxels: np.ndarray, max_side: int = MAX_SIDE, palette: Palette | None = None) -> np.ndarray:
    """`voxels` as uint8 after checking dtype, shape and block ids (entries of `palette`, by default the
    built-in one); ValueError otherwise."""
    return _check_ids(_check_array(voxels, max_side), BUILTIN if palette is None else palette)


def _check_array(voxels, max_side: int) -> np.ndarray:
    if not isinstance(voxels, np.ndarray):
        raise ValueError(f"voxels must be a numpy array, got {type(voxels).__name__}")
    if voxels.ndim != 3:
        raise ValueError(f"voxels must be 3-D [x, y, z], got shape {voxels.shape}")
    if not (np.issubdtype(voxels.dtype, np.integer) or voxels.dtype == np.bool_):
        raise ValueError(f"voxels must hold integer block ids, got dtype {voxels.dtype}")
    if max(voxels.shape) > max_side:
        raise ValueError(f"each side must be at most {max_side}, got shape {voxels.shape}")
    return voxels


def _check_ids(voxels: np.ndarray, palette: Palette) -> np.ndarray:
    if palette.holds_unknown(voxels):
        raise ValueError(f"voxels hold unknown block ids (range {voxels.min()}..{voxels.max()})")
    return voxels.astype(np.uint8, copy=False)
