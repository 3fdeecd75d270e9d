"""Procedural terrain: `TerrainGenerator(seed)` turns chunk column coordinates into blocks.

This layer imports neither Qt nor wgpu; it writes through the World API.
"""

from voxedit.terrain.generator import TerrainGenerator, spawn_camera

__all__ = ["TerrainGenerator", "spawn_camera"]
