"""A chunk's two layers as a world file stores them, and the checks that decide whether to believe them.

A layer is 32³ bytes in [x, y, z] order. Its payload is one byte for a
layer that holds one value throughout, otherwise a zstandard frame of the
32,768 cells. From format 2 on, four more bytes follow: the CRC-32
(little-endian) of the layer's name, the chunk's place and the payload. So
uniform layers are covered too, and a blob that moved to another chunk or to
the other layer fails its check as surely as a flipped byte does.

A checksum catches damage, not malice: a hostile file brings valid ones. So
decoding also never trusts what a frame says about itself. A frame whose header
declares any size but 32,768 bytes is refused before anything is allocated;
a frame that declares none is read through a stream that stops one byte
past a layer; and no frame may ask for a window over 128 KiB. So one layer
never costs more than a few hundred KiB of memory, whatever the blob.

`decode_chunk` does all of this for one chunk, so a reader that loads chunks
lazily can call it when a chunk is first needed.
"""

from __future__ import annotations

import threading
import zlib

import numpy as np
import zstandard

from voxedit.blocks import BUILTIN, Palette
from voxedit.storage.errors import DamagedChunkError
from voxedit.world import CHUNK_SIZE
from voxedit.world.chunk import CHUNK_CELLS, CHUNKS_HIGH, SKY_LIGHT

CHECKSUMMED_FROM = 2  # the first format version whose layers carry a CRC-32
_MAX_WINDOW = 1 << 17
_local = threading.local()  # a decompressor per thread: they are not safe to share


def encode_layer(compressor: zstandard.ZstdCompressor, key, name: str, layer) -> bytes:
    """The stored form of layer `name` of the chunk at `key` (format 2): its payload, then its checksum."""
    return _encoded(compressor, key, name, int(layer.value) if layer.uniform else layer.view())


def encode_blocks(compressor: zstandard.ZstdCompressor, key, blocks: np.ndarray) -> tuple[bytes, bytes]:
    """The stored layers of a chunk known only by its blocks (a generated world's, whose light is made
    again from the blocks when its column is): the blocks, and open-sky light."""
    return encode_values(compressor, key, blocks, SKY_LIGHT)


def encode_values(compressor: zstandard.ZstdCompressor, key, blocks, light) -> tuple[bytes, bytes]:
    """The stored layers (format 2) of a chunk given as decoded layers: each a 32³ array or one value."""
    return _encoded(compressor, key, "blocks", blocks), _encoded(compressor, key, "light", light)


def _encoded(compressor: zstandard.ZstdCompressor, key, name: str, value) -> bytes:
    """One layer stored: one byte for one value throughout, else a zstandard frame of its cells; sealed."""
    return _sealed(key, name, bytes([value]) if isinstance(value, int) else compressor.compress(value.tobytes()))


def verify_row(path, key, blocks, light) -> None:
    """Check a stored chunk's place and checksums (format 2 and later) without decompressing it (what
    copying it as it is into another file needs): DamagedChunkError, naming the chunk, when they fail."""
    _check_place(path, key)
    for name, blob in (("blocks", blocks), ("light", light)):
        _payload(path, key, name, blob, CHECKSUMMED_FROM)


def sealed_layer(key, name: str, payload: bytes) -> bytes:
    """The stored form of a layer whose payload (one byte, or a zstandard frame of its cells) is made
    already: the payload and its checksum for chunk `key` (for files written in bulk, as the bench does)."""
    return _sealed(key, name, payload)


def _sealed(key, name: str, payload: bytes) -> bytes:
    """A payload followed by its checksum."""
    return payload + _checksum(key, name, payload).to_bytes(4, "little")


def decode_chunk(
    path, key, blocks, light, version: int, palette: Palette | None = None
) -> tuple[np.ndarray | int, np.ndarray | int]:
    """The (blocks, light) layers of a stored chunk, each a 32³ uint8 array or one value for a uniform layer.

    `path` only names the file in messages; `version` is the file's format;
    `palette` is the world's (by default the built-in one): an id it has no
    entry for is damage. Raises DamagedChunkError, naming the chunk, for a chunk
    outside the world, a failed checksum, a frame that is broken or of the
    wrong size, or a block id the palette does not have.
    """
    return decode_blocks(path, key, blocks, version, palette), _decode_layer(path, key, "light", light, version)


def decode_blocks(path, key, blocks, version: int, palette: Palette | None = None) -> np.ndarray | int:
    """The block layer of a stored chunk alone, checked as `decode_chunk` checks it (for scans that look
    at blocks only: which chunks hold an id)."""
    _check_place(path, key)
    block_layer = _decode_layer(path, key, "blocks", blocks, version)
    if (BUILTIN if palette is None else palette).holds_unknown(block_layer):
        raise DamagedChunkError(path, key, "it holds unknown block ids")
    return block_layer


def _checksum(key, name: str, payload: bytes) -> int:
    return zlib.crc32(payload, zlib.crc32(f"{name} {key[0]} {key[1]} {key[2]}".encode()))


def _check_place(path, key) -> None:
    if not (all(type(v) is int for v in key) and 0 <= key[1] < CHUNKS_HIGH):
        raise DamagedChunkError(path, key, "it lies outside the world")


def _payload(path, key, name: str, blob, version: int) -> bytes:
    """A stored layer's payload, its checksum (from format 2 on) checked and taken off."""
    if not isinstance(blob, bytes):
        raise DamagedChunkError(path, key, f"its {name} are not a blob")
    if version >= CHECKSUMMED_FROM:
        blob, stored = blob[:-4], int.from_bytes(blob[-4:], "little")
        if not blob or _checksum(key, name, blob) != stored:
            raise DamagedChunkError(path, key, f"its {name} fail their checksum")
    return blob


def _decode_layer(path, key, name: str, blob, version: int) -> np.ndarray | int:
    blob = _payload(path, key, name, blob, version)
    if len(blob) == 1:
        return blob[0]
    raw = _inflate(path, key, name, blob)
    return np.frombuffer(raw, np.uint8).reshape((CHUNK_SIZE,) * 3).copy()


def _inflate(path, key, name: str, frame: bytes) -> bytes:
    """The 32,768 cells of a zstandard frame, read with a bound whatever the frame declares."""
    try:
        declared = zstandard.get_frame_parameters(frame).content_size
        if declared not in (CHUNK_CELLS, zstandard.CONTENTSIZE_UNKNOWN):
            raise DamagedChunkError(path, key, f"its {name} declare {declared} bytes; a layer is {CHUNK_CELLS}")
        raw = _decompressor().stream_reader(frame).read(CHUNK_CELLS + 1)
    except zstandard.ZstdError as error:
        raise DamagedChunkError(path, key, f"its {name} do not decompress: {error}") from error
    if len(raw) > CHUNK_CELLS:
        raise DamagedChunkError(path, key, f"its {name} inflate past {CHUNK_CELLS} bytes, the size of a layer")
    if len(raw) < CHUNK_CELLS:
        raise DamagedChunkError(path, key, f"its {name} inflate to only {len(raw)} of {CHUNK_CELLS} bytes")
    return raw


def _decompressor() -> zstandard.ZstdDecompressor:
    if not hasattr(_local, "decompressor"):
        _local.decompressor = zstandard.ZstdDecompressor(max_window_size=_MAX_WINDOW)
    return _local.decompressor
