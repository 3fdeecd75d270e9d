"""The 3-D viewport: rendercanvas's Qt widget, the camera's keys and mouse, and the frame loop.

The camera and the render settings belong to the session; the viewport
turns input into session changes and draws what the session holds. Keys
held down move the camera on a 60 Hz timer by speed x elapsed time, so
movement does not depend on the frame rate; held keys are forgotten
whenever the canvas loses focus or a dialog blocks the window, since their
releases then go elsewhere. The left button goes to the session's active
tool as rays. In fly mode right (or middle) drag looks around and the wheel
sets the flying speed; in orbit mode right drag turns the view about the
selection or what is under the cursor, middle drag pans and the wheel zooms.
Frames are drawn on demand: after input, when meshes arrive, and while keys
are held.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
from PySide6 import QtCore
from rendercanvas.qt import QRenderWidget

from voxedit.camera import Camera
from voxedit.render import FrameStats
from voxedit.render.frame import frame_camera
from voxedit.render.presenter import CanvasPresenter
from voxedit.session import EditorSession
from voxedit.session.settings import SPEED_RANGE
from voxedit.session.tools import aim
from voxedit.ui.overlay import ViewportOverlay
from voxedit.ui.scene_overlays import SceneOverlays
from voxedit.world import WORLD_HEIGHT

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
LEFT, RIGHT, MIDDLE = 1, 2, 3
LOOK_BUTTONS = (RIGHT, MIDDLE)
ORBIT_DEGREES_PER_PIXEL = 0.4


class Viewport(QtCore.QObject):
    """Owns the canvas widget and draws the session into it."""

    frame_drawn = QtCore.Signal(object)  # FrameStats, once the frame is presented
    cursor_info = QtCore.Signal(str)  # what is under the cursor, and where the camera is, for the status bar

    def __init__(self, session: EditorSession, parent=None):
        super().__init__(parent)
        self.session = session
        self.canvas = QRenderWidget(parent, present_method="bitmap", update_mode="ondemand", max_fps=60)
        self.canvas.setMinimumSize(320, 200)
        self.presenter = CanvasPresenter(self.canvas)
        session.feed.attach(self.presenter.renderer)
        self.scene = SceneOverlays(session, self.presenter.renderer)
        self.overlay = ViewportOverlay(self.canvas)
        self.cull_camera: Camera | None = None  # set while culling is frozen
        self.frames_drawn = 0
        self.last_stats = FrameStats()
        self._held: set[str] = set()
        self._drag: tuple[str, float, float] | None = None  # (look, orbit or pan, last x, last y)
        self._pivot = None
        self._picking = False  # an Alt+click (the eyedropper) is held: the tool sees none of it
        self._pointer: tuple[float, float] | None = None
        self._last_tick = time.perf_counter()
        self.canvas.add_event_handler(
            self._on_canvas_event,
            *("key_down", "key_up", "pointer_down", "pointer_move", "pointer_up", "pointer_leave", "wheel"),
        )
        self.canvas.installEventFilter(self)
        events, shown = session.events, session.feed.events
        redraws = (session.view.events.render, shown.meshes_ready, shown.snapshots_ready, shown.meshes_removed)
        for signal in (*redraws, events.palette_changed):
            signal.connect(self.request_draw)
        for signal in (events.selection_changed, events.paste_preview_changed, events.canvas_changed):
            signal.connect(self._on_scene_changed)
        for signal in (shown.meshes_ready, events.palette_changed):  # what is under the cursor may have changed
            signal.connect(lambda *_: self._show_cursor_info())
        session.view.events.camera.connect(self._on_camera_changed)
        session.view.events.frozen_culling.connect(self._on_culling_frozen)
        session.view.events.fly_speed.connect(lambda _speed: self._show_cursor_info())
        self._timer = QtCore.QTimer(self)
        self._timer.setInterval(16)
        self._timer.timeout.connect(self._on_timer_tick)
        self._timer.start()
        self.canvas.request_draw(self._draw_frame)

    # ---------------------------------------------------------------- frames
    def request_draw(self, *_) -> None:
        self.canvas.request_draw()

    def _draw_frame(self) -> None:
        started = time.perf_counter()
        session = self.session
        render = session.view.render
        if render.occlusion_culling and self._inside_notice(self.cull_camera or session.view.camera):
            render = replace(render, occlusion_culling=False)  # from inside rock the walk misses what shows
        # the core's queue says how long this frame's share of the GPU mesher's work is; it runs here, on the
        # thread that owns the device
        queue = session.feed.gpu_queue
        left = queue.run(queue.frame_budget_ms(self.last_stats.frame_ms))
        memory = session.world.memory_stats()
        stats = self.presenter.draw(session.view.camera, render, self.cull_camera, memory)
        stats.chunks_to_mesh = left
        if left:
            self.request_draw()
        self.frames_drawn += 1
        self.last_stats = stats
        # presenting follows this call; the frame's time is taken once the event loop is back
        QtCore.QTimer.singleShot(0, lambda: self._on_frame_presented(stats, started))

    def _on_frame_presented(self, stats: FrameStats, started: float) -> None:
        stats.frame_ms = (time.perf_counter() - started) * 1000
        self.frame_drawn.emit(stats)

    def shutdown(self) -> None:
        """Stop the timer and let go of the canvas: it is going away."""
        self._timer.stop()
        self.canvas.close()

    def _on_culling_frozen(self, frozen: bool) -> None:
        """The culling camera stops where the view is now (True) while the view camera flies on."""
        self.cull_camera = Camera(**vars(self.session.view.camera)) if frozen else None
        self.request_draw()

    # ----------------------------------------------------------------- input
    def eventFilter(self, watched, event) -> bool:  # noqa: N802 - Qt override
        if watched is self.canvas and event.type() == QtCore.QEvent.Type.FocusOut:
            self.release_keys()
        return False

    def _on_canvas_event(self, event: dict) -> None:
        kind = event["event_type"]
        if kind in ("key_down", "key_up"):
            key = str(event.get("key", "")).lower()
            if key in MOVE_KEYS:
                (self._held.add if kind == "key_down" else self._held.discard)(key)
        elif kind == "pointer_down":
            self._on_pointer_down(event)
        elif kind == "pointer_move":
            self._on_pointer_move(event)
        elif kind == "pointer_up":
            if event.get("button") == LEFT and not self._picking:
                self.session.tool.release()
            self._picking = False
            self._drag = None
        elif kind == "wheel":
            self._on_wheel(event)
        elif kind == "pointer_leave" and self._drag is None:
            self._pointer = None  # the preview shows where a click would act: with the pointer gone, nowhere
            self.session.view.render = replace(self.session.view.render, preview=None)

    def _on_pointer_down(self, event: dict) -> None:
        button, x, y = event.get("button"), event["x"], event["y"]
        if button == LEFT:
            modifiers = {m.lower().replace("control", "ctrl") for m in event.get("modifiers") or ()}
            if "alt" in modifiers:  # the eyedropper, whatever the tool
                self.session.colours.pick(self.ray(x, y))
                self._picking = True
                return
            self.session.tool.press(self.ray(x, y), frozenset(modifiers))
        elif button in LOOK_BUTTONS:
            if self.session.view.camera_mode == "fly":
                self._drag = ("look", x, y)
            else:
                self._pivot = self.pivot_at(x, y)
                self._drag = ("orbit" if button == RIGHT else "pan", x, y)

    def _on_pointer_move(self, event: dict) -> None:
        buttons = event.get("buttons") or ()
        x, y = event["x"], event["y"]
        self._pointer = (x, y)
        session = self.session
        if self._drag is not None and any(b in LOOK_BUTTONS for b in buttons):
            kind, last_x, last_y = self._drag
            self._drag = (kind, x, y)
            self._turn(kind, x - last_x, y - last_y)
        elif LEFT in buttons and not self._picking:
            session.tool.drag(self.ray(x, y))
        else:
            session.tool.hover(self.ray(x, y))
            self._show_cursor_info()

    def _turn(self, kind: str, dx: float, dy: float) -> None:
        session, camera = self.session, self.session.view.camera
        pitch = dy if session.invert_y else -dy
        if kind == "look":
            session.view.camera = camera.turned(dx * session.look_sensitivity, pitch * session.look_sensitivity)
        elif kind == "orbit":
            session.view.camera = camera.orbited(
                self._pivot, -dx * ORBIT_DEGREES_PER_PIXEL, pitch * ORBIT_DEGREES_PER_PIXEL
            )
        else:
            # pan so that the point under the cursor stays under it: a pixel is this many cells at the pivot
            distance = float(np.linalg.norm(camera.position - self._pivot))
            per_pixel = 2 * distance * math.tan(math.radians(camera.fov) / 2) / max(1, self.canvas.height())
            session.view.camera = camera.panned(-dx * per_pixel, dy * per_pixel)

    def _on_wheel(self, event: dict) -> None:
        closer = event["dy"] < 0
        if self.session.view.camera_mode == "orbit":
            pivot = self.pivot_at(event["x"], event["y"])
            self.session.view.camera = self.session.view.camera.zoomed(pivot, 0.85 if closer else 1 / 0.85)
        else:
            factor = 1.25 if closer else 0.8
            view = self.session.view
            view.fly_speed = min(SPEED_RANGE[1], max(SPEED_RANGE[0], view.fly_speed * factor))
            self._show_cursor_info()

    def pivot_at(self, x: float, y: float) -> np.ndarray:
        """What the view turns about: the selection's centre, else the point under the cursor (far terrain
        included, from the last frame), else a point ten cells ahead."""
        if self.session.selection is not None:
            return np.asarray(self.session.selection.box.centre)
        hit = aim(self.session, self.ray(x, y))
        if hit is not None:
            return np.asarray(hit.voxel, float) + 0.5
        ratio = self.canvas.get_pixel_ratio()
        point = self.presenter.renderer.pick(x * ratio, y * ratio)
        if point is not None:
            return np.asarray(point)
        origin, direction = self.ray(x, y)
        return origin + 10 * direction

    def hit_under_pointer(self):
        """What the mouse points at (the view's centre before it has moved over the view), or None."""
        x, y = self._pointer or (self.canvas.width() / 2, self.canvas.height() / 2)
        return aim(self.session, self.ray(x, y))

    def ray(self, x: float, y: float):
        """(origin, direction) of the view ray through widget pixel (x, y).

        The widget's own size, not the canvas's logical size: that one is
        brought up to date only when the next frame is drawn, so a click just
        after the layout changed would aim through the old size.
        """
        return self.session.view.camera.ray(x, y, max(1, self.canvas.width()), max(1, self.canvas.height()))

    def _on_timer_tick(self) -> None:
        now = time.perf_counter()
        dt = min(0.1, now - self._last_tick)  # a stalled frame must not fling the camera
        self._last_tick = now
        if not self._held:
            return
        forward = sum(MOVE_KEYS[k][0] for k in self._held)
        right = sum(MOVE_KEYS[k][1] for k in self._held)
        up = sum(MOVE_KEYS[k][2] for k in self._held)
        step = self.session.view.fly_speed * dt
        session = self.session
        session.view.camera = session.view.camera.moved(
            forward * step, right * step, up * step, session.horizontal_flight
        )

    @property
    def held_keys(self) -> frozenset[str]:
        return frozenset(self._held)

    def release_keys(self) -> None:
        """Forget held keys (focus went elsewhere, so their releases will not arrive here)."""
        self._held.clear()

    # ------------------------------------------------------- what it shows
    def _on_camera_changed(self, camera: Camera) -> None:
        """Redraw; the preview follows the camera while it flies, not only the mouse; say so when the camera
        is inside a block, where the view would just turn dark."""
        self.request_draw()
        if self._pointer is not None and self._drag is None:
            self.session.tool.hover(self.ray(*self._pointer))
        self._show_label()
        self.overlay.show_notice(self._inside_notice(camera))
        self._show_cursor_info()

    def _on_scene_changed(self, *_) -> None:
        self.request_draw()
        self._show_label()

    def _inside_notice(self, camera: Camera) -> str:
        cell = [math.floor(v) for v in camera.position]
        if not 0 <= cell[1] < WORLD_HEIGHT:
            return ""
        world = self.session.world
        block = world.get_voxel(*cell)
        if not world.palette.opaque[block]:
            return ""
        return f"The camera is inside {world.palette[block].name}: fly out (Space, Shift), or press Home"

    def _show_label(self) -> None:
        """The selection's size next to its box, where the box's top corner appears on screen."""
        selection = self.session.selection
        point = None if selection is None else self._screen_point(selection.box.hi)
        if point is None:
            self.overlay.show_label(None)
            return
        sx, sy, sz = selection.box.shape
        self.overlay.show_label(f"{sx} × {sy} × {sz}", QtCore.QPointF(point[0] + 6, point[1] - 22))

    def _screen_point(self, point) -> tuple[float, float] | None:
        width, height = max(1, self.canvas.width()), max(1, self.canvas.height())
        clip = frame_camera(self.session.view.camera, width, height).view_projection() @ np.array([*point, 1.0])
        if clip[3] <= 0:
            return None
        return (clip[0] / clip[3] + 1) / 2 * width, (1 - clip[1] / clip[3]) / 2 * height

    def _show_cursor_info(self) -> None:
        session = self.session
        camera = session.view.camera
        text = f"camera {camera.x:.0f} {camera.y:.0f} {camera.z:.0f}  speed {session.view.fly_speed:.0f}"
        hit = aim(session, self.ray(*self._pointer)) if self._pointer is not None else None
        if hit is not None and 0 <= hit.voxel[1] < WORLD_HEIGHT:
            world, front = session.world, hit.outside
            x, y, z = hit.voxel
            lit = 0 <= front[1] < WORLD_HEIGHT
            sun, light = (world.sunlight(*front), world.blocklight(*front)) if lit else (15, 0)
            block = world.palette[world.get_voxel(x, y, z)].name
            text = f"{x} {y} {z}  {block}  sun {sun}  light {light}  |  {text}"
        self.cursor_info.emit(text)
