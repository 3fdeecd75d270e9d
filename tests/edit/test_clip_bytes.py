"""Clips from the system clipboard: anything but a clip is a ClipFormatError, refused before it costs."""

import json
import struct
import tracemalloc

import numpy as np
import pytest
import zstandard
from hypothesis import given
from hypothesis import strategies as st

from voxedit.blocks import Palette
from voxedit.edit import MAX_CLIP_CELLS, Clip, ClipFormatError

MAGIC = b"voxedit-clip\n"
PALETTE = Palette()
GOOD = Clip(
    np.array([[[0, 1], [2, 0], [3, 3]]] * 2, np.uint8),  # (2, 3, 2)
    (5, 60, -7),
    {i: PALETTE[i] for i in (1, 2, 3)},
)


def clip_bytes(meta, body: bytes | None = None) -> bytes:
    """A clip's bytes with this header (JSON text, or an object to write as JSON) and body (by default
    the zstd-compressed cells its shape asks for, all air)."""
    header = meta if isinstance(meta, str) else json.dumps(meta)
    if body is None:
        shape = json.loads(header)["shape"]
        body = zstandard.ZstdCompressor().compress(bytes(int(np.prod(shape))))
    return MAGIC + header.encode() + b"\n" + body


def rle_frame(size: int) -> bytes:
    """A zstd frame of `size` zero bytes in 4-byte RLE blocks of 128 KiB: 32 KB of it inflate to 1 GiB.
    Its header declares the size and a 128 KiB window, as a streaming compressor would write it."""
    blocks, left = [], size
    while left:
        n = min(left, 1 << 17)
        left -= n
        blocks.append(((left == 0) | 1 << 1 | n << 3).to_bytes(3, "little") + b"\0")
    return struct.pack("<I", 0xFD2FB528) + bytes([0xC0, 7 << 3]) + struct.pack("<Q", size) + b"".join(blocks)


ORIGIN = [0, 0, 0]
BAD = {
    "not-a-clip": b"PNG\r\n",
    "empty": b"",
    "no-header-line": MAGIC + b'{"shape": [1, 1, 1], "origin": [0, 0, 0]}',
    "header-not-json": clip_bytes('{"shape": [1, 1, 1], "origin": [0, 0, 0]', b""),
    "header-not-utf8": MAGIC + b'{"shape": [1, 1, 1], "origin": [0, 0, \xff]}\n',
    "header-nested-too-deep": MAGIC + b"[" * 100_000 + b"]" * 100_000 + b"\n",
    "header-a-list": clip_bytes("[1, 1, 1]", b""),
    "header-without-origin": clip_bytes({"shape": [1, 1, 1]}),
    "header-with-a-stranger": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "script": "rm"}),
    "shape-infinity": clip_bytes('{"shape": [Infinity, 1, 1], "origin": [0, 0, 0]}', b""),
    "shape-minus-infinity": clip_bytes('{"shape": [1, -Infinity, 1], "origin": [0, 0, 0]}', b""),
    "shape-nan": clip_bytes('{"shape": [NaN, 1, 1], "origin": [0, 0, 0]}', b""),
    "shape-1e999": clip_bytes('{"shape": [1e999, 1, 1], "origin": [0, 0, 0]}', b""),
    "shape-negative": clip_bytes({"shape": [-1, 1, 1], "origin": ORIGIN}, b""),
    "shape-real": clip_bytes({"shape": [2.0, 1, 1], "origin": ORIGIN}, b""),
    "shape-bool": clip_bytes({"shape": [True, 1, 1], "origin": ORIGIN}, b""),
    "shape-text": clip_bytes({"shape": ["2", 1, 1], "origin": ORIGIN}, b""),
    "shape-of-two": clip_bytes({"shape": [1, 1], "origin": ORIGIN}, b""),
    "shape-of-four": clip_bytes({"shape": [1, 1, 1, 1], "origin": ORIGIN}, b""),
    "shape-an-object": clip_bytes({"shape": {"x": 1}, "origin": ORIGIN}, b""),
    "shape-huge": clip_bytes({"shape": [2**40, 2**40, 2**40], "origin": ORIGIN}, b""),
    "shape-digits": clip_bytes('{"shape": [1' + "0" * 5000 + ', 1, 1], "origin": [0, 0, 0]}', b""),
    "shape-taller-than-the-world": clip_bytes({"shape": [1, 257, 1], "origin": ORIGIN}, b""),
    "shape-past-the-cells": clip_bytes({"shape": [4096, 256, 4096], "origin": ORIGIN}, b""),
    "origin-infinity": clip_bytes('{"shape": [1, 1, 1], "origin": [Infinity, 0, 0]}'),
    "origin-real": clip_bytes({"shape": [1, 1, 1], "origin": [0.5, 0, 0]}),
    "origin-huge": clip_bytes({"shape": [1, 1, 1], "origin": [2**70, 0, 0]}),
    "origin-null": clip_bytes({"shape": [1, 1, 1], "origin": None}),
    "blocks-a-list": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": [1]}),
    "block-id-0": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"0": PALETTE[1].to_record()}}),
    "block-id-256": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"256": PALETTE[1].to_record()}}),
    "block-id-01": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"01": PALETTE[1].to_record()}}),
    "block-id-long": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"1" * 5000: {}}}),
    "block-record-bad": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"1": {"name": "x"}}}),
    "block-emission-99": clip_bytes(
        {"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"1": {**PALETTE[1].to_record(), "emission": 99}}}
    ),
    "cells-not-zstd": clip_bytes({"shape": [2, 2, 2], "origin": ORIGIN}, b"definitely not zstd"),
    "cells-truncated": clip_bytes(
        {"shape": [2, 2, 2], "origin": ORIGIN}, zstandard.ZstdCompressor().compress(bytes(range(8)))[:-3]
    ),
    "cells-too-few": clip_bytes({"shape": [2, 2, 2], "origin": ORIGIN}, zstandard.ZstdCompressor().compress(b"\1")),
    "cells-too-many": clip_bytes({"shape": [1, 1, 1], "origin": ORIGIN}, zstandard.ZstdCompressor().compress(b"12")),
    "cells-hold-an-unlisted-id": clip_bytes(
        {"shape": [1, 1, 1], "origin": ORIGIN, "blocks": {"1": PALETTE[1].to_record()}},
        zstandard.ZstdCompressor().compress(b"\2"),
    ),
}


@pytest.mark.parametrize("data", BAD.values(), ids=BAD.keys())
def test_every_malformed_clip_is_a_clip_format_error(data):
    with pytest.raises(ClipFormatError):
        Clip.from_bytes(data)


@pytest.mark.parametrize("shape", [[1024, 256, 4096], [0, 0, 0]], ids=["a-gib-clip", "an-empty-clip"])
def test_a_32_kb_clip_whose_cells_inflate_to_a_gib_is_refused_before_anything_is_allocated(shape):
    """A zstd frame of 32 KB that inflates to 1 GiB, under a header that declares those cells (refused from
    the header) or none (refused one byte past them): both allocated 1 GiB, since the frame's declared
    size overrode `max_output_size` (and 0, an empty clip's, means no limit), and a paste of the first
    needed several times that."""
    data = clip_bytes({"shape": shape, "origin": ORIGIN}, rle_frame(2**30))
    assert len(data) < 40_000
    tracemalloc.start()
    try:
        with pytest.raises(ClipFormatError, match="too large to paste|not the 0"):
            Clip.from_bytes(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20


def test_a_clip_at_the_bound_comes_back_and_one_cell_more_is_refused_from_its_header():
    shape = (512, 256, MAX_CLIP_CELLS // (512 * 256))
    big = Clip(np.zeros(shape, np.uint8))
    assert Clip.from_bytes(big.to_bytes()).shape == shape
    with pytest.raises(ClipFormatError, match="too large"):
        Clip.from_bytes(clip_bytes({"shape": [shape[0], shape[1], shape[2] + 1], "origin": ORIGIN}, b""))


def test_a_good_clip_comes_back_whole():
    back = Clip.from_bytes(GOOD.to_bytes())
    np.testing.assert_array_equal(back.voxels, GOOD.voxels)
    assert back.origin == GOOD.origin and back.blocks == GOOD.blocks


@given(st.data())
def test_damaged_clip_bytes_are_a_clip_or_a_clip_format_error_and_nothing_else(data):
    good = GOOD.to_bytes()
    damaged = bytearray(good)
    for at, value in data.draw(st.lists(st.tuples(st.integers(0, len(good) - 1), st.integers(0, 255)), max_size=4)):
        damaged[at] = value
    cut = data.draw(st.integers(0, len(good)))
    try:
        clip = Clip.from_bytes(bytes(damaged[:cut]))
    except ClipFormatError:
        return
    assert clip.voxels.size <= MAX_CLIP_CELLS and clip.shape[1] <= 256


@given(st.binary(max_size=200), st.sampled_from([b"", MAGIC, MAGIC + b'{"shape": [1, 1, 1], "origin": [0, 0, 0]}']))
def test_random_bytes_are_never_anything_but_a_clip_format_error(tail, head):
    try:
        Clip.from_bytes(head + tail)
    except ClipFormatError:
        pass
