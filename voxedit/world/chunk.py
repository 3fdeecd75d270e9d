"""Chunk storage: 32³ cells, each layer either one value throughout or an array.

A chunk has two layers of one byte per cell: blocks, and light (sun in the
high nibble, block light in the low one). A layer that holds one value
everywhere, as most chunks of air or solid stone do, keeps no array: it
costs a few bytes instead of 32 KiB, and reads hand out one shared,
read-only full array per value.
"""

from __future__ import annotations

from functools import cache

import numpy as np

CHUNK_SIZE = 32
CHUNK_SHAPE = (CHUNK_SIZE, CHUNK_SIZE, CHUNK_SIZE)
CHUNK_CELLS = CHUNK_SIZE**3
WORLD_HEIGHT = 256
CHUNKS_HIGH = WORLD_HEIGHT // CHUNK_SIZE

#: the light byte of open sky: sun 15, no block light
SKY_LIGHT = 0xF0
DARK = 0


@cache
def uniform_array(value: int) -> np.ndarray:
    """A shared 32³ array filled with `value`: read it, never write it.

    It stays flagged writeable so that kernels can take it in one tuple with
    real chunk arrays (numba types read-only arrays differently).
    """
    return np.full(CHUNK_SHAPE, value, np.uint8)


class Layer:
    """One byte per cell of a chunk, stored as a single value until it varies."""

    __slots__ = ("array", "value")

    def __init__(self, value: int = 0, array: np.ndarray | None = None):
        self.value = value
        self.array = array

    def view(self) -> np.ndarray:
        """The cells as a 32³ array, for reading only (uniform layers share theirs)."""
        return uniform_array(self.value) if self.array is None else self.array

    def writable(self) -> np.ndarray:
        """The cells as an array that may be written, materialising it if needed."""
        if self.array is None:
            self.array = np.full(CHUNK_SHAPE, self.value, np.uint8)
        return self.array

    def compact(self) -> None:
        """Drop the array when every cell holds the same value."""
        array = self.array
        if array is not None:
            first = array.flat[0]
            if not (array != first).any():
                self.value = int(first)
                self.array = None

    @property
    def uniform(self) -> bool:
        return self.array is None

    @property
    def nbytes(self) -> int:
        return 0 if self.array is None else self.array.nbytes


class Chunk:
    """The blocks and light of one 32³ chunk, with a version that counts its changes."""

    __slots__ = ("blocks", "light", "version")

    def __init__(self, block: int = 0, light: int = SKY_LIGHT):
        self.blocks = Layer(block)
        self.light = Layer(light)
        self.version = 0

    @property
    def nbytes(self) -> int:
        """Bytes held for cell data: 0 for a chunk that is uniform in both layers."""
        return self.blocks.nbytes + self.light.nbytes


def chunk_of(x: int, y: int, z: int) -> tuple[int, int, int]:
    """The key of the chunk holding cell (x, y, z); floor division covers negatives."""
    return (x // CHUNK_SIZE, y // CHUNK_SIZE, z // CHUNK_SIZE)


def chunk_range(lo, hi) -> tuple[range, range, range]:
    """Chunk coordinates, per axis, of the chunks overlapping the box [lo, hi)."""
    return tuple(range(a // CHUNK_SIZE, (b - 1) // CHUNK_SIZE + 1) for a, b in zip(lo, hi))
