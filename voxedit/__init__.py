"""voxedit: a voxel editor with a chunked world, greedy meshing with ambient
occlusion and flood-fill light.

Layers, each importing only those before it: blocks and kernels (numba over
plain arrays), meshing, world; later the renderer (the only wgpu importer)
and the ui (the only PySide6 importer).
"""

__version__ = "0.1.0"
