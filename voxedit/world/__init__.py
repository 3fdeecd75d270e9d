"""World data: chunks of blocks and light, and the World that keeps them consistent.

How this layer works: a `World` maps chunk keys (cx, cy, cz) to `Chunk`s of
32³ cells, kept in its grid (`grid`). Reads and writes go through boxes
(`get_region`/`set_region`), which copy between chunk arrays with numpy
slices; every write relights the window it can reach and emits what changed
(a `WorldChange`) on `world.events.changed`. What the world lacks it asks of
one chunk source (`world.columns`): nothing, a world file read lazily
(`sources`), or the terrain generator with or without a file's edits
(`columns`). What a file needs beyond the cells (path, metadata, unsaved
chunks) is not kept here but in `voxedit.storage`. This layer imports
neither Qt nor wgpu.
"""

from voxedit.world.chunk import CHUNK_SIZE, WORLD_HEIGHT, Chunk, chunk_of
from voxedit.world.columns import ColumnMaker, EditedColumns, GeneratedColumns
from voxedit.world.sources import ChunkFile, ChunkSource, FileChunks, NoChunks
from voxedit.world.world import ChunkKey, World, WorldChange

__all__ = [
    "CHUNK_SIZE",
    "WORLD_HEIGHT",
    "Chunk",
    "ChunkKey",
    "ChunkFile",
    "ChunkSource",
    "ColumnMaker",
    "EditedColumns",
    "FileChunks",
    "GeneratedColumns",
    "NoChunks",
    "World",
    "WorldChange",
    "chunk_of",
]
