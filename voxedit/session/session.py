"""The editor session: the editor's whole state without Qt or wgpu, in the way napari's ViewerModel works.

It owns the world, the camera and the render settings, the active tool and
its settings, the undo history, the feed that meshes and streams the world
for the attached renderers (`session.feed`) and the document (path, unsaved
changes, autosave). Changes go out as psygnal
events (`session.events`); the window's renderer, docks and title follow
them, and never hold the truth themselves. `replace_world` is the one
place where the world is replaced.

It is also the scripting interface::

    s = EditorSession.open("castle.voxw")
    s.apply(Brush("sphere", 6, "remove", "air"), (10, 70, -4))
    s.history.undo(); s.history.redo()
    s.save()

A session meshes only while a renderer is attached, and starts threads
only when given a thread-pool executor and asked to stream.
"""

from __future__ import annotations

import uuid
from dataclasses import asdict, fields, replace
from pathlib import Path

from psygnal import Signal, SignalGroup

from voxedit.camera import Camera
from voxedit.edit import Clip, History
from voxedit.jobs import Executor, SyncExecutor
from voxedit.session.canvas import DEFAULT_SIZE, Canvas
from voxedit.session.colours import ColourActions
from voxedit.session.feed import MeshFeed
from voxedit.session.files import SessionFiles
from voxedit.session.preferences import Preferences
from voxedit.session.selecting import SelectionActions
from voxedit.session.settings import ToolSettings, ViewSettings
from voxedit.session.tool_registry import make_tools
from voxedit.storage import (
    WorldDocument,
    import_vox,
)
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.world import World, WorldChange

DEFAULT_SEED = 1
_CAMERA_KEYS = ("x", "y", "z", "yaw", "pitch")


class SessionEvents(SignalGroup):
    """What happens to the session as a whole; its settings emit their own (`session.tools.events`,
    `session.view.events`)."""

    world_replaced = Signal(object)  # the new World
    preferences_changed = Signal(object)  # Preferences
    document_changed = Signal()  # the path, or whether there are unsaved changes
    message = Signal(str)  # a line for the status bar about what just happened
    damaged_chunk = Signal(object, str)  # a damaged stored chunk found (it reads as missing): its key, what is wrong
    selection_changed = Signal(object)  # Selection or None
    clipboard_changed = Signal(object)  # Clip or None
    paste_preview_changed = Signal(object, object)  # the clip and where it would land, or None, None
    canvas_changed = Signal(object)  # Canvas or None
    palette_changed = Signal(object)  # the PaletteChange, or None when only the order shown changed


class EditorSession(SelectionActions):
    """One open world and everything about editing it."""

    def __init__(
        self,
        world: World | None = None,
        *,
        camera: Camera | None = None,
        document: WorldDocument | None = None,
        executor: Executor | None = None,
        stream: bool = False,
        stream_jobs: int = 4,
        data_dir: str | Path | None = None,
    ):
        self.events = SessionEvents()
        #: names this session in the recovery files it writes, so a later one can tell them from its own
        self.session_id = uuid.uuid4().hex
        self.executor = executor or SyncExecutor()
        #: opening and saving, the file's lock, the autosave and the recovery (`voxedit.session.files`)
        self.files = SessionFiles(self, data_dir)
        #: how the world is looked at: camera, camera mode, render settings, flying speed, frozen culling
        self.view = ViewSettings()
        #: what the tools do: the active tool, brush, light, selection mode and shape, paste replaces
        self.tools = ToolSettings()
        self.tools.events.name.connect(self._on_tool_chosen)
        #: the world meshed for the attached renderers and streamed around the camera (`voxedit.session.feed`)
        self.feed = MeshFeed(self.view, self.executor, lambda: self.document.unsaved, stream, stream_jobs)
        self.look_sensitivity = Preferences.mouse_sensitivity
        self.invert_y = Preferences.invert_y
        #: one of each registered tool, by name (see `voxedit.session.tool_registry`)
        self.toolbox = make_tools(self)
        self.selection = None
        self.clipboard = None
        self.horizontal_flight = Preferences.horizontal_flight
        self.canvas: Canvas | None = None
        self._followed: World | None = None  # the world whose changes the session and its document hear
        #: the palette's commands and the dock's order of it
        self.colours = ColourActions(self, Preferences.palette_sort)
        world = World(generator=TerrainGenerator(seed=DEFAULT_SEED)) if world is None else world
        self.world = world
        self.history = History(world)
        self.document = WorldDocument()
        self.replace_world(world, camera, document)

    @classmethod
    def open(cls, path, progress=None, **options) -> EditorSession:
        """A session on a saved world (options as for the constructor), holding its file's lock:
        WorldLockedError when another editor has it open."""
        camera = options.pop("camera", None)
        session = cls(World(), **options)
        session.files.open(path, progress, camera=camera)
        return session

    # ---------------------------------------------------------------- world
    def replace_world(
        self, world: World, camera: Camera | None = None, document: WorldDocument | None = None, *, lock=None
    ) -> None:
        """Edit `world` from now on, with a fresh history: its saved camera (or `camera`, or a start view),
        meshed for every attached renderer and streamed if asked to. Emits `world_replaced`.

        The session holds the lock of the document's file from now on (`lock`, or taken now:
        WorldLockedError, and nothing changed, when another editor holds it) and lets go of the one it held
        before."""
        document = document or WorldDocument()
        lock = lock if lock is not None else self.files.lock_for(document.path)
        self._stop_world_services()
        self.files.keep_lock(lock)
        self.world = world
        self.colours.follow()
        self.document = document
        self.document.follow(world)
        world.events.changed.connect(self._on_world_changed)
        self._followed = world
        self.history.clear(world)
        self.selection = None
        self.canvas = Canvas.from_metadata(self.document.metadata.get("canvas"))
        self.view.camera = replace(self._start_camera(world, camera), fov=self.view.camera.fov)
        self.start_view = self.view.camera
        self.events.world_replaced.emit(world)
        self.feed.replace_world(world)
        self.events.selection_changed.emit(None)
        self.events.canvas_changed.emit(self.canvas)
        self.events.palette_changed.emit(None)
        self.events.document_changed.emit()

    def _start_camera(self, world: World, camera: Camera | None) -> Camera:
        saved = self.document.metadata.get("camera")
        if isinstance(saved, dict):
            base = camera or Camera()
            return replace(base, **{k: float(saved[k]) for k in _CAMERA_KEYS if k in saved})
        if camera is not None:
            return camera
        return spawn_camera(world.generator) if world.generator is not None else Camera()

    def _stop_world_services(self) -> None:
        self.feed.close()
        if self._followed is not None:
            self.document.unfollow(self._followed)
            self._followed.events.changed.disconnect(self._on_world_changed)
            self._followed = None

    def _on_world_changed(self, change: WorldChange) -> None:
        if not change.generated:
            self.events.document_changed.emit()

    def close(self) -> None:
        """Stop meshing and streaming and let go of the file's lock: the session is going away."""
        self._stop_world_services()
        self.files.keep_lock(None)

    # ----------------------------------------------------------- view state
    def home(self) -> None:
        """Back to the view the world opened with."""
        self.view.camera = replace(self.start_view, fov=self.view.camera.fov)

    def frame(self, box=None) -> None:
        """Show the whole of `box` (lo, hi) (by default the selection), keeping the view's angles."""
        if box is None:
            if self.selection is None:
                return
            box = (self.selection.box.lo, self.selection.box.hi)
        self.view.camera = self.view.camera.framing(*box)

    def set_canvas(self, canvas: Canvas | None) -> None:
        """The canvas of an empty world (None: none); it is saved with the world."""
        self.canvas = canvas
        if canvas is None:
            self.document.metadata.pop("canvas", None)
        else:
            self.document.metadata["canvas"] = canvas.as_metadata()
        self.events.canvas_changed.emit(canvas)

    def new_canvas(self, size=DEFAULT_SIZE, ground: int = 0) -> None:
        """Replace the world with an empty one on a canvas of `size` with its ground grid at `ground`, seen in
        orbit mode, as a new model in MagicaVoxel or Goxel."""
        canvas = Canvas.sized(size, ground)
        view = Camera(yaw=35.0, pitch=-30.0, fov=self.view.camera.fov).framing(canvas.lo, canvas.hi)
        self.replace_world(World(), view, WorldDocument(metadata={"canvas": canvas.as_metadata()}))
        self.view.camera_mode = "orbit"

    # ---------------------------------------------------------------- tools
    @property
    def tool(self):
        """The active tool (what the left button does)."""
        return self.toolbox[self.tools.name]

    def _on_tool_chosen(self, name: str, old: str) -> None:
        """Another tool takes over: the old one finishes or drops what it was doing, and its preview goes."""
        self.toolbox[old].leave()
        if name == "eyedropper":  # it hands back to this tool (the paste preview's clip is gone by now)
            self.toolbox[name].returning = old if old != "paste" else "brush"
        self.view.render = replace(self.view.render, preview=None)

    def start_paste(self, clip: Clip | None = None, label: str = "Paste") -> None:
        """Show `clip` (the clipboard by default) where a click would paste it: the paste tool. `label` names
        the paste in the history (an import: the file's name)."""
        clip = clip or self.clipboard
        if clip is None:
            raise ValueError("the clipboard is empty")
        returning = self.tools.name if self.tools.name != "paste" else "brush"
        self.toolbox["paste"].begin(clip, returning, label)
        self.tools.name = "paste"

    def set_block(self, block: int | str) -> None:
        """The block that brushes and the fill put down: an id or a name of the world's palette."""
        self.tools.brush = replace(self.tools.brush, block=self.world.palette.resolve(block))

    # -------------------------------------------------------------- editing
    def apply(self, tool, at):
        """Apply any tool with `apply(world, at)` (Brush, Fill, ...) through the one edit path and record its
        edit in the history as one step; returns what the tool's `apply` returns."""
        result = tool.apply(self.world, at)
        self.history.push(getattr(result, "edit", result), getattr(tool, "label", type(tool).__name__))
        return result

    def import_vox(self, path, at, colours: str = "exact"):
        """Place a .vox file's models with their lowest corner at `at`, as one undo step (the palette entries
        it added go again when it is undone); returns the ImportResult (its `edit`, the palette entries
        `added`, the colours `merged`, a `message` when any were)."""
        result = import_vox(self.world, path, at, colours)
        self.colours.record_adding(result.added, result.edit, f"Import {Path(path).name}")
        if result.message:
            self.events.message.emit(result.message)
        return result

    # ------------------------------------------------------------ documents
    @property
    def palette(self):
        """The world's palette (what its voxels mean); `colours` edits it."""
        return self.world.palette

    @property
    def modified(self) -> bool:
        return self.document.modified

    def save(self, path=None, progress=None, *, overwrite: bool = False) -> Path:
        """Save the world (see `SessionFiles.save`, `session.files` holds the rest of the file side)."""
        return self.files.save(path, progress, overwrite=overwrite)

    # ---------------------------------------------------------- preferences
    def apply_preferences(self, prefs: Preferences) -> None:
        """Take preferences in: the view, the brush, the history's budget and the render distance."""
        self.look_sensitivity, self.invert_y = prefs.mouse_sensitivity, prefs.invert_y
        self.horizontal_flight = prefs.horizontal_flight
        self.colours.sort = prefs.palette_sort
        view, tools = self.view, self.tools
        view.camera = replace(view.camera, fov=prefs.fov)
        view.render = replace(
            view.render,
            ao=prefs.ao,
            overlay=prefs.overlay,
            wireframe=prefs.wireframe,
            chunk_borders=prefs.chunk_borders,
        )
        block = self.world.palette.resolve(prefs.block)
        tools.brush = replace(
            tools.brush, shape=prefs.brush_shape, mode=prefs.brush_mode, radius=prefs.brush_radius, block=block
        )
        self.history.set_budget(prefs.history_budget_mib * 2**20)
        feed = self.feed
        feed.memory_budget = prefs.memory_budget_mib * 2**20
        self.view.render_distance = prefs.render_distance
        if prefs.mesher != feed.mesher:
            feed.set_mesher(prefs.mesher)
        self.events.preferences_changed.emit(prefs)

    def preferences(self) -> Preferences:
        """The session's state as preferences, to be written to the store."""
        known = {f.name for f in fields(Preferences)}
        values = {
            "render_distance": self.feed.render_distance,
            "mouse_sensitivity": self.look_sensitivity,
            "invert_y": self.invert_y,
            "fov": self.view.camera.fov,
            "brush_shape": self.tools.brush.shape,
            "brush_mode": self.tools.brush.mode,
            "brush_radius": self.tools.brush.radius,
            "block": self.world.palette[self.tools.brush.block].name,
            "history_budget_mib": self.history.budget // 2**20,
            "horizontal_flight": self.horizontal_flight,
            "memory_budget_mib": self.feed.memory_budget // 2**20,
            "palette_sort": self.colours.sort,
            "mesher": self.feed.mesher,
            **{k: v for k, v in asdict(self.view.render).items() if k in known},
        }
        return Preferences(**values)
