"""The 3-D viewport: rendercanvas's Qt widget, the fly camera and the frame loop.

Keys held down move the camera on a 60 Hz timer by speed x elapsed time, so
movement does not depend on the frame rate. Dragging looks around; the wheel
changes the flying speed. Frames are drawn on demand: after input, after a
world change, and while keys are held.
"""

from __future__ import annotations

import time
from dataclasses import replace

from PySide6 import QtCore
from rendercanvas.qt import QRenderWidget

from voxedit.camera import Camera
from voxedit.render.presenter import CanvasPresenter
from voxedit.render.renderer import FrameStats, RenderSettings
from voxedit.world import World

MOVE_KEYS = {
    "w": (1, 0, 0),
    "s": (-1, 0, 0),
    "d": (0, 1, 0),
    "a": (0, -1, 0),
    " ": (0, 0, 1),
    "e": (0, 0, 1),
    "shift": (0, 0, -1),
    "q": (0, 0, -1),
}
LOOK_DEGREES_PER_PIXEL = 0.25
SPEED_RANGE = (1.0, 400.0)


class Viewport(QtCore.QObject):
    """Owns the canvas widget, the camera and the render settings of the window."""

    frame_drawn = QtCore.Signal(object)  # FrameStats

    def __init__(self, world: World, camera: Camera | None = None, parent=None):
        super().__init__(parent)
        self.canvas = QRenderWidget(parent, present_method="bitmap", update_mode="ondemand", max_fps=60)
        self.canvas.setMinimumSize(320, 200)
        self.presenter = CanvasPresenter(self.canvas, world)
        self.camera = camera or Camera()
        self.settings = RenderSettings()
        self.cull_camera: Camera | None = None  # set while culling is frozen
        self.speed = 20.0  # blocks per second
        self.frames_drawn = 0
        self._held: set[str] = set()
        self._drag_from: tuple[float, float] | None = None
        self._last_tick = time.perf_counter()
        self._last_frame = None
        self.last_stats = FrameStats()
        self.canvas.add_event_handler(
            self._on_canvas_event, "key_down", "key_up", "pointer_down", "pointer_move", "pointer_up", "wheel"
        )
        self._timer = QtCore.QTimer(self)
        self._timer.setInterval(16)
        self._timer.timeout.connect(self._on_timer_tick)
        self._timer.start()
        self._world = world
        world.add_listener(self._on_world_changed)
        self.canvas.request_draw(self._draw_frame)

    # ---------------------------------------------------------------- frames
    def request_draw(self) -> None:
        self.canvas.request_draw()

    def _draw_frame(self) -> None:
        now = time.perf_counter()
        stats = self.presenter.draw(self.camera, self.settings, self.cull_camera)
        if self._last_frame is not None:
            stats.frame_ms = (now - self._last_frame) * 1000
        self._last_frame = now
        self.frames_drawn += 1
        self.last_stats = stats
        self.frame_drawn.emit(stats)

    def set_world(self, world: World) -> None:
        self._world.remove_listener(self._on_world_changed)
        self._world = world
        world.add_listener(self._on_world_changed)
        self.presenter.set_world(world)
        self.request_draw()

    def _on_world_changed(self, _keys) -> None:
        self.request_draw()

    def shutdown(self) -> None:
        """Stop the timer and stop following the world: the canvas is going away."""
        self._timer.stop()
        self._world.remove_listener(self._on_world_changed)
        self.canvas.close()

    def set_setting(self, name: str, value) -> None:
        self.settings = replace(self.settings, **{name: value})
        self.request_draw()

    def set_culling_frozen(self, frozen: bool) -> None:
        """Stop the culling camera where it is (True) while the view camera flies on."""
        self.cull_camera = replace(self.camera) if frozen else None
        self.request_draw()

    # ----------------------------------------------------------------- input
    def _on_canvas_event(self, event: dict) -> None:
        kind = event["event_type"]
        if kind in ("key_down", "key_up"):
            key = str(event.get("key", "")).lower()
            if key in MOVE_KEYS:
                (self._held.add if kind == "key_down" else self._held.discard)(key)
        elif kind == "pointer_down":
            self._drag_from = (event["x"], event["y"])
        elif kind == "pointer_move" and self._drag_from is not None and event.get("buttons"):
            dx, dy = event["x"] - self._drag_from[0], event["y"] - self._drag_from[1]
            self._drag_from = (event["x"], event["y"])
            self.camera = self.camera.turned(dx * LOOK_DEGREES_PER_PIXEL, -dy * LOOK_DEGREES_PER_PIXEL)
            self.request_draw()
        elif kind == "pointer_up":
            self._drag_from = None
        elif kind == "wheel":
            factor = 1.25 if event["dy"] < 0 else 0.8
            self.speed = min(SPEED_RANGE[1], max(SPEED_RANGE[0], self.speed * factor))

    def _on_timer_tick(self) -> None:
        now = time.perf_counter()
        dt = min(0.1, now - self._last_tick)  # a stalled frame must not fling the camera
        self._last_tick = now
        if not self._held:
            return
        forward = sum(MOVE_KEYS[k][0] for k in self._held)
        right = sum(MOVE_KEYS[k][1] for k in self._held)
        up = sum(MOVE_KEYS[k][2] for k in self._held)
        step = self.speed * dt
        self.camera = self.camera.moved(forward * step, right * step, up * step)
        self.request_draw()

    def release_keys(self) -> None:
        """Forget held keys (the window lost focus, so their releases will not arrive)."""
        self._held.clear()
