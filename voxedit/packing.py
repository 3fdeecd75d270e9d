"""The GPU quad format under its first name: `voxedit.meshing.packing` holds it (the bit layout is there)."""

from voxedit.meshing.packing import WORDS_PER_QUAD, PackedMesh, empty_mesh, flip_diagonal, pack_mesh, pack_quads
from voxedit.meshing.snapshots import chunk_connectivity

__all__ = [
    "WORDS_PER_QUAD",
    "PackedMesh",
    "chunk_connectivity",
    "empty_mesh",
    "flip_diagonal",
    "pack_mesh",
    "pack_quads",
]
