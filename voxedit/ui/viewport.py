"""The 3-D viewport: rendercanvas's Qt widget, the fly camera and the frame loop.

Keys held down move the camera on a 60 Hz timer by speed x elapsed time, so
movement does not depend on the frame rate. Dragging with the right (or
middle) button looks around; the left button goes to the active tool; the
wheel changes the flying speed. Frames are drawn on demand: after input,
when new meshes arrive, and while keys are held.
"""

from __future__ import annotations

import time
from dataclasses import replace

from PySide6 import QtCore
from rendercanvas.qt import QRenderWidget

from voxedit.camera import Camera
from voxedit.render.presenter import CanvasPresenter
from voxedit.render.renderer import FrameStats, RenderSettings
from voxedit.ui.executor import QThreadPoolExecutor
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
LEFT, LOOK_BUTTONS = 1, (2, 3)


class Tool:
    """What the left button does; the edit controller's tools implement it."""

    def press(self, x: float, y: float) -> None: ...
    def drag(self, x: float, y: float) -> None: ...
    def release(self) -> None: ...
    def hover(self, x: float, y: float) -> None: ...
    def abort(self) -> None: ...


class Viewport(QtCore.QObject):
    """Owns the canvas widget, the camera and the render settings of the window."""

    frame_drawn = QtCore.Signal(object)  # FrameStats

    def __init__(self, world: World, camera: Camera | None = None, parent=None):
        super().__init__(parent)
        self.canvas = QRenderWidget(parent, present_method="bitmap", update_mode="ondemand", max_fps=60)
        self.canvas.setMinimumSize(320, 200)
        self.executor = QThreadPoolExecutor()
        self.presenter = CanvasPresenter(self.canvas, world, self.executor, on_meshes=self.request_draw)
        self.tool: Tool | None = None
        self.camera = camera or Camera()
        self.settings = RenderSettings()
        self.cull_camera: Camera | None = None  # set while culling is frozen
        self.speed = 20.0  # blocks per second
        self.look_sensitivity = LOOK_DEGREES_PER_PIXEL
        self.invert_y = False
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

    @property
    def world(self) -> World:
        return self._world

    def set_world(self, world: World) -> None:
        self._world = world
        self.presenter.set_world(world)
        self.request_draw()

    @property
    def mesh_jobs_pending(self) -> int:
        return self.presenter.scheduler.pending

    def shutdown(self) -> None:
        """Stop the timer, finish queued mesh jobs and stop following the world: the canvas is going away."""
        self._timer.stop()
        self.presenter.scheduler.close()
        self.executor.wait()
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
            if event.get("button") == LEFT and self.tool is not None:
                self.tool.press(event["x"], event["y"])
            elif event.get("button") in LOOK_BUTTONS:
                self._drag_from = (event["x"], event["y"])
        elif kind == "pointer_move":
            self._on_pointer_move(event)
        elif kind == "pointer_up":
            if event.get("button") == LEFT and self.tool is not None:
                self.tool.release()
            self._drag_from = None
        elif kind == "wheel":
            factor = 1.25 if event["dy"] < 0 else 0.8
            self.speed = min(SPEED_RANGE[1], max(SPEED_RANGE[0], self.speed * factor))

    def _on_pointer_move(self, event: dict) -> None:
        buttons = event.get("buttons") or ()
        if self._drag_from is not None and any(b in LOOK_BUTTONS for b in buttons):
            dx, dy = event["x"] - self._drag_from[0], event["y"] - self._drag_from[1]
            self._drag_from = (event["x"], event["y"])
            pitch = dy if self.invert_y else -dy
            self.camera = self.camera.turned(dx * self.look_sensitivity, pitch * self.look_sensitivity)
            self.request_draw()
        elif self.tool is not None:
            (self.tool.drag if LEFT in buttons else self.tool.hover)(event["x"], event["y"])

    def ray(self, x: float, y: float):
        """(origin, direction) of the view ray through widget pixel (x, y)."""
        width, height = self.canvas.get_logical_size()
        return self.camera.ray(x, y, width, height)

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
