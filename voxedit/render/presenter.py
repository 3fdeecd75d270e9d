"""Drawing into a rendercanvas canvas (the window's viewport) through its wgpu context.

The canvas is taken as it comes (any rendercanvas canvas), so this module
needs wgpu but no Qt: the ui package owns the widget, this owns the drawing.
"""

from __future__ import annotations

from voxedit.camera import Camera
from voxedit.jobs import Executor, MeshScheduler
from voxedit.render.gpu import adapter_summary, get_device
from voxedit.render.renderer import FrameStats, Renderer, RenderSettings
from voxedit.world import World


class CanvasPresenter:
    """Configures a canvas's wgpu context once and draws frames of a world into it."""

    def __init__(self, canvas, world: World, executor: Executor, on_meshes=None):
        adapter, device = get_device()
        self.adapter_name = adapter_summary(adapter)
        self._context = canvas.get_context("wgpu")
        # the plain (not sRGB) variant, as offscreen: the shader's colours are already display colours
        color_format = self._context.get_preferred_format(adapter).removesuffix("-srgb")
        self._context.configure(device=device, format=color_format)
        self.renderer = Renderer(device, color_format)
        self._executor = executor
        self._on_meshes = on_meshes
        self.scheduler: MeshScheduler | None = None
        self.set_world(world)

    def set_world(self, world: World) -> None:
        """Draw `world`: its chunks are meshed in the background and appear as they arrive."""
        if self.scheduler is not None:
            self.scheduler.close()
        self.renderer.set_world(world)
        self.scheduler = MeshScheduler(world, self._executor, self._apply)
        self.scheduler.request(world.chunk_keys())

    def _apply(self, results: dict) -> None:
        self.renderer.apply_meshes(results)
        if self._on_meshes is not None:
            self._on_meshes()

    def draw(self, camera: Camera, settings: RenderSettings, cull_camera: Camera | None = None) -> FrameStats:
        """Draw into the canvas's current texture with the meshes delivered so far."""
        return self.renderer.draw(self._context.get_current_texture(), camera, settings, cull_camera)
