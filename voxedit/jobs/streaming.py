"""Streaming terrain around the camera: generate and light columns on workers, nearest and in view first.

Each column goes through two jobs: a worker generates its blocks (a pure
function of the seed); the main thread snapshots the window its light can
reach; a worker relights the snapshot; the main thread writes both back if
nothing in the window changed meanwhile (else it is planned again). Columns
in flight at the same time are at least three apart, so their windows never
share a chunk. Meshing follows through the world's change events (the mesh
scheduler). Columns beyond the render distance plus one are dropped, unless
edited.

Beyond the render distance, out to `lod_distance`, tiles of 2 x 2 columns
are drawn coarse (see `voxedit.jobs.lod`): the full-detail area is made of
whole tiles, and a tile's coarse mesh stays until all four of its columns
are in, so the two levels always meet without a gap.
"""

from __future__ import annotations

import logging
import math
import zlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from voxedit.jobs.lod import LOD_SCALE, build_lod_meshes
from voxedit.jobs.mesh_jobs import Executor
from voxedit.world import CHUNK_SIZE, World, WorldChange
from voxedit.world.chunk import CHUNKS_HIGH, WORLD_HEIGHT, chunk_keys_in, column_box
from voxedit.world.lighting import RelightJob, RelightResult, run_relight, window

log = logging.getLogger("voxedit.jobs")

Column = tuple[int, int]
#: columns in flight at once are at least this far apart: their windows then share no chunk, so one's
#: writing never makes the other's snapshot stale
MIN_APART = 3
#: a column or tile whose job failed this many times is left out (and the failure logged) instead of retried
MAX_TRIES = 2


@dataclass(frozen=True)
class ColumnPlan:
    """A generated column on its way in: its blocks, the light job (None when its light is known), the
    versions of the chunks in its light window when it was planned, and the known light."""

    column: Column
    blocks: np.ndarray
    job: RelightJob | None
    versions: dict
    light: RelightResult | None = None


class ColumnStreamer:
    """Keeps the columns within `distance` chunks of the camera generated, lit and (through events) meshed.

    While it runs it is the world's column maker: reads of columns it has not
    brought yet see air, and an edit makes its columns at once (`make_now`).
    Far columns are dropped only when they can be made again exactly: made
    by this streamer from the seed alone and never edited since. Their light
    is kept compressed, so they come back with the light their neighbours
    expect.
    """

    def __init__(
        self,
        world: World,
        executor: Executor,
        distance: int = 8,
        max_jobs: int = 2,
        on_drop: Callable[[list], None] | None = None,
        lod_distance: int = 0,
        on_lod: Callable[[list], None] | None = None,
    ):
        if world.generator is None:
            raise ValueError("streaming needs a world with a generator")
        self.world = world
        self.executor = executor
        self.distance = distance
        self.max_jobs = max_jobs
        self.on_drop = on_drop
        self.in_flight: set[Column] = set()
        self.centre: Column = (0, 0)
        self.lod_distance = lod_distance
        self.on_lod = on_lod  # on_lod(meshes) to show, on_drop(keys) also removes coarse meshes
        self.lod_tiles: dict[Column, list] = {}  # shown tiles -> their mesh keys
        self._lod_in_flight: set[Column] = set()
        self._dropped_light: dict[Column, bytes] = {}
        self._reproducible: set[Column] = set()  # made from the seed alone and not edited since: may be dropped
        self._failures: dict[tuple, int] = {}
        #: the world's generated columns, which this streamer makes from now on
        self.columns = world.columns
        self.columns.maker = self
        world.events.changed.connect(self._on_world_changed)

    def set_distance(self, distance: int, lod_distance: int) -> None:
        """Keep the columns within `distance` chunks in full detail and far terrain out to `lod_distance` (0:
        none), from the next update on."""
        self.distance = distance
        self.lod_distance = lod_distance

    def close(self) -> None:
        """Stop streaming: the world makes its missing columns itself again."""
        self.world.events.changed.disconnect(self._on_world_changed)
        if self.columns.maker is self:
            self.columns.maker = None

    def _on_world_changed(self, change: WorldChange) -> None:
        for cx, _, cz in change.edited:
            self._reproducible.discard((cx, cz))

    # ------------------------------------------------------------- status
    def wanted(self, centre: Column | None = None) -> list[Column]:
        """Columns within the render distance of `centre`, nearest first; with far terrain on, every
        column of each tile that reaches into the distance, so that the detailed area is whole tiles."""
        centre = centre or self.centre
        columns = columns_within(centre, self.distance)
        if self.lod_distance:
            columns = {c for tile in {_tile_of(c) for c in columns} for c in _columns_of(tile)}
        return nearest_first(columns, centre)

    @property
    def queued(self) -> int:
        """Columns within the distance still to generate."""
        return sum(1 for c in self.wanted() if not self.columns.is_generated(*c))

    @property
    def loaded_fraction(self) -> float:
        wanted = self.wanted()
        return sum(self.columns.is_generated(*c) for c in wanted) / len(wanted)

    # ------------------------------------------------------------- update
    def update(self, x: float, z: float, forward: tuple[float, float] = (0.0, -1.0)) -> None:
        """Call often (a few times a second) with the camera's position and ground-plane view direction."""
        self.centre = (math.floor(x / CHUNK_SIZE), math.floor(z / CHUNK_SIZE))
        self._drop_far()
        if self.lod_distance:
            self._update_far_terrain()
        for column in self._by_priority(forward):
            if len(self.in_flight) >= self.max_jobs:
                break
            if all(max(abs(column[0] - f[0]), abs(column[1] - f[1])) >= MIN_APART for f in self.in_flight):
                self._start(column)

    def _by_priority(self, forward) -> list[Column]:
        cx, cz = self.centre
        fx, fz = forward
        todo = [
            c
            for c in self.wanted()
            if not self.columns.is_generated(*c) and c not in self.in_flight and not self._given_up("column", c)
        ]

        def cost(c):
            dx, dz = c[0] - cx, c[1] - cz
            behind = dx * fx + dz * fz < 0 and dx * dx + dz * dz > 2
            return dx * dx + dz * dz + (self.distance**2 / 2 if behind else 0)

        return sorted(todo, key=cost)

    def _drop_far(self) -> None:
        cx, cz = self.centre
        limit = (self.distance + 1) ** 2
        keep = set(self.wanted())  # whole tiles when far terrain is on: they may reach past the distance
        far = [c for c in self.columns.generated() if c not in keep and (c[0] - cx) ** 2 + (c[1] - cz) ** 2 > limit]
        dropped = []
        for column in far:
            if column in self._reproducible:
                self._reproducible.discard(column)
                self._dropped_light[column] = zlib.compress(self.columns.remove(*column).tobytes(), 1)
                dropped.extend((column[0], cy, column[1]) for cy in range(CHUNKS_HIGH))
        if dropped and self.on_drop is not None:
            self.on_drop(dropped)

    # ----------------------------------------------------------- far terrain
    def _update_far_terrain(self) -> None:
        cx, cz = self.centre
        detailed = {_tile_of(c) for c in self.wanted()}
        r = self.lod_distance / LOD_SCALE
        tx, tz = _tile_of((cx, cz))
        span = range(-math.ceil(r) - 1, math.ceil(r) + 2)
        near = {(tx + dx, tz + dz) for dx in span for dz in span if dx * dx + dz * dz <= r * r}
        wanted = near - detailed
        gone = [
            t
            for t in self.lod_tiles
            if t not in near or (t in detailed and all(self.columns.is_generated(*c) for c in _columns_of(t)))
        ]
        keys = [k for t in gone for k in self.lod_tiles.pop(t)]
        if keys and self.on_drop is not None:
            self.on_drop(keys)
        busy = self.lod_tiles.keys() | self._lod_in_flight
        todo = sorted(
            (t for t in wanted if t not in busy and not self._given_up("tile", t)),
            key=lambda t: (t[0] - tx) ** 2 + (t[1] - tz) ** 2,
        )
        generator = self.world.generator
        for tile in todo[: max(0, 2 * self.max_jobs - len(self._lod_in_flight))]:
            self._lod_in_flight.add(tile)
            self.executor.submit(
                lambda t=tile, g=generator: build_lod_meshes(g, *t),
                lambda meshes, t=tile: self._lod_built(t, meshes),
                lambda error, t=tile: self._failed("tile", t, error),
            )

    def _lod_built(self, tile: Column, meshes: list) -> None:
        self._lod_in_flight.discard(tile)
        if tile in self.lod_tiles or not meshes:
            return
        self.lod_tiles[tile] = [m.key for m in meshes]
        if self.on_lod is not None:
            self.on_lod(meshes)

    # --------------------------------------------------------------- jobs
    def _start(self, column: Column) -> None:
        self.in_flight.add(column)
        generator = self.world.generator
        self.executor.submit(
            lambda c=column: generator.column(*c),
            lambda blocks, c=column: self._generated(c, blocks),
            lambda error, c=column: self._failed("column", c, error),
        )

    def _generated(self, column: Column, blocks) -> None:
        if self.columns.is_generated(*column) or column not in self.wanted():
            self.in_flight.discard(column)
            return
        plan = self._plan(column, blocks)
        self.executor.submit(
            lambda p=plan: None if p.job is None else run_relight(p.job),
            lambda light, p=plan: self._lit(p, light),
            lambda error, c=column: self._failed("column", c, error),
        )

    def _plan(self, column: Column, blocks: np.ndarray) -> ColumnPlan:
        """Snapshot what lighting the column needs, and the versions of the chunks its light can reach."""
        known = self._known_light(column)
        if known is not None:  # coming back: its light is known, and its neighbours expect it
            return ColumnPlan(column, blocks, None, {}, known)
        job = self.columns.light_job(*column, blocks)
        keys = chunk_keys_in(*window(*column_box(*column), 0))
        return ColumnPlan(column, blocks, job, {key: self.world.chunk_version(key) for key in keys})

    def _lit(self, plan: ColumnPlan, light) -> None:
        self.in_flight.discard(plan.column)
        if self.columns.is_generated(*plan.column):
            return  # an edit made it meanwhile
        if any(self.world.chunk_version(k) != v for k, v in plan.versions.items()):
            return  # its window changed meanwhile: the next update plans it again
        self._put(plan.column, plan.blocks, plan.light if light is None else light)

    def make_now(self, cx: int, cz: int) -> None:
        """Make a column on this thread (an edit is about to land in it), with its known light if it had one."""
        blocks = self.world.generator.column(cx, cz)
        known = self._known_light((cx, cz))
        if known is None:
            known = run_relight(self.columns.light_job(cx, cz, blocks))
        self._put((cx, cz), blocks, known)

    def _put(self, column: Column, blocks: np.ndarray, light) -> None:
        reproducible = not self.columns.has_edits(*column)
        self.columns.put(*column, blocks, light)
        self._dropped_light.pop(column, None)
        if reproducible:
            self._reproducible.add(column)

    def _known_light(self, column: Column) -> RelightResult | None:
        data = self._dropped_light.get(column)
        if data is None:
            return None
        light = np.frombuffer(zlib.decompress(data), np.uint8).reshape(CHUNK_SIZE, WORLD_HEIGHT, CHUNK_SIZE)
        return RelightResult(column_box(*column)[0], light.copy())

    def _failed(self, kind: str, item: Column, error: BaseException) -> None:
        """A column's or a far tile's job failed: it is tried again on a later update, or, after
        MAX_TRIES, left out and the error logged (the window shows it)."""
        (self.in_flight if kind == "column" else self._lod_in_flight).discard(item)
        tries = self._failures[(kind, item)] = self._failures.get((kind, item), 0) + 1
        if tries >= MAX_TRIES:
            log.error("streaming gave up on %s %s after %d failures", kind, item, tries, exc_info=error)

    def _given_up(self, kind: str, item: Column) -> bool:
        return self._failures.get((kind, item), 0) >= MAX_TRIES


def columns_within(centre: Column, distance: int) -> set[Column]:
    """The columns whose centres lie within `distance` columns of `centre`'s (a disc)."""
    cx, cz = centre
    ring = range(-distance, distance + 1)
    return {(cx + dx, cz + dz) for dx in ring for dz in ring if dx * dx + dz * dz <= distance * distance}


def nearest_first(columns, centre: Column) -> list[Column]:
    cx, cz = centre
    return sorted(columns, key=lambda c: (c[0] - cx) ** 2 + (c[1] - cz) ** 2)


def _tile_of(column: Column) -> Column:
    return (column[0] // LOD_SCALE, column[1] // LOD_SCALE)


def _columns_of(tile: Column) -> list[Column]:
    return [(tile[0] * LOD_SCALE + i, tile[1] * LOD_SCALE + j) for i in range(LOD_SCALE) for j in range(LOD_SCALE)]
