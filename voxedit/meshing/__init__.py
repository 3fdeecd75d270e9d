"""Meshing: voxels in, quads out, in the records the CPU reads and the records the GPU draws.

How this layer works: `quads` holds the quad records and the one entry to
the numba kernel (`mesh_snapshot`; `mesh_voxels` for a plain box of
voxels), `packing` the GPU's 12-byte format, and `snapshots` the editor's
one mesh entry, `mesh(snapshot, method, tables)`: a padded chunk (or far
terrain's slab, or a ghost's piece) straight to a `PackedMesh`, which the
mesh jobs, far terrain and the null renderer call. `interface` says what a
renderer offers to be shown meshes (`ChunkRenderer`, with GPU meshing as the
explicit `gpu_mesher` capability). Below the world: it sees arrays, the
palette's tables and the kernels, never a World, Qt or wgpu.
"""

from voxedit.meshing.interface import ChunkMesher, ChunkRenderer
from voxedit.meshing.packing import WORDS_PER_QUAD, PackedMesh, empty_mesh, flip_diagonal, pack_mesh, pack_quads
from voxedit.meshing.quads import (
    LIT_QUAD_DTYPE,
    MAX_SIDE,
    METHODS,
    QUAD_DTYPE,
    SnapshotMesh,
    as_quads,
    mesh_snapshot,
    mesh_voxels,
    method_code,
    padded_voxels,
    validate_voxels,
)
from voxedit.meshing.snapshots import Snapshot, chunk_connectivity, mesh, mesh_pieces

__all__ = [
    "LIT_QUAD_DTYPE",
    "MAX_SIDE",
    "METHODS",
    "QUAD_DTYPE",
    "WORDS_PER_QUAD",
    "ChunkMesher",
    "ChunkRenderer",
    "PackedMesh",
    "Snapshot",
    "SnapshotMesh",
    "as_quads",
    "chunk_connectivity",
    "empty_mesh",
    "flip_diagonal",
    "mesh",
    "mesh_pieces",
    "mesh_snapshot",
    "mesh_voxels",
    "method_code",
    "pack_mesh",
    "pack_quads",
    "padded_voxels",
    "validate_voxels",
]
