"""Relighting after an edit: size the window, run the kernel, write light back.

Light from a change travels at most 15 cells, except that sun falls straight
down any distance. So the window around an edited box reaches 16 cells
further in x and z (15 of spread and one margin of fixed cells), 16 above,
and below down to where any column's sky height (the top of its highest
opaque cell) was or now is, minus 16. Nothing outside it can change, and the
kernel never writes the margin.
"""

from __future__ import annotations

import numpy as np

from voxedit.blocks import EMISSION, OPAQUE
from voxedit.kernels.light import changed_cells, relight_window
from voxedit.world.chunk import WORLD_HEIGHT

REACH = 16


def relight_after_edit(world, lo, hi, old: np.ndarray, new: np.ndarray):
    """Update heights and light for the box [lo, hi) whose blocks went from `old` to `new`.

    Returns the box (lo, hi) of cells whose light was written, or None.
    """
    lowest_sky = _update_heights(world, lo, hi, old, new)
    win_lo = (lo[0] - REACH, max(-1, min(lo[1], lowest_sky) - REACH), lo[2] - REACH)
    win_hi = (hi[0] + REACH, min(WORLD_HEIGHT + 1, hi[1] + REACH), hi[2] + REACH)
    origin = np.array([lo[i] - win_lo[i] for i in range(3)], np.int64)
    sun_seeds, block_seeds = changed_cells(old, new, OPAQUE, EMISSION, origin)
    if sun_seeds.size == 0 and block_seeds.size == 0:
        return None
    blocks = world.gather(win_lo, win_hi, "blocks")
    light = world.gather(win_lo, win_hi, "light")
    box = relight_window(blocks, light, OPAQUE, EMISSION, sun_seeds, block_seeds)
    if box[3] <= box[0]:
        return None
    written_lo = tuple(int(box[i]) + win_lo[i] for i in range(3))
    written_hi = tuple(int(box[i + 3]) + win_lo[i] for i in range(3))
    inner = tuple(slice(int(box[i]), int(box[i + 3])) for i in range(3))
    world.scatter(written_lo, np.ascontiguousarray(light[inner]), "light")
    return written_lo, written_hi


def _update_heights(world, lo, hi, old, new) -> int:
    """Store the new sky heights of the box's columns; return the lowest old or new one."""
    lo_xz, hi_xz = (lo[0], lo[2]), (hi[0], hi[2])
    before = world.heights(lo_xz, hi_xz)
    changed = (OPAQUE[old] != OPAQUE[new]).any(axis=1)
    if not changed.any():
        return int(lo[1])
    solid = OPAQUE[new].astype(bool)
    has_top = solid.any(axis=1)
    top_in_box = np.where(has_top, hi[1] - np.argmax(solid[:, ::-1, :], axis=1), 0)
    after = np.where(before > hi[1], before, np.where(has_top, top_in_box, before))
    lost_top = (before > lo[1]) & (before <= hi[1]) & ~has_top
    if lost_top.any():
        after = np.where(lost_top, _tops_below(world, lo, hi), after)
    world.set_heights(lo_xz, after.astype(np.int16))
    return int(min(before.min(), after.min(), lo[1]))


def _tops_below(world, lo, hi) -> np.ndarray:
    """Sky heights of the box's columns counting only cells below the box."""
    if lo[1] == 0:
        return np.zeros((hi[0] - lo[0], hi[2] - lo[2]), np.int64)
    below = OPAQUE[world.gather((lo[0], 0, lo[2]), (hi[0], lo[1], hi[2]), "blocks")].astype(bool)
    return np.where(below.any(axis=1), lo[1] - np.argmax(below[:, ::-1, :], axis=1), 0)
