"""First-fit range allocation inside one big buffer, with freed ranges merged.

The chunk meshes share a single GPU buffer; this keeps track of which quad
ranges are taken, so a remeshed chunk reuses freed space instead of growing
the buffer.
"""

from __future__ import annotations

import bisect


class RangeAllocator:
    """Hands out [start, start + size) ranges of a capacity that may grow."""

    def __init__(self, capacity: int):
        self.capacity = capacity
        self._free: list[tuple[int, int]] = [(0, capacity)] if capacity else []  # sorted (start, size)

    def alloc(self, size: int) -> int | None:
        """The start of a free range of `size`, or None when nothing fits (grow first)."""
        for i, (start, free) in enumerate(self._free):
            if free >= size:
                if free == size:
                    del self._free[i]
                else:
                    self._free[i] = (start + size, free - size)
                return start
        return None

    def free(self, start: int, size: int) -> None:
        """Give a range back, merging it with free neighbours."""
        if size == 0:
            return
        i = bisect.bisect(self._free, (start, size))
        self._free.insert(i, (start, size))
        if i + 1 < len(self._free) and start + size == self._free[i + 1][0]:
            self._free[i] = (start, size + self._free.pop(i + 1)[1])
        if i > 0 and self._free[i - 1][0] + self._free[i - 1][1] == start:
            prev_start, prev_size = self._free[i - 1]
            self._free[i - 1] = (prev_start, prev_size + self._free.pop(i)[1])

    def grow(self, capacity: int) -> None:
        """Extend the capacity; the new space is free."""
        self.free(self.capacity, capacity - self.capacity)
        self.capacity = capacity

    @property
    def used(self) -> int:
        return self.capacity - sum(size for _, size in self._free)
