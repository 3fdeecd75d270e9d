"""Light from scratch by plain relaxation: the yardstick for the incremental kernel.

Repeats "each cell takes the best its neighbours offer" over the whole box
until nothing changes, straight from the rules in `voxedit.kernels.light`.
Cells outside the box count as air under open sky with no block light, so a
box must leave 15 cells of clearance around anything that emits.
"""

import numpy as np


def _neighbour_max(level, outside):
    padded = np.pad(level, 1, constant_values=outside)
    # the top of the world is open sky and the bottom is dark, whatever `outside` says
    padded[:, -1, :] = outside if outside == 0 else 15
    padded[:, 0, :] = 0
    shifts = [
        padded[2:, 1:-1, 1:-1],
        padded[:-2, 1:-1, 1:-1],
        padded[1:-1, 2:, 1:-1],
        padded[1:-1, :-2, 1:-1],
        padded[1:-1, 1:-1, 2:],
        padded[1:-1, 1:-1, :-2],
    ]
    return np.maximum.reduce(shifts)


def sunlight_reference(blocks, opaque):
    """Sun per cell of a box that spans the whole world height."""
    solid = opaque[blocks].astype(bool)
    covered = np.cumsum(solid[:, ::-1, :], axis=1)[:, ::-1, :] > 0
    sky = ~covered
    level = np.where(sky, 15, 0).astype(np.int16)
    while True:
        step = np.maximum(_neighbour_max(level, 15) - 1, 0)
        new = np.where(solid, 0, np.maximum(level, np.where(sky, 15, step)))
        if np.array_equal(new, level):
            return level.astype(np.uint8)
        level = new


def blocklight_reference(blocks, opaque, emission):
    """Block light per cell of a box."""
    solid = opaque[blocks].astype(bool)
    own = emission[blocks].astype(np.int16)
    level = own.copy()
    while True:
        step = np.maximum(_neighbour_max(level, 0) - 1, 0)
        new = np.where(solid, own, np.maximum(own, step))
        if np.array_equal(new, level):
            return level.astype(np.uint8)
        level = new
