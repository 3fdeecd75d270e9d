"""Procedural terrain: `TerrainGenerator(seed)` turns chunk column coordinates into blocks.

This layer imports neither Qt nor wgpu; it writes through the World API.
"""

from voxedit.terrain.generator import TerrainGenerator

__all__ = ["TerrainGenerator"]
