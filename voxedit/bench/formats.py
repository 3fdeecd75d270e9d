"""The parsers' rows: what a small hostile file costs to import or to refuse (issue 19's targets).

A .vox file of a few hundred bytes can ask for a huge box (two one-voxel models thousands of cells apart)
or list one model a hundred thousand times; a clip on the system clipboard can declare a gigabyte in a
32 KB payload. Each row times one such file made here, and the first also its peak memory in a fresh
process, above that process once its imports are done.
"""

from __future__ import annotations

import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import zstandard

from voxedit.bench.common import Row, target_row

_PEAK_SCRIPT = """
import sys

def status(field):
    with open("/proc/self/status") as lines:
        return next(int(line.split()[1]) * 1024 for line in lines if line.startswith(field))

from voxedit.storage import import_vox
from voxedit.world import World

world = World()
try:
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")  # the peak (VmHWM) starts again from here
except OSError:
    pass
before = status("VmRSS:")
import_vox(world, sys.argv[1], (0, 0, 0))
print(status("VmHWM:") - before)
"""


def format_rows() -> list[Row]:
    """Importing a sparse scene, refusing 100,000 instances, refusing a clip bomb."""
    from voxedit.edit import Clip, ClipFormatError
    from voxedit.storage import import_vox
    from voxedit.storage.vox import VoxFormatError
    from voxedit.world import World

    folder = Path(tempfile.mkdtemp(prefix="voxedit-bench-"))
    sparse = folder / "sparse.vox"
    sparse.write_bytes(_scene([(0, 0, 0), (8191, 8191, 0)]))
    scattered = folder / "scattered.vox"
    _write_scattered(scattered)
    repeated = folder / "repeated.vox"
    repeated.write_bytes(_scene([(0, 0, 0)], copies=100_000))  # 400 KB: one group lists one node 100,000 times
    rows = [
        target_row(
            "import a .vox of two voxels 8,191 cells apart on two axes",
            _seconds(lambda: import_vox(World(), sparse, (0, 0, 0))),
            "s",
            2,
        ),
        target_row("  its peak memory above the process", _peak_mib(sparse), "MiB", 300),
        target_row(
            f"import a {scattered.stat().st_size / 1e6:.1f} MB .vox of 255,000 voxels scattered in 256³",
            _seconds(lambda: import_vox(World(), scattered, (0, 0, 0))),
            "s",
            2,
        ),
        target_row(
            "refuse a .vox that places one model 100,000 times",
            _seconds(lambda: _refused(lambda: import_vox(World(), repeated, (0, 0, 0)), VoxFormatError)),
            "s",
            2,
        ),
        Row(
            "refuse a 32 KB clip that declares 1 GiB",
            1000 * _seconds(lambda: _refused(lambda: Clip.from_bytes(_clip_bomb()), ClipFormatError)),
            "ms",
        ),
    ]
    for file in folder.iterdir():
        file.unlink()
    folder.rmdir()
    return rows


def _write_scattered(path: Path) -> None:
    """The most voxels a 1 MB file holds, each alone: every chunk of a 256³ model relit for scattered cells."""
    import numpy as np

    from voxedit.vox import default_palette, write_vox

    rng = np.random.default_rng(1)
    voxels = np.zeros((256, 256, 256), np.uint8)
    voxels.reshape(-1)[rng.choice(voxels.size, 255_000, replace=False)] = rng.integers(1, 20, 255_000)
    write_vox(path, voxels, default_palette())


def _seconds(call) -> float:
    """The best of three runs: a file's cost, not the machine's slow spells."""
    times = []
    for _ in range(3):
        started = time.perf_counter()
        call()
        times.append(time.perf_counter() - started)
    return min(times)


def _refused(call, error: type) -> None:
    try:
        call()
    except error:
        return
    raise AssertionError("the hostile input was not refused")


def _peak_mib(path: Path) -> float:
    done = subprocess.run([sys.executable, "-c", _PEAK_SCRIPT, str(path)], capture_output=True, text=True, check=True)
    return int(done.stdout.strip()) / 2**20


def _chunk(cid: bytes, content: bytes) -> bytes:
    return cid + struct.pack("<ii", len(content), 0) + content


def _string_dict(values: dict) -> bytes:
    out = struct.pack("<i", len(values))
    for text in (t.encode() for pair in values.items() for t in pair):
        out += struct.pack("<i", len(text)) + text
    return out


def _scene(positions: list[tuple[int, int, int]], copies: int = 1) -> bytes:
    """A .vox file of one one-voxel model placed at each of `positions` (file axes) by a scene graph:
    a root transform, a group listing each position's transform `copies` times, and one shape."""
    shape_node = 2 + len(positions)
    nodes = _chunk(
        b"nTRN", struct.pack("<i", 0) + _string_dict({}) + struct.pack("<4i", 1, -1, -1, 1) + _string_dict({})
    )
    nodes_of_positions = list(range(2, 2 + len(positions)))
    nodes += _chunk(
        b"nGRP",
        struct.pack("<i", 1) + _string_dict({}) + _children(nodes_of_positions * copies),
    )
    for node, position in zip(nodes_of_positions, positions):
        frame = _string_dict({"_t": " ".join(map(str, position))})
        nodes += _chunk(
            b"nTRN", struct.pack("<i", node) + _string_dict({}) + struct.pack("<4i", shape_node, -1, -1, 1) + frame
        )
    nodes += _chunk(
        b"nSHP", struct.pack("<i", shape_node) + _string_dict({}) + struct.pack("<2i", 1, 0) + _string_dict({})
    )
    model = _chunk(b"SIZE", struct.pack("<3i", 1, 1, 1)) + _chunk(b"XYZI", struct.pack("<i4B", 1, 0, 0, 0, 1))
    body = model + nodes
    return b"VOX " + struct.pack("<i", 150) + b"MAIN" + struct.pack("<ii", 0, len(body)) + body


def _children(nodes: list[int]) -> bytes:
    return struct.pack(f"<{1 + len(nodes)}i", len(nodes), *nodes)


def _clip_bomb() -> bytes:
    """A clip header declaring 1024 x 256 x 4096 cells over a 32 KB stream."""
    header = b'{"shape": [1024, 256, 4096], "origin": [0, 0, 0]}\n'
    return b"voxedit-clip\n" + header + zstandard.ZstdCompressor(level=19).compress(bytes(32 * 1024))
