"""What a change of a world's palette does to the world: light and meshes where the changed ids are used.

A colour or a name changes nothing stored: the renderer's palette buffer
shows it, so such a change remeshes nothing. An entry that moves between the
opaque and the blended pass changes how the chunks that hold it are packed,
and only those. An entry whose emission changes is relit around its cells;
one whose opacity changes also changes the sky heights of its columns, and
the faces and AO of its neighbours (so the chunks around it are remeshed).

The chunks in memory that hold an id are found by one vectorised pass over
the grid's pool (`chunks_holding`); `chunks_using` adds the stored chunks
not read in, which the world's chunk source reads one at a time and does
not keep. Before relighting, the source brings in what the relight reads
(a world file's chunks lit under the old palette). The light is remade by the edit kernel
(`relight_window`) with the new tables, seeded with the cells that hold the
changed ids, as if those cells had changed block: one window per chunk
column, around the box of those cells and sized as for an edit
(`lighting.window`). Relighting one column's window after another is exact:
a window's run may leave wrong light only where it is fed by changed cells
of a later window (their stored light is still the old one), and that
window's removal pass, which starts from those very cells, takes it back.
"""

from __future__ import annotations

import numpy as np

from voxedit.blocks import MAX_BLOCKS, PaletteChange
from voxedit.kernels.gather import slots_holding
from voxedit.world import lighting
from voxedit.world.chunk import CHUNK_SIZE, CHUNKS_HIGH, chunk_keys_in

_NEIGHBOURS = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]


def apply(world, change: PaletteChange) -> tuple[set, set]:
    """Relight `world` after `change` of its palette; returns (chunks to remesh, chunks whose light was written)."""
    world.columns.prepare_relight(change)
    if change.colours_only:
        return set(), set()
    holding = chunks_holding(world, change.relight | change.remesh)
    remesh, written = set(holding), set()
    if change.opacity:
        remesh |= {
            (cx + dx, cy + dy, cz + dz)
            for cx, cy, cz in holding
            for dx, dy, dz in _NEIGHBOURS
            if 0 <= cy + dy < CHUNKS_HIGH
        }
    if not (change.relight and holding):
        return remesh, written
    heights = _update_heights(world, holding) if change.opacity else {}
    sun, block = _mask(change.opacity), _mask(change.relight)
    columns: dict[tuple[int, int], list] = {}
    for key in sorted(holding):
        columns.setdefault((key[0], key[2]), []).append(key)
    for column, keys in columns.items():
        box = _relight_column(world, keys, sun, block, heights.get(column))
        if box is not None:
            lo, hi = box
            written |= chunk_keys_in(lo, hi)
            remesh |= chunk_keys_in(tuple(a - 1 for a in lo), tuple(b + 1 for b in hi))
    return remesh, written


def chunks_holding(world, ids) -> set:
    """Keys of the chunks in memory whose blocks hold any of `ids` (one vectorised pass over the pool)."""
    wanted = {int(i) for i in ids}
    grid = world.grid
    found, keys, slots = set(), [], []
    for key, chunk in grid.chunks.items():
        layer = chunk.blocks
        if layer.slot < 0:
            if layer.value in wanted:
                found.add(key)
        else:
            keys.append(key)
            slots.append(layer.slot)
    if slots and wanted:
        ids = np.array(sorted(wanted), np.uint8)
        hits = slots_holding(grid.block_pool.data, np.array(slots, np.int64), ids)
        found.update(k for k, hit in zip(keys, hits) if hit)
    return found


def chunks_using(world, ids) -> set:
    """Keys of every stored chunk whose blocks hold any of `ids`: the ones in memory (`chunks_holding`)
    and the ones the world's source still holds (a lazily opened world's unread chunks, a generated
    world's edits of columns not made yet), read one at a time and not kept."""
    wanted = _mask(int(i) for i in ids)
    return chunks_holding(world, ids) | set(world.columns.holding(wanted))


def _mask(ids) -> np.ndarray:
    mask = np.zeros(MAX_BLOCKS, bool)
    mask[list(ids)] = True
    return mask


def _update_heights(world, holding) -> dict:
    """Store the new sky heights of every column that holds a chunk of `holding`; returns column ->
    (heights before, heights after), 32 x 32 each."""
    heights = {}
    for cx, cz in {(k[0], k[2]) for k in holding}:
        lo_xz = (cx * CHUNK_SIZE, cz * CHUNK_SIZE)
        before = world.heights.read(lo_xz, (lo_xz[0] + CHUNK_SIZE, lo_xz[1] + CHUNK_SIZE))
        after = lighting.column_heights(world, cx, cz)
        world.heights.write(lo_xz, after)
        heights[(cx, cz)] = (before, after)
    return heights


def _relight_column(world, keys, sun: np.ndarray, block: np.ndarray, heights):
    """Relight around the cells of `block` ids in these chunks of one column; returns the written box."""
    lo, hi = _cells_box(world, keys, block)
    if lo is None:
        return None
    lowest = lo[1]
    if heights is not None:
        x0, z0 = lo[0] - keys[0][0] * CHUNK_SIZE, lo[2] - keys[0][2] * CHUNK_SIZE
        x1, z1 = x0 + hi[0] - lo[0], z0 + hi[2] - lo[2]
        lowest = min(lowest, *(int(h[x0:x1, z0:z1].min()) for h in heights))
    reach = lighting.REACH
    world.columns.ensure((lo[0] - reach, 0, lo[2] - reach), (hi[0] + reach, 1, hi[2] + reach))
    win_lo, win_hi = lighting.window(lo, hi, lowest)
    blocks = world.grid.gather(win_lo, win_hi, "blocks")
    origin = [a - w for a, w in zip(lo, win_lo)]
    cells = blocks[tuple(slice(o, o + b - a) for o, a, b in zip(origin, lo, hi))]
    tables = world.palette.tables
    job = lighting.RelightJob(
        win_lo,
        blocks,
        world.grid.gather(win_lo, win_hi, "light"),
        _packed(sun[cells], origin),
        _packed(block[cells], origin),
        None,
        tables.opaque,
        tables.emission,
    )
    result = lighting.run_relight(job)
    if result is None:
        return None
    world.grid.scatter(result.lo, result.light, "light")
    return result.lo, result.hi


def _cells_box(world, keys, block: np.ndarray):
    """The box [lo, hi) of the cells of these chunks that hold a `block` id, or (None, None)."""
    lo, hi = None, None
    for key in keys:
        hit = block[world.chunk(key).blocks.view()]
        if not hit.any():
            continue
        where = [np.flatnonzero(hit.any(axis=axes)) for axes in ((1, 2), (0, 2), (0, 1))]
        a = [int(w[0]) + k * CHUNK_SIZE for w, k in zip(where, key)]
        b = [int(w[-1]) + 1 + k * CHUNK_SIZE for w, k in zip(where, key)]
        lo = a if lo is None else [min(u, v) for u, v in zip(lo, a)]
        hi = b if hi is None else [max(u, v) for u, v in zip(hi, b)]
    return (None, None) if lo is None else (tuple(lo), tuple(hi))


def _packed(mask: np.ndarray, origin) -> np.ndarray:
    """The cells of `mask` as the light kernel's queue entries (x | y << 10 | z << 20, window coordinates)."""
    x, y, z = (np.nonzero(mask)[axis].astype(np.int64) + origin[axis] for axis in range(3))
    return x | (y << 10) | (z << 20)
