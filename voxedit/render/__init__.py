"""The renderer: the only package that imports wgpu, and it imports no Qt.

How this layer works: `ChunkStore` keeps every chunk's packed quads in one
shared GPU buffer; `Renderer` follows a World's change events, remeshes dirty
chunks before a frame, culls chunks against the camera frustum and draws them
with `shaders/voxel.wgsl`. `OffscreenRenderer` draws into a texture and reads
it back (`voxedit render`, tests); `CanvasPresenter` draws into the window's
rendercanvas widget.
"""

from voxedit.render.renderer import FrameStats, RenderSettings

__all__ = ["FrameStats", "RenderSettings"]
