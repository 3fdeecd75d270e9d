"""Showing a lazily opened world around the camera: mesh the stored chunks near it, drop the far meshes.

A world opened from a file reads its chunks on demand (see
`voxedit.world.sources`), so meshing every stored chunk at once would read the
whole file. Instead, like the terrain streamer, this keeps the chunk columns
within `distance` of the camera meshed, nearest first: each update asks the
mesh scheduler for the stored chunks of the nearest columns not shown yet (at
most `per_update` chunks, so a frame never waits long), and hands the keys of
columns beyond the distance plus one to `on_drop`. The snapshots the
scheduler takes read the chunks (and their neighbours) on this thread; the
meshing runs wherever the executor runs it. Edits are meshed through the
world's change events as always; `shows(key)` tells whether a mesh belongs to
a shown column.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from voxedit.jobs.mesh_jobs import MeshScheduler
from voxedit.jobs.streaming import Column, columns_within, nearest_first
from voxedit.world import CHUNK_SIZE, World
from voxedit.world.chunk import CHUNKS_HIGH


class StoredChunkStreamer:
    """Keeps the stored chunks within `distance` columns of the camera meshed, and drops far meshes."""

    def __init__(
        self,
        world: World,
        scheduler: MeshScheduler,
        distance: int = 8,
        on_drop: Callable[[list], None] | None = None,
        per_update: int = 256,
    ):
        self.world = world
        self.scheduler = scheduler
        self.distance = distance
        self.on_drop = on_drop
        self.per_update = per_update
        self.centre: Column = (0, 0)
        self.shown: set[Column] = set()  # columns whose stored chunks were handed to the scheduler

    def set_distance(self, distance: int) -> None:
        """Keep the columns within `distance` chunks meshed, from the next update on."""
        self.distance = distance

    def wanted(self, centre: Column | None = None) -> list[Column]:
        """The columns within the distance of `centre`, nearest first."""
        centre = centre or self.centre
        return nearest_first(columns_within(centre, self.distance), centre)

    @property
    def queued(self) -> int:
        """Columns within the distance not shown yet."""
        return sum(1 for c in self.wanted() if c not in self.shown)

    def shows(self, key) -> bool:
        return (key[0], key[2]) in self.shown

    def update(self, x: float, z: float, limit: int | None = -1) -> None:
        """Call often with the camera's position: mesh what came near (at most `per_update` chunks, or
        `limit`; None for no limit), drop what went far."""
        self.centre = (math.floor(x / CHUNK_SIZE), math.floor(z / CHUNK_SIZE))
        self._drop_far()
        budget = self.per_update if limit == -1 else limit
        keys, wanted = [], self.wanted()
        for column in wanted:
            if column in self.shown:
                continue
            column_keys = self.world.grid.column_keys(*column)
            if budget is not None and keys and len(keys) + len(column_keys) > budget:
                break
            self.shown.add(column)
            keys += column_keys
        self.world.cache.touch(k for c in wanted for k in ((c[0], cy, c[1]) for cy in range(CHUNKS_HIGH)))
        self.scheduler.request(keys)

    def reshow(self) -> None:
        """Mesh every shown column again (a renderer was attached, the meshing method changed)."""
        self.scheduler.request([k for c in self.shown for k in self.world.grid.column_keys(*c)])

    def _drop_far(self) -> None:
        cx, cz = self.centre
        limit = (self.distance + 1) ** 2
        far = [c for c in self.shown if (c[0] - cx) ** 2 + (c[1] - cz) ** 2 > limit]
        if not far:
            return
        self.shown.difference_update(far)
        if self.on_drop is not None:
            self.on_drop([(c[0], cy, c[1]) for c in far for cy in range(CHUNKS_HIGH)])
