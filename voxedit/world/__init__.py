"""World data: chunks of blocks and light, and the World that keeps them consistent.

How this layer works: a `World` maps chunk keys (cx, cy, cz) to `Chunk`s of
32³ cells. Reads and writes go through boxes (`get_region`/`set_region`),
which copy between chunk arrays with numpy slices; every write relights the
window it can reach and reports the chunks whose meshes changed. This layer
imports neither Qt nor wgpu.
"""

from voxedit.world.chunk import CHUNK_SIZE, WORLD_HEIGHT, Chunk, chunk_of
from voxedit.world.world import ChunkKey, ChunkMesh, World

__all__ = ["CHUNK_SIZE", "WORLD_HEIGHT", "Chunk", "ChunkKey", "ChunkMesh", "World", "chunk_of"]
