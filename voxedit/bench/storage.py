"""The world file's rows: saving, opening, lazy opening and its peak memory.

The worlds are put in place without relighting (`_filled_world`) or written
straight into a file (`stored_world_file`), so the set-up stays a few
seconds and the rows time the storage code alone.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from voxedit.bench.common import Row, hills_column, median_us, stored_world_file, target_row
from voxedit.blocks import block_id
from voxedit.world import CHUNK_SIZE, World
from voxedit.world.palette_effects import chunks_using


def storage_rows(stored: int, edited: int) -> list[Row]:
    """Saving one changed chunk among many stored ones; saving and opening many edited chunks."""
    folder = Path(tempfile.mkdtemp(prefix="voxedit-bench-"))
    rows = [_save_one_chunk_row(folder, stored), *_save_and_open_rows(folder, edited)]
    for file in folder.iterdir():
        file.unlink()
    folder.rmdir()
    return rows


def _save_one_chunk_row(folder: Path, stored: int) -> Row:
    """An incremental save: the document follows the world, so only the changed chunk is written."""
    from voxedit.storage import WorldDocument, save_world

    big = _filled_world(stored)
    document = WorldDocument()
    document.follow(big)
    save_world(big, folder / "big.voxw", document=document)
    big.set_voxel(5, 5, 5, "glowstone")

    def toggle_and_save() -> None:
        big.set_voxel(5, 5, 5, "air" if big.get_voxel(5, 5, 5) else "glowstone")
        save_world(big, folder / "big.voxw", document=document)

    one_chunk = median_us(toggle_and_save, 5, warmup=1) / 1000
    return Row(f"save one changed chunk in a world of {stored:,} stored chunks", one_chunk, "ms")


def _save_and_open_rows(folder: Path, edited: int) -> list[Row]:
    """Every chunk written to a new file and read back eagerly, and the size that takes on disk."""
    from voxedit.storage import open_world, save_world

    world = _filled_world(edited)
    path = folder / "edited.voxw"
    save_ms = median_us(lambda: save_world(world, path, as_copy=True), 3, warmup=1) / 1000
    open_ms = median_us(lambda: open_world(path), 3, warmup=1) / 1000
    raw = edited * 2 * CHUNK_SIZE**3
    return [
        Row(f"save {edited:,} edited chunks (new file)", save_ms, "ms"),
        Row(f"open {edited:,} edited chunks", open_ms, "ms"),
        Row(
            f"  file size, {edited:,} chunks (raw blocks + light {raw / 2**20:.0f} MiB)",
            path.stat().st_size / 2**20,
            "MiB",
        ),
    ]


def _filled_world(chunks: int) -> World:
    """A world of `chunks` stored chunks of hills, put in place without relighting (the bench's set-up)."""
    world = World()
    side = int(np.ceil(np.sqrt(chunks / 2)))
    count = 0
    for cx in range(side):
        for cz in range(side):
            column = hills_column(cx * CHUNK_SIZE, cz * CHUNK_SIZE)
            for cy in (0, 1):
                if count == chunks:
                    return world
                world.grid.load((cx, cy, cz), column[:, cy * 32 : cy * 32 + 32], np.full((32, 32, 32), 0xF0, np.uint8))
                count += 1
    return world


def lazy_open_rows(stored: int, big: int) -> list[Row]:
    """Opening world files lazily: open time of a `stored`-chunk world and of a `big` one, and the peak
    memory of the first open in a fresh process."""
    from voxedit.storage import open_world

    path = stored_world_file(stored, 8)
    big_path = stored_world_file(big, 64)
    rows = []
    for chunks, file, target in ((stored, path, 1), (big, big_path, 2)):
        seconds = median_us(lambda f=file: open_world(f).source.close(), 3, warmup=1) / 1e6
        size = file.stat().st_size / 2**20
        rows.append(target_row(f"open_world, {chunks:,} stored chunks ({size:.1f} MB file)", seconds, "s", target))
    peak = _open_peak_mib(path)
    rows.append(
        target_row(f"  peak memory of that open ({stored:,}), above the process after imports", peak, "MiB", 500)
    )
    world = open_world(path)  # which chunks hold an id: what a colour's delete or opacity change asks first
    seconds = median_us(lambda: chunks_using(world, {block_id("glass")}), 3, warmup=0) / 1e6
    rows.append(Row(f"  find the chunks holding a colour, {stored:,} chunks all in the file", seconds, "s"))
    world.source.close()
    return rows


_PEAK_SCRIPT = """
import sys

def status(field):
    with open("/proc/self/status") as lines:
        return next(int(line.split()[1]) * 1024 for line in lines if line.startswith(field))

from voxedit.storage import open_world

try:
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")  # the peak (VmHWM) starts again from here: the imports' own peak is not the open's
except OSError:
    pass
base = status("VmRSS:")
world = open_world(sys.argv[1])
print(status("VmHWM:") - base)
"""


def _open_peak_mib(path: Path) -> float:
    """Peak resident memory of `open_world(path)` in a fresh process, above that process after its imports."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", _PEAK_SCRIPT, str(path)], capture_output=True, text=True, check=True)
    return int(done.stdout.strip()) / 2**20
