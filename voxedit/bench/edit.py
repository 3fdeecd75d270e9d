"""The editing rows: brushes, selections and the clipboard with their undo, imports and palette edits.

Each is timed "to drawable": the session follows the world with the
synchronous executor, so an edit returns only once every chunk it touched is
relit, remeshed, packed and uploaded. That is the latency a click has.
The renderer is imported late: it needs wgpu, which `--no-render` runs lack.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from voxedit.bench.common import Row, hills_column, hills_world, median_us, target_row
from voxedit.blocks import block_id
from voxedit.world import CHUNK_SIZE, World
from voxedit.world.columns import light_column, put_column

#: a MagicaVoxel model beside the checkout (../shared/data/vox), timed when it is there
KNIGHT = Path(__file__).resolve().parents[3] / "shared" / "data" / "vox" / "chr_knight.vox"


def edit_rows(repeat: int) -> list[Row]:
    """Edit-to-drawable latency: brush apply, relight, remesh and pack every affected chunk, upload.

    Meshing runs on the calling thread (the synchronous executor), so the time
    is the whole path from click to GPU buffer. The spot is a chunk corner
    just above the hills, so the sky heights change too.
    """
    from voxedit.edit import Brush

    world = hills_world()
    session = _follow_on_gpu(world)
    corner = (32, 64, 32)
    rows = []
    for radius, target in ((4, 8), (8, 30)):
        add, remove = Brush("sphere", radius, "add", "stone"), Brush("sphere", radius, "remove")
        ms = median_us(lambda a=add, r=remove: (a.apply(world, corner), r.apply(world, corner)), repeat) / 2000
        rows.append(target_row(f"edit to drawable, radius-{radius} sphere at a chunk corner", ms, "ms", target))
    torch_on, torch_off = Brush("cube", 0, "add", "torch"), Brush("cube", 0, "remove")
    spot = (32, 60, 31)
    ms = median_us(lambda: (torch_on.apply(world, spot), torch_off.apply(world, spot)), repeat) / 2000
    rows.append(target_row("edit to drawable, place or remove a torch", ms, "ms", 5))
    session.close()
    return rows


def _follow_on_gpu(world: World):
    """A session that follows `world` into an off-screen renderer: every edit is remeshed and uploaded
    before it returns. Keep it while timing: a world keeps none of its subscribers alive."""
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    session = EditorSession(world)
    session.feed.attach(OffscreenRenderer().renderer)
    return session


def selection_rows(repeat: int) -> list[Row]:
    """Selections and the clipboard on the hills: copy and rotate 128³, and paste, move and fill to drawable
    (applied, relit, remeshed, packed and uploaded on this thread, as the edit rows), each beside its undo."""
    from voxedit.edit import Box, Selection, copy, fill_selection, move, paste

    world = hills_world(radius=3)
    big = Selection(Box((-64, 0, -64), (64, 128, 64)))
    rows = [target_row("copy a 128³ box", median_us(lambda: copy(world, big), repeat) / 1000, "ms", 20)]
    clip = copy(world, big)
    rows.append(target_row("rotate a 128³ clip", median_us(lambda: clip.rotated(1), repeat) / 1000, "ms", 20))
    session = _follow_on_gpu(world)
    small = copy(world, Selection(Box((-80, 10, -80), (-16, 74, -16))))
    cube = Selection(Box((-40, 10, -40), (24, 74, 24)))
    slab = Selection(Box((-64, 20, -64), (64, 84, 64)))
    operations = (
        ("paste a 64³ terrain clip (replace)", 150, lambda: paste(world, small, (16, 10, 16), "replace")),
        ("move a 64³ box by 10 cells", 250, lambda: move(world, cube, (10, 0, 0))),
        ("fill a 128 x 64 x 128 selection with stone", 400, lambda: fill_selection(world, slab, "stone")),
    )
    for name, target, operation in operations:
        done, undone = _timed_with_undo(world, operation, max(3, repeat // 4))
        rows.append(target_row(f"{name}, to drawable", done, "ms", target))
        rows.append(target_row("  its undo, to drawable", undone, "ms", f"<= {done:.0f}", undone <= done))
    session.close()
    return rows


def _timed_with_undo(world: World, operation, runs: int) -> tuple[float, float]:
    """Median ms of an edit and of its undo, each run once per round after a warm-up round."""
    done, undone = [], []
    for i in range(runs + 1):
        start = time.perf_counter()
        edit = operation()
        middle = time.perf_counter()
        edit.undo(world)
        end = time.perf_counter()
        if i:
            done.append((middle - start) * 1000)
            undone.append((end - middle) * 1000)
    return statistics.median(done), statistics.median(undone)


def palette_rows(repeat: int, gpu: bool) -> list[Row]:
    """Palette work: an exact-colour import made drawable, and colour and emission edits in a big world.

    Meshing runs on this thread (mesh and pack every chunk a change reports),
    as in the edit rows. The big world is 1,000 stored chunks (69 lit hill
    columns and the chunks their light reached); the colour edit is timed up to the renderer's palette buffer
    written (`Renderer.set_palette`, the frame excluded), or with `gpu` False up to the packed colours copied
    into a numpy array of the buffer's layout.
    """
    rows = [_import_row(repeat)] if KNIGHT.is_file() else []
    world = World()
    for cx in range(23):
        for cz in range(3):
            blocks = hills_column(cx * CHUNK_SIZE, cz * CHUNK_SIZE)
            put_column(world, cx, cz, blocks, light_column(world, cx, cz, blocks))
    set_palette = _palette_writer(gpu)
    heard = []

    def on_change(change) -> None:
        heard.append(change)
        if change.palette:
            set_palette(world.palette.packed_colors())

    world.events.changed.connect(on_change)
    shades = iter(range(10**9))
    stone = block_id("stone")
    colour_edit = lambda: world.palette.update(stone, color=(120 + next(shades) % 2, 125, 125))  # noqa: E731
    us = median_us(colour_edit, repeat)
    written = "the GPU palette buffer" if gpu else "the palette array"
    rows.append(target_row(f"colour edit, {len(world.chunk_keys()):,} chunks: to {written}", us, "us", 5000))
    rows.append(Row("  chunks it remeshes", sum(len(c.remesh) for c in heard), "chunks"))
    return rows + _emission_rows(world, heard, repeat)


def _emission_rows(world: World, heard: list, repeat: int) -> list[Row]:
    """A lamp colour's emission changed while ten lamps stand in `world`: the light they cast is redone."""
    lamp = world.palette.add((255, 230, 160), "lamp", emission=15)
    for i in range(10):
        world.set_voxel(i * 70 + 16, 60, (i % 3) * 32 + 16, lamp)
    heard.clear()
    levels = iter(range(10**9))
    emission_edit = lambda: world.palette.update(lamp, emission=15 - 12 * (next(levels) % 2))  # noqa: E731
    runs = max(5, repeat // 10)
    us = median_us(emission_edit, runs)
    held = len(world.chunks_holding({lamp}))
    rows = [target_row(f"emission edit of an id used in {held} chunks, relit", us / 1000, "ms", 30)]
    rows.append(Row("  chunks it remeshes", len(heard[-1].remesh), "chunks"))
    both = median_us(lambda: (emission_edit(), _make_drawable(world, heard[-1].remesh)), runs) / 1000
    rows.append(Row("  the same, relit, remeshed and packed on this thread", both, "ms"))
    return rows


def _import_row(repeat: int) -> Row:
    """Importing the knight with its exact colours into an empty world, up to its chunks meshed and packed."""
    from voxedit.storage import import_vox

    def import_knight() -> None:
        world = World()
        _make_drawable(world, import_vox(world, KNIGHT, (0, 64, 0)).edit.chunks)

    ms = median_us(import_knight, max(5, repeat // 10)) / 1000
    return target_row("import chr_knight.vox, exact colours, relit and remeshed", ms, "ms", 150)


def _make_drawable(world: World, keys) -> None:
    """Mesh and pack the chunks `keys` on this thread, as a mesh job would (no upload, no face connectivity)."""
    from voxedit.meshing import Snapshot, mesh

    tables = world.palette.tables
    for key in keys:
        mesh(Snapshot(*world.padded_chunk(*key), in_grid=False), tables=tables)


def _palette_writer(gpu: bool):
    """What takes a (256, 4) palette after a change: the real renderer's palette buffer, or a numpy copy."""
    if gpu:
        from voxedit.render.offscreen import OffscreenRenderer

        return OffscreenRenderer().renderer.set_palette
    buffer = np.zeros((256, 4), np.float32)

    def copy(colors: np.ndarray) -> None:
        buffer[:] = colors

    return copy
