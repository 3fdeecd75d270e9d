"""The renderer: the only package that imports wgpu, and it imports no Qt. It only draws.

How this layer works: its interface is upload, remove, draw and pick, the
core's `voxedit.meshing.ChunkRenderer`, with GPU meshing as the declared
capability `gpu_mesher` (the compute shader meshes one chunk when the core's
queue asks; the queue and its budget are the core's). `Renderer` keeps
every uploaded mesh's packed quads in one shared GPU buffer (`ChunkStore`),
culls them against the camera's frustum and by the occlusion walk over the
chunk grid (`occlusion`), builds the frame's draw records over arrays
(`frame`) and draws each pass with one indirect multi-draw through
`shaders/voxel.wgsl`; `pick` draws the pixel again into a one-pixel target
that keeps the world position. Meshes come from whoever follows the world
(the session's feed, `voxedit.session.feed`); the renderer knows no world,
builds no scheduler and leaves the caller's camera alone. `OffscreenRenderer` draws
into a texture and reads it back (`voxedit render`, tests); `CanvasPresenter`
draws into the window's rendercanvas widget. `NullRenderer` has the same
interface and counts frames the same way without a GPU.

This module imports no wgpu, so the null renderer and the frame figures
load anywhere.
"""

from voxedit.render.frame import FrameStats
from voxedit.render.null import NullRenderer

__all__ = ["FrameStats", "NullRenderer"]
