"""`voxedit bench`: medians of the core's hot paths after JIT warm-up, beside their targets.

Run as `voxedit bench` or `python -m voxedit.bench`; `--quick` takes fewer
repetitions (for smoke tests), `--json` prints the rows as JSON, and
`--no-render` skips the rows that need a GPU adapter.

How this package works: one module per area returns its rows, a list of
`Row` (a figure, its unit, and its target when it has one): `core` (meshing,
light, memory), `edit` (brushes, selections, imports, palette edits),
`storage` (saving and opening world files), `render` (draw paths, occlusion
culling, the GPU mesher) and `streaming` (new land and stored worlds flown
over). `common` holds what they share: the median timer, the table and the
worlds they are timed on. `main` runs the areas in one fixed order, so tables
of two runs line up row by row. Only `render`, `streaming` and `edit` touch
the renderer, through its public API, and import it late: the other rows run
where wgpu is missing.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict

from voxedit.bench.common import (
    STORED_LAYOUT,
    Row,
    format_table,
    hills_column,
    hills_world,
    median_us,
    stored_world_file,
    target_row,
)
from voxedit.bench.core import core_rows
from voxedit.bench.edit import edit_rows, palette_rows, selection_rows
from voxedit.bench.formats import format_rows
from voxedit.bench.render import CAVE_VIEW, LOW_VIEW, gpu_mesher_rows, occlusion_rows, render_rows
from voxedit.bench.storage import lazy_open_rows, storage_rows
from voxedit.bench.streaming import stored_render_rows, streaming_rows

__all__ = [
    "CAVE_VIEW",
    "LOW_VIEW",
    "STORED_LAYOUT",
    "Row",
    "core_rows",
    "edit_rows",
    "format_rows",
    "format_table",
    "gpu_mesher_rows",
    "hills_column",
    "hills_world",
    "lazy_open_rows",
    "main",
    "median_us",
    "occlusion_rows",
    "palette_rows",
    "render_rows",
    "selection_rows",
    "storage_rows",
    "stored_render_rows",
    "stored_world_file",
    "streaming_rows",
    "target_row",
]


def main(argv: list[str] | None = None) -> int:
    """Run every area's rows (the GPU ones unless `--no-render`) and print them as a table or as JSON."""
    parser = argparse.ArgumentParser(prog="voxedit bench", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few repetitions, for a smoke test")
    parser.add_argument("--json", action="store_true", help="print rows as JSON")
    parser.add_argument("--no-render", action="store_true", help="skip the rows that need a GPU adapter")
    args = parser.parse_args(argv)
    quick = args.quick
    rows = core_rows(repeat=5 if quick else 200)
    rows += palette_rows(repeat=5 if quick else 200, gpu=not args.no_render)
    rows += storage_rows(stored=500 if quick else 5000, edited=100 if quick else 1000)
    rows += lazy_open_rows(stored=10_000 if quick else 100_000, big=100_000 if quick else 1_000_000)
    rows += format_rows()
    if not args.no_render:
        rows += _render_rows(quick)
    print(json.dumps([asdict(r) for r in rows], indent=1) if args.json else format_table(rows))
    return 0


def _render_rows(quick: bool) -> list[Row]:
    """The rows that draw or mesh on the GPU adapter, in the table's order."""
    rows = edit_rows(repeat=5 if quick else 30)
    rows += selection_rows(repeat=5 if quick else 40)
    rows += render_rows(radius=2 if quick else 8, frames=3 if quick else 20)
    rows += occlusion_rows(distance=3 if quick else 8, frames=2 if quick else 5)
    rows += gpu_mesher_rows(repeat=5 if quick else 30, radius=1 if quick else 2)
    rows += streaming_rows(distance=2 if quick else 8, fly_seconds=3 if quick else 20)
    rows += stored_render_rows(stored=10_000 if quick else 100_000, fly_seconds=3 if quick else 20)
    return rows
