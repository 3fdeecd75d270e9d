"""Rendering without a window: into a texture, read back as an RGBA numpy image."""

from __future__ import annotations

from time import perf_counter as clock

import numpy as np
import wgpu

from voxedit.camera import Camera
from voxedit.render.frame import FrameStats
from voxedit.render.gpu import get_device
from voxedit.render.renderer import Renderer
from voxedit.render_settings import RenderSettings

OFFSCREEN_FORMAT = wgpu.TextureFormat.rgba8unorm


class OffscreenRenderer:
    """A Renderer drawing into its own texture, for `voxedit render`, screenshots and tests.

    Meshes reach `renderer` from whoever follows the world (a session's
    `feed.attach(offscreen.renderer)`).
    """

    def __init__(self):
        _, device = get_device()
        self.device = device
        self.renderer = Renderer(device, OFFSCREEN_FORMAT)

    def frame_ms(
        self, camera: Camera, size: tuple[int, int], settings: RenderSettings, frames: int, time: float = 0.0
    ) -> list[float]:
        """Wall time of `frames` frames drawn and finished on the device (no read-back), in ms."""
        texture = self.target(size)
        times = []
        for _ in range(frames):
            start = clock()
            self.renderer.draw(texture, camera, settings, time=time)
            self.finish(texture)
            times.append((clock() - start) * 1000)
        return times

    def target(self, size: tuple[int, int]) -> wgpu.GPUTexture:
        """A new texture of `size` (width, height) that `renderer.draw` can draw into and `finish` can wait on.

        For callers that time frames of their own (the bench's draw paths): they make one target and draw
        into it again and again, so that no frame pays for a texture, and the renderer keeps its view.
        """
        return self.device.create_texture(
            size=(size[0], size[1], 1),
            format=OFFSCREEN_FORMAT,
            usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC,
        )

    def render(
        self,
        camera: Camera,
        size: tuple[int, int],
        settings: RenderSettings | None = None,
        cull_camera: Camera | None = None,
        memory: dict | None = None,
        time: float = 0.0,
    ) -> tuple[np.ndarray, FrameStats]:
        """Draw one frame of `size` (width, height); returns (height x width x 4 uint8 image, stats).

        Off-screen frames are repeatable: the water's phase is `time` (seconds), not the wall clock. Chunks
        waiting for the GPU mesher are the core's to mesh first (`session.feed.gpu_queue.run()`).
        """
        texture = self.target(size)
        stats = self.renderer.draw(texture, camera, settings or RenderSettings(), cull_camera, memory, time)
        return self._read(texture, size), stats

    def finish(self, texture: wgpu.GPUTexture) -> None:
        """Wait until the device has finished every frame drawn into `texture` so far.

        It reads one pixel back: the device finishes its work in order, so the read returns once the
        frames before it are done, which is what a frame's wall time has to include.
        """
        self._read(texture, (1, 1))

    def _read(self, texture: wgpu.GPUTexture, size: tuple[int, int]) -> np.ndarray:
        """The top-left `size` of the texture as a height x width x 4 uint8 image."""
        width, height = size
        data = self.device.queue.read_texture(
            {"texture": texture, "origin": (0, 0, 0), "mip_level": 0},
            {"offset": 0, "bytes_per_row": width * 4, "rows_per_image": height},
            (width, height, 1),
        )
        return np.frombuffer(data, np.uint8).reshape(height, width, 4).copy()
