"""Relighting after an edit: size the window, run the kernel, write light back.

Light from a change travels at most 15 cells, except that sun falls straight
down any distance. So the window around an edited box reaches 16 cells
further in x and z (15 of spread and one margin of fixed cells), 16 above,
and below down to where any column's sky height (the top of its highest
opaque cell) was or now is, minus 16. Nothing outside it can change, and the
kernel never writes the margin.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from voxedit.blocks import EMISSION, OPAQUE
from voxedit.kernels.light import changed_cells, light_fresh_column, relight_window
from voxedit.world.chunk import WORLD_HEIGHT, column_box

REACH = 16


@dataclass(frozen=True)
class RelightJob:
    """A copied window of blocks (as they will be) and light (as it was), and the cells that changed.

    Everything the kernel needs, owned by the job: a worker may run it.
    """

    win_lo: tuple[int, int, int]
    blocks: np.ndarray
    light: np.ndarray
    sun_seeds: np.ndarray
    block_seeds: np.ndarray
    #: (x0, x1, z0, z1) in the window when the change is a whole column replacing air (a faster, exact kernel)
    fresh_column: tuple | None = None
    #: the opacity and emission tables of the world's palette when the job was planned
    opaque: np.ndarray = field(default_factory=lambda: OPAQUE)
    emission: np.ndarray = field(default_factory=lambda: EMISSION)


@dataclass(frozen=True)
class RelightResult:
    lo: tuple[int, int, int]
    light: np.ndarray  # the written box of light

    @property
    def hi(self) -> tuple[int, int, int]:
        return tuple(a + s for a, s in zip(self.lo, self.light.shape))


def window(lo, hi, lowest_sky: int):
    """The window [win_lo, win_hi) a change of the box [lo, hi) can reach (see the module docstring)."""
    win_lo = (lo[0] - REACH, max(-1, min(lo[1], lowest_sky) - REACH), lo[2] - REACH)
    win_hi = (hi[0] + REACH, min(WORLD_HEIGHT + 1, hi[1] + REACH), hi[2] + REACH)
    return win_lo, win_hi


def plan_relight(world, lo, hi, old: np.ndarray, new: np.ndarray, lowest_sky: int) -> RelightJob | None:
    """Snapshot the window for a change of [lo, hi) from `old` to `new`; None when light cannot change.

    The world may still hold `old` there: the snapshot gets `new` either way.
    """
    win_lo, win_hi = window(lo, hi, lowest_sky)
    origin = np.array([lo[i] - win_lo[i] for i in range(3)], np.int64)
    tables = world.palette.tables
    sun_seeds, block_seeds = changed_cells(old, new, tables.opaque, tables.emission, origin)
    if sun_seeds.size == 0 and block_seeds.size == 0:
        return None
    blocks = world.grid.gather(win_lo, win_hi, "blocks")
    blocks[tuple(slice(o, o + n) for o, n in zip(origin, new.shape))] = new
    light = world.grid.gather(win_lo, win_hi, "light")
    return RelightJob(win_lo, blocks, light, sun_seeds, block_seeds, None, tables.opaque, tables.emission)


def run_relight(job: RelightJob) -> RelightResult | None:
    """Run the kernel on the job's own arrays; returns the written box of light."""
    light = job.light.copy()
    if job.fresh_column is not None:
        box = light_fresh_column(job.blocks, light, job.opaque, job.emission, *job.fresh_column)
    else:
        box = relight_window(job.blocks, light, job.opaque, job.emission, job.sun_seeds, job.block_seeds)
    if box[3] <= box[0]:
        return None
    lo = tuple(int(box[i]) + job.win_lo[i] for i in range(3))
    inner = tuple(slice(int(box[i]), int(box[i + 3])) for i in range(3))
    return RelightResult(lo, np.ascontiguousarray(light[inner]))


def plan_fresh_column(world, lo, hi, blocks: np.ndarray) -> RelightJob:
    """Snapshot the window for a whole column of `blocks` replacing air at [lo, hi)."""
    win_lo, win_hi = window(lo, hi, 0)
    origin = [lo[i] - win_lo[i] for i in range(3)]
    snapshot = world.grid.gather(win_lo, win_hi, "blocks")
    snapshot[tuple(slice(o, o + n) for o, n in zip(origin, blocks.shape))] = blocks
    empty = np.zeros(0, np.int64)
    column = (origin[0], origin[0] + blocks.shape[0], origin[2], origin[2] + blocks.shape[2])
    tables = world.palette.tables
    light = world.grid.gather(win_lo, win_hi, "light")
    return RelightJob(win_lo, snapshot, light, empty, empty, column, tables.opaque, tables.emission)


def relight_after_edit(world, lo, hi, old: np.ndarray, new: np.ndarray):
    """Update heights and light for the box [lo, hi) whose blocks went from `old` to `new`.

    Returns the box (lo, hi) of cells whose light was written, or None.
    """
    lowest_sky = update_heights(world, lo, hi, old, new)
    job = plan_relight(world, lo, hi, old, new, lowest_sky)
    result = None if job is None else run_relight(job)
    if result is None:
        return None
    world.grid.scatter(result.lo, result.light, "light")
    return result.lo, result.hi


def update_heights(world, lo, hi, old, new) -> int:
    """Store the new sky heights of the box's columns; return the lowest old or new one."""
    lo_xz, hi_xz = (lo[0], lo[2]), (hi[0], hi[2])
    before = world.heights.read(lo_xz, hi_xz)
    opaque = world.palette.opaque
    changed = (opaque[old] != opaque[new]).any(axis=1)
    if not changed.any():
        return int(lo[1])
    solid = opaque[new].astype(bool)
    has_top = solid.any(axis=1)
    top_in_box = np.where(has_top, hi[1] - np.argmax(solid[:, ::-1, :], axis=1), 0)
    after = np.where(before > hi[1], before, np.where(has_top, top_in_box, before))
    lost_top = (before > lo[1]) & (before <= hi[1]) & ~has_top
    if lost_top.any():
        after = np.where(lost_top, _tops_below(world, lo, hi), after)
    world.heights.write(lo_xz, after.astype(np.int16))
    return int(min(before.min(), after.min(), lo[1]))


def _tops_below(world, lo, hi) -> np.ndarray:
    """Sky heights of the box's columns counting only cells below the box."""
    if lo[1] == 0:
        return np.zeros((hi[0] - lo[0], hi[2] - lo[2]), np.int64)
    below = world.palette.opaque[world.grid.gather((lo[0], 0, lo[2]), (hi[0], lo[1], hi[2]), "blocks")].astype(bool)
    return np.where(below.any(axis=1), lo[1] - np.argmax(below[:, ::-1, :], axis=1), 0)


def column_heights(world, cx: int, cz: int, opaque: np.ndarray | None = None) -> np.ndarray:
    """The sky heights of chunk column (cx, cz) from its stored blocks: per (x, z), one above its highest
    opaque cell (0: none), as int16; opacity by id from `opaque` (default: the world's palette)."""
    opaque = world.palette.opaque if opaque is None else opaque
    solid = opaque[world.grid.gather(*column_box(cx, cz), "blocks")].astype(bool)
    return np.where(solid.any(axis=1), WORLD_HEIGHT - np.argmax(solid[:, ::-1, :], axis=1), 0).astype(np.int16)
