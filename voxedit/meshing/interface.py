"""The renderer's interface as the core sees it: what a renderer offers to be shown meshes.

The session's feed (`voxedit.session.feed`) hands finished meshes to
anything of this shape and asks nothing else of it. Meshing on the GPU is a
capability a renderer declares, not one the core probes for: `gpu_mesher` is
a `ChunkMesher` where the renderer can mesh chunks itself, and None where it
cannot. The core keeps the GPU's work queue, its order, its staleness rule
and its share of a frame (`voxedit.jobs.gpu_queue`) and calls the mesher one
chunk at a time; only the render side knows how the work is done.
`voxedit.render.Renderer` (wgpu) and `voxedit.render.NullRenderer` (counts
only) implement it. This layer imports neither, nor the camera: the
arguments of `draw` and `pick` are the renderers' own.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from voxedit.blocks import PaletteTables
from voxedit.meshing.packing import PackedMesh
from voxedit.meshing.snapshots import Snapshot


@runtime_checkable
class ChunkMesher(Protocol):
    """A renderer's own mesher of world chunks (on the GPU: culled quads, lit from the snapshot's light)."""

    def mesh_chunk(self, key: tuple, snapshot: Snapshot, tables: PaletteTables) -> None:
        """Mesh one chunk's snapshot with the palette's `tables` and show the mesh under `key` from the next
        frame on, replacing what the key showed. Called on the thread that owns the renderer."""


@runtime_checkable
class ChunkRenderer(Protocol):
    """Shows meshes under keys (chunks, far terrain's tiles, ghosts) and draws them."""

    #: meshes chunks on its own (the GPU), or None
    gpu_mesher: ChunkMesher | None

    def upload(self, key, mesh: PackedMesh, origin=None, scale: int = 1, ghost=None) -> None:
        """Show `mesh` under `key` from the next frame on, replacing what the key showed."""

    def remove(self, keys) -> None:
        """Forget the meshes of these keys."""

    def clear(self) -> None:
        """Forget every mesh (another world is about to be shown)."""

    def set_palette(self, colors: np.ndarray) -> None:
        """Draw block ids in these colours, (256, 4) RGBA by id, from the next frame on."""

    def set_lines(self, segments: np.ndarray, colors: np.ndarray) -> None:
        """Overlay lines from the next frame on, replacing the last ones."""

    def draw(self, target, camera, settings, cull_camera=None, memory=None, time=None):
        """Draw one frame of what is shown; returns its FrameStats."""

    def pick(self, x: float, y: float):
        """The world point drawn at pixel (x, y) of the last frame, or None."""
