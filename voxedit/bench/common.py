"""What every area's rows share: the row, the median timer, the table, and the worlds they are timed on.

The hills (`hills_world`, `hills_column`) come from `voxedit.demo`, so the
figures are measured on a scene people see; `stored_world_file` makes the big
world files of the lazy-open and streaming rows once and caches them.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from voxedit.blocks import block_id
from voxedit.demo import hills_column, hills_world
from voxedit.world import CHUNK_SIZE, World

__all__ = [
    "STORED_LAYOUT",
    "Row",
    "format_table",
    "hills_column",
    "hills_world",
    "median_us",
    "stored_world_file",
    "target_row",
]


@dataclass
class Row:
    """One line of the table: a figure, its unit and, where there is one, its target and whether it met it."""

    name: str
    value: float | None
    unit: str
    target: str = ""
    met: bool | None = None


def median_us(fn: Callable[[], object], repeat: int, warmup: int = 3) -> float:
    """Median wall time of `fn` in microseconds, after `warmup` untimed calls (the JIT compiles in those)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


def target_row(name: str, value: float, unit: str, target=None, higher_is_better: bool = False) -> Row:
    """A row judged against `target`: a number (met when `value` is at most it, or at least it when
    `higher_is_better`), a string worked out in the run (then `higher_is_better` is the caller's verdict),
    or None for no target."""
    if target is None:
        return Row(name, value, unit)
    if isinstance(target, str):
        return Row(name, value, unit, target, higher_is_better)
    met = value >= target if higher_is_better else value <= target
    return Row(name, value, unit, f"{'>=' if higher_is_better else '<='} {target:g}", met)


def format_table(rows: list[Row]) -> str:
    """The rows as the aligned text table `voxedit bench` prints."""
    width = max(len(r.name) for r in rows)
    lines = [f"{'benchmark':<{width}}  {'median':>12}  {'unit':<8} {'target':<10} ok", "-" * (width + 40)]
    for r in rows:
        ok = "" if r.met is None else ("yes" if r.met else "NO")
        value = "" if r.value is None else f"{r.value:,.1f}" if isinstance(r.value, float) else f"{r.value:,}"
        lines.append(f"{r.name:<{width}}  {value:>12}  {r.unit:<8} {r.target:<10} {ok}")
    return "\n".join(lines)


#: bump when the layout of the stored-chunk worlds changes: the cached files are then made again
STORED_LAYOUT = 2  # 2: format-4 files (an older voxedit cannot read them, so it keeps its own)


def stored_world_file(chunks: int, surface_every: int, folder: Path | None = None) -> Path:
    """A world file of `chunks` stored chunks, made in a few seconds and cached in the temp folder.

    The world is a plain (not generated) land of chunk columns 1 to 3 chunks
    high, of uniform stone, dirt or sand (one byte a layer, as most stored
    chunks are), one column in `surface_every` topped by one of nine hill
    chunks (compressed blocks and light, cut from the demo's lit hills). Rows
    are written directly: the few payloads are compressed once and each row
    only gets its own checksums. The camera looks over the middle.
    """
    import sqlite3

    from voxedit.storage import WorldDocument, save_world

    folder = folder or Path(tempfile.gettempdir()) / "voxedit-bench"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"stored-{chunks}-{surface_every}-v{STORED_LAYOUT}.voxw"
    if path.exists():
        return path
    side = int(np.ceil(np.sqrt(chunks / (2 + 1 / surface_every))))
    centre = side * CHUNK_SIZE / 2
    camera = {"x": centre, "y": 140.0, "z": centre, "yaw": 90.0, "pitch": -30.0}
    part = path.with_name(path.name + ".part")
    part.unlink(missing_ok=True)
    save_world(World(), part, document=WorldDocument(metadata={"camera": camera}))
    connection = sqlite3.connect(part)
    connection.execute("PRAGMA journal_mode = OFF")
    connection.execute("PRAGMA synchronous = OFF")
    rows = _stored_rows(chunks, surface_every, side)
    connection.executemany("INSERT INTO chunks (cx, cy, cz, blocks, light) VALUES (?, ?, ?, ?, ?)", rows)
    connection.commit()
    connection.close()
    part.rename(path)
    return path


def _stored_rows(chunks: int, surface_every: int, side: int):
    """The `chunks` table rows of `stored_world_file`, column by column over a `side` x `side` square."""
    import zlib

    from voxedit.storage.chunk_codec import sealed_layer

    surfaces = _hill_surfaces()
    grounds = [bytes([block_id(name)]) for name in ("stone", "dirt", "sand")]
    made = 0
    for cx in range(side):
        for cz in range(side):
            high = 1 + (zlib.crc32(b"%d %d" % (cx // 3, cz // 3)) % 3)
            column = [(grounds[(cx // 5 + cz // 7) % 3], b"\x00")] * high
            if (cx * 7 + cz * 3) % surface_every == 0:
                column.append(surfaces[(cx + 3 * cz) % len(surfaces)])
            for cy, (blocks, light) in enumerate(column):
                if made == chunks:
                    return
                key = (cx, cy, cz)
                yield (*key, sealed_layer(key, "blocks", blocks), sealed_layer(key, "light", light))
                made += 1


def _hill_surfaces() -> list[tuple[bytes, bytes]]:
    """The nine surface chunks of the lit demo hills, each as (blocks, light) compressed once."""
    import zstandard

    hills = hills_world(radius=1)
    compressor = zstandard.ZstdCompressor(level=3)
    return [
        tuple(
            compressor.compress(np.ascontiguousarray(getattr(hills.chunk((cx, 1, cz)), n).view()).tobytes())
            for n in ("blocks", "light")
        )
        for cx in (-1, 0, 1)
        for cz in (-1, 0, 1)
    ]
