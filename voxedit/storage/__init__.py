"""Storage: the SQLite world file and its document, MagicaVoxel .vox, glTF export and palette files (.gpl,
palette .png), one module per format.

This layer imports neither Qt nor wgpu. Of the world file's calls, only
`lock_world` takes the lock an editor holds while a world is open;
`open_world` never does, and `save_world` takes the lock for the length of a
save unless this process holds it already. Opening is lazy: chunks are read
from the file as the world needs them (`StoredChunks`), so a read-only copy
of a world another editor holds, which may change under it, is `open_copy`:
read from a private snapshot, so the other editor's saves never show in it.
"""

from voxedit.storage.chunk_codec import decode_chunk
from voxedit.storage.document import FileIdentity, WorldDocument
from voxedit.storage.errors import DamagedChunkError, WorldFileError, WorldLockedError, WorldReplacedError
from voxedit.storage.palette_files import PaletteFileError, read_palette, write_palette
from voxedit.storage.stored_chunks import StoredChunks
from voxedit.storage.vox_import import ImportResult, export_vox, import_vox, read_vox_clip
from voxedit.storage.world_file import (
    FORMAT_VERSION,
    SUFFIX,
    open_copy,
    open_document,
    open_world,
    read_file_ids,
    save_world,
    stored_keys,
)
from voxedit.storage.world_lock import WorldLock, lock_world
from voxedit.storage.world_meta import MetadataWarning, validate_metadata

__all__ = [
    "FORMAT_VERSION",
    "SUFFIX",
    "DamagedChunkError",
    "FileIdentity",
    "ImportResult",
    "MetadataWarning",
    "PaletteFileError",
    "StoredChunks",
    "WorldDocument",
    "WorldFileError",
    "WorldLock",
    "WorldLockedError",
    "WorldReplacedError",
    "decode_chunk",
    "export_vox",
    "import_vox",
    "lock_world",
    "open_copy",
    "open_document",
    "open_world",
    "read_file_ids",
    "read_palette",
    "read_vox_clip",
    "save_world",
    "stored_keys",
    "validate_metadata",
    "write_palette",
]
