"""Mesh export: `export_glb(world, path, lo, hi)` writes the greedy mesh of a box as glTF 2.0 binary.

The implementation lives in `voxedit.storage.gltf`.
"""

from voxedit.storage.gltf import export_glb

__all__ = ["export_glb"]
