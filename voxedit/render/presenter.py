"""Drawing into a rendercanvas canvas (the window's viewport) through its wgpu context.

The canvas is taken as it comes (any rendercanvas canvas), so this module
needs wgpu but no Qt: the ui package owns the widget, this owns the drawing.
"""

from __future__ import annotations

from voxedit.camera import Camera
from voxedit.render.frame import FrameStats
from voxedit.render.gpu import adapter_summary, get_device
from voxedit.render.renderer import Renderer
from voxedit.render_settings import RenderSettings


class CanvasPresenter:
    """Configures a canvas's wgpu context once and draws frames of the uploaded meshes into it."""

    def __init__(self, canvas):
        adapter, device = get_device()
        self.adapter_name = adapter_summary(adapter)
        self._context = canvas.get_context("wgpu")
        # the plain (not sRGB) variant, as offscreen: the shader's colours are already display colours
        color_format = self._context.get_preferred_format(adapter).removesuffix("-srgb")
        self._context.configure(device=device, format=color_format)
        self.renderer = Renderer(device, color_format)

    def draw(
        self,
        camera: Camera,
        settings: RenderSettings,
        cull_camera: Camera | None = None,
        memory: dict | None = None,
    ) -> FrameStats:
        """Draw into the canvas's current texture with the meshes uploaded so far."""
        return self.renderer.draw(self._context.get_current_texture(), camera, settings, cull_camera, memory)
