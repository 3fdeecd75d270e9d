"""MagicaVoxel .vox import and export: `read_vox(path)` and `write_vox(path, voxels, palette)`.

The implementation lives in `voxedit.storage.vox`; see its docstring for the axes and the palette.
"""

from voxedit.storage.vox import VoxFormatError, VoxModel, default_palette, read_vox, write_vox

__all__ = ["VoxFormatError", "VoxModel", "default_palette", "read_vox", "write_vox"]
