"""Slow, obviously-correct flood fill in plain Python: the yardstick for `fill`."""

from collections import deque

STEPS = ((-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1))


def flood_fill_reference(blocks, start, limit):
    """The set of cells `fill.flood_fill` takes, and whether the limit cut it short."""
    target = blocks[start]
    taken = {tuple(start)}
    queue = deque([tuple(start)])
    cut_short = False
    while queue:
        cell = queue.popleft()
        for step in STEPS:
            n = tuple(c + s for c, s in zip(cell, step))
            if not all(0 <= c < size for c, size in zip(n, blocks.shape)):
                continue
            if n in taken or blocks[n] != target:
                continue
            if len(taken) == limit:
                cut_short = True
                continue
            taken.add(n)
            queue.append(n)
    return taken, cut_short
