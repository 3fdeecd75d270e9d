"""The editor session: the editor's whole state without Qt or wgpu, in the way napari's ViewerModel works.

It owns the world, the camera and the render settings, the active tool and
its settings, the undo history, the mesh scheduler, the column streamer and
the document (path, unsaved changes, autosave). Changes go out as psygnal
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

import math
import os
import uuid
from dataclasses import asdict, fields, replace
from pathlib import Path

from psygnal import Signal, SignalGroup

from voxedit.camera import Camera
from voxedit.edit import Clip, History
from voxedit.jobs import ColumnStreamer, Executor, MeshScheduler, StoredChunkStreamer, SyncExecutor
from voxedit.session.canvas import DEFAULT_SIZE, Canvas
from voxedit.session.colours import ColourActions
from voxedit.session.preferences import MESHERS, Preferences
from voxedit.session.recovery import RECOVERY_KEY, is_offered, read_record, recovery_record, set_aside
from voxedit.session.selecting import SelectionActions
from voxedit.session.settings import ToolSettings, ViewSettings
from voxedit.session.tool_registry import make_tools
from voxedit.storage import (
    SUFFIX,
    StoredChunks,
    WorldDocument,
    WorldLock,
    import_vox,
    lock_world,
    open_copy,
    open_document,
    save_world,
    stored_keys,
)
from voxedit.terrain import TerrainGenerator, spawn_camera
from voxedit.world import World, WorldChange

DEFAULT_SEED = 1
#: far terrain is drawn coarse out to this many times the render distance
FAR_TERRAIN_FACTOR = 3
_CAMERA_KEYS = ("x", "y", "z", "yaw", "pitch")


class SessionEvents(SignalGroup):
    """What happens to the session as a whole; its settings emit their own (`session.tools.events`,
    `session.view.events`)."""

    world_replaced = Signal(object)  # the new World
    preferences_changed = Signal(object)  # Preferences
    document_changed = Signal()  # the path, or whether there are unsaved changes
    meshes_ready = Signal(object)  # list of (key, PackedMesh, origin or None, cell scale)
    meshes_removed = Signal(object)  # list of keys
    snapshots_ready = Signal(object)  # list of (key, blocks, light, palette tables): chunks to mesh on the GPU
    message = Signal(str)  # a line for the status bar about what just happened
    damaged_chunk = Signal(object, str)  # a damaged stored chunk found (it reads as missing): its key, what is wrong
    selection_changed = Signal(object)  # Selection or None
    clipboard_changed = Signal(object)  # Clip or None
    paste_preview_changed = Signal(object, object)  # the clip and where it would land, or None, None
    canvas_changed = Signal(object)  # Canvas or None
    palette_changed = Signal(object)  # the PaletteChange, or None when only the order shown changed


def default_data_dir() -> Path:
    """Where an untitled world's autosave goes: the app-data folder (on Linux ~/.local/share/voxedit/voxedit)."""
    return Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share") / "voxedit" / "voxedit"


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
        self.streaming = stream
        self.stream_jobs = stream_jobs
        self.data_dir = Path(data_dir) if data_dir is not None else default_data_dir()
        #: how the world is looked at: camera, camera mode, render settings, flying speed, frozen culling
        self.view = ViewSettings()
        #: what the tools do: the active tool, brush, light, selection mode and shape, paste replaces
        self.tools = ToolSettings()
        self.tools.events.name.connect(self._on_tool_chosen)
        self.render_distance = 8
        self.look_sensitivity = Preferences.mouse_sensitivity
        self.invert_y = Preferences.invert_y
        self.mesh_method = "greedy"
        self.mesher = "cpu"  # or "gpu": renderers that can mesh chunks on the GPU do (culled quads)
        #: one of each registered tool, by name (see `voxedit.session.tool_registry`)
        self.toolbox = make_tools(self)
        self.selection = None
        self.clipboard = None
        self.horizontal_flight = Preferences.horizontal_flight
        self.canvas: Canvas | None = None
        self.scheduler: MeshScheduler | None = None
        self.streamer: ColumnStreamer | None = None
        #: meshes the stored chunks near the camera, for a world read lazily from a file (no generator)
        self.stored_streamer: StoredChunkStreamer | None = None
        #: a lazily opened world's clean chunks past this many bytes are dropped from memory (evicted)
        self.memory_budget = Preferences.memory_budget_mib * 2**20
        self._renderers: list = []
        self._followed: World | None = None  # the world whose changes the session and its document hear
        self._lock: WorldLock | None = None  # the lock on the document's file, held while it is open here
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
        session._open(path, progress, camera, read_only=False)
        return session

    # ---------------------------------------------------------------- world
    def replace_world(self, world: World, camera: Camera | None = None, document: WorldDocument | None = None) -> None:
        """Edit `world` from now on, with a fresh history: its saved camera (or `camera`, or a start view),
        meshed for every attached renderer and streamed if asked to. Emits `world_replaced`.

        The session holds the lock of the document's file from now on (WorldLockedError, and nothing
        changed, when another editor holds it) and lets go of the one it held before."""
        document = document or WorldDocument()
        self._replace_world(world, camera, document, self._lock_for(document.path))

    def _replace_world(self, world: World, camera: Camera | None, document: WorldDocument, lock) -> None:
        self._stop_world_services()
        self._keep_lock(lock)
        self.world = world
        self.colours.follow()
        self.document = document
        self.document.follow(world)
        world.add_listener(self._on_world_changed)
        self._followed = world
        self.history.clear(world)
        self.selection = None
        self.canvas = Canvas.from_metadata(self.document.metadata.get("canvas"))
        self.view.camera = replace(self._start_camera(world, camera), fov=self.view.camera.fov)
        self.start_view = self.view.camera
        self.events.world_replaced.emit(world)
        if self._renderers:
            self._start_meshing()
        if self.streaming and world.generator is not None:
            self._start_streaming()
        self._update_fog()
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
        if self.scheduler is not None:
            self.scheduler.close()
            self.scheduler = None
        if self.streamer is not None:
            self.streamer.close()
            self.streamer = None
        self.stored_streamer = None
        if self._followed is not None:
            self.document.unfollow(self._followed)
            self._followed.remove_listener(self._on_world_changed)
            self._followed = None

    def _on_world_changed(self, change: WorldChange) -> None:
        if not change.generated:
            self.events.document_changed.emit()

    def close(self) -> None:
        """Stop meshing and streaming and let go of the file's lock: the session is going away."""
        self._stop_world_services()
        self._keep_lock(None)

    # ---------------------------------------------------------------- locks
    def _lock_for(self, path) -> WorldLock | None:
        """The lock of the world file at `path`: the one held if it is that file's, else taken now."""
        if path is None:
            return None
        if self._lock is not None and self._lock.path == os.path.realpath(path):
            return self._lock
        return lock_world(path)

    def _keep_lock(self, lock: WorldLock | None) -> None:
        """Hold `lock` from now on, releasing the one held before."""
        if self._lock is not None and self._lock is not lock:
            self._lock.release()
        self._lock = lock

    def _drop_unkept(self, lock: WorldLock | None) -> None:
        """Release a lock taken for something that then failed, unless it is the one held."""
        if lock is not None and lock is not self._lock:
            lock.release()

    # -------------------------------------------------------------- meshing
    def attach_renderer(self, renderer) -> None:
        """Show this session in `renderer` (anything with upload, remove and clear: the Renderer, the
        NullRenderer): its meshes are made and handed over from now on, and it follows world replacements.
        A renderer already attached is left as it is (attached twice, it would get everything twice)."""
        if any(r is renderer for r in self._renderers):
            return
        self._renderers.append(renderer)
        self.events.meshes_ready.connect(lambda batch: [renderer.upload(*item) for item in batch])
        if hasattr(renderer, "mesh_snapshots"):
            self.events.snapshots_ready.connect(renderer.mesh_snapshots)
        self.events.meshes_removed.connect(renderer.remove)
        self.events.world_replaced.connect(lambda _world: renderer.clear())
        # a colour shows from the next frame, with no remesh; a new world brings its palette (event None)
        self.events.palette_changed.connect(lambda _change: renderer.set_palette(self.palette.packed_colors()))
        renderer.set_palette(self.palette.packed_colors())
        if self.scheduler is None:
            self._start_meshing()
        else:
            self._mesh_all()

    def _start_meshing(self) -> None:
        self.scheduler = MeshScheduler(self.world, self.executor, self._on_meshes, self.mesh_method)
        self._hand_over_to_gpu()
        if self.world.source is not None and self.world.generator is None:
            # read lazily from a file: mesh what is near the camera, not every stored chunk
            self.stored_streamer = StoredChunkStreamer(
                self.world, self.scheduler, self.render_distance, on_drop=self.events.meshes_removed.emit
            )
            self.stored_streamer.update(self.view.camera.x, self.view.camera.z, limit=None)
        else:
            self.scheduler.request(self.world.chunk_keys())

    def _mesh_all(self) -> None:
        if self.stored_streamer is not None:
            self.stored_streamer.reshow()
        else:
            self.scheduler.request(self.world.chunk_keys())

    def _hand_over_to_gpu(self) -> None:
        """Mesh on the GPU (where the mesher preference says so) by handing snapshots to the renderers."""
        gpu = self.mesher == "gpu"
        self.scheduler.snapshots = self.events.snapshots_ready.emit if gpu else None

    def _on_meshes(self, results: dict) -> None:
        shown = self.stored_streamer.shows if self.stored_streamer is not None else None
        batch = [(key, result.mesh, None, 1) for key, result in results.items() if shown is None or shown(key)]
        if batch:
            self.events.meshes_ready.emit(batch)

    def set_mesh_method(self, method: str) -> None:
        """Mesh with "greedy" or "culled" from now on (remeshing everything), e.g. to compare them."""
        self.mesh_method = method
        if self.scheduler is not None:
            self.scheduler.method = method
            self._mesh_all()

    def set_mesher(self, mesher: str) -> None:
        """Mesh on the "cpu" (worker threads, greedy or culled by `mesh_method`) or on the "gpu" (the
        renderer's compute mesher, on the main thread, culled quads drawn straight from its output; light as
        on the CPU). Remeshes everything. ValueError for another name, or for "gpu" when no attached
        renderer can mesh on the GPU."""
        if mesher not in MESHERS:
            raise ValueError(f"unknown mesher {mesher!r}; use one of {MESHERS}")
        if mesher == "gpu" and self._renderers and not any(hasattr(r, "mesh_snapshots") for r in self._renderers):
            raise ValueError("no attached renderer can mesh on the GPU")
        self.mesher = mesher
        if self.scheduler is not None:
            self._hand_over_to_gpu()
            self._mesh_all()

    @property
    def meshes_pending(self) -> int:
        """Chunks still being meshed: by the mesh jobs, or queued for a renderer's GPU mesher."""
        queued = sum(getattr(r, "chunks_to_mesh", 0) for r in self._renderers)
        return queued + (0 if self.scheduler is None else self.scheduler.pending)

    # ------------------------------------------------------------ streaming
    def _start_streaming(self) -> None:
        # load the compiled kernels on this thread first: numba's first call from two pool threads at once
        # can stall (seen with the cave noise), and a column is a few milliseconds once they are loaded
        self.world.generator.column(0, 0)
        self.streamer = ColumnStreamer(
            self.world,
            self.executor,
            self.render_distance,
            max_jobs=self.stream_jobs,
            on_drop=self.events.meshes_removed.emit,
            lod_distance=FAR_TERRAIN_FACTOR * self.render_distance,
            on_lod=lambda meshes: self.events.meshes_ready.emit([(m.key, m.mesh, m.origin, m.scale) for m in meshes]),
        )

    def update_streaming(self) -> None:
        """Bring in the terrain (or a file's stored chunks) around the camera and keep the world within its
        memory budget (call a few times a second)."""
        if self.streamer is not None:
            camera = self.view.camera
            yaw = math.radians(camera.yaw)
            self.streamer.update(camera.x, camera.z, (math.sin(yaw), -math.cos(yaw)))
        if self.stored_streamer is not None:
            self.stored_streamer.update(self.view.camera.x, self.view.camera.z)
        if self.world.source is not None:
            self.world.evict(self.memory_budget, keep=self.document.unsaved)

    def set_render_distance(self, distance: int) -> None:
        """Chunks of full detail around the camera; far terrain reaches FAR_TERRAIN_FACTOR times further."""
        self.render_distance = int(distance)
        if self.stored_streamer is not None:
            self.stored_streamer.distance = self.render_distance
        if self.streamer is not None:
            self.streamer.distance = self.render_distance
            self.streamer.lod_distance = FAR_TERRAIN_FACTOR * self.render_distance
        self._update_fog()

    def _update_fog(self) -> None:
        far = self.streamer.lod_distance if self.streamer is not None else self.render_distance
        self.view.render = replace(self.view.render, fog_chunks=float(far))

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

    def open_file(self, path, progress=None, *, read_only: bool = False) -> None:
        """Replace the world with a saved one, and hold its file's lock; WorldFileError (and nothing changed)
        for a bad file, WorldLockedError when another editor has it open.

        `read_only` opens a copy instead, without the lock (what a second editor may do): it is untitled,
        so saving it asks for a path, and the document says what it is a copy of (`copy_of`)."""
        self._open(path, progress, None, read_only)

    def _open(self, path, progress, camera: Camera | None, read_only: bool) -> None:
        lock = None if read_only else self._lock_for(path)
        try:
            world, document = (open_copy if read_only else open_document)(path, progress, skip_damaged=True)
            self._report_damage(world)
            self._replace_world(world, camera, document, lock)
        except BaseException:
            self._drop_unkept(lock)
            raise

    def save(self, path=None, progress=None, *, overwrite: bool = False) -> Path:
        """Save to `path`, or to the world's own file (only what changed); an untitled world needs a path.

        WorldReplacedError, and nothing written, when the file at the world's own path is no longer the one
        it was opened from or last saved to (a sync client or a checkout replaced it); `overwrite` then
        writes the whole world in its place. A new path's lock is taken before the save (WorldLockedError
        when another editor holds that file), and the old file's is released once the save is done."""
        if path is None and self.document.path is None:
            raise ValueError("this world is untitled: saving it needs a path, as in session.save('world.voxw')")
        path = Path(path if path is not None else self.document.path)
        old_recovery = self.recovery_path()
        self._store_view()
        lock = self._lock_for(path)  # a new path: its lock, taken first; the old file's goes after the save
        try:
            save_world(self.world, path, progress, document=self.document, overwrite=overwrite)
        except BaseException:
            self._drop_unkept(lock)
            raise
        self._keep_lock(lock)
        self.document.copy_of = None
        old_recovery.unlink(missing_ok=True)  # the save holds everything the autosave did
        self.events.document_changed.emit()
        return path

    def _store_view(self) -> None:
        """Put the camera and render settings into the document's metadata, to be saved with it."""
        self.document.metadata["camera"] = {k: getattr(self.view.camera, k) for k in _CAMERA_KEYS}
        self.document.metadata["render"] = {k: v for k, v in asdict(self.view.render).items() if k != "preview"}

    def recovery_path(self) -> Path:
        """Where the autosave of this world goes: beside its file, or in the app-data folder while untitled."""
        if self.document.path:
            return Path(self.document.path + ".recovery")
        return self.data_dir / f"untitled{SUFFIX}.recovery"

    def autosave(self) -> Path | None:
        """Write a complete copy to the recovery file if there are unsaved changes; returns its path.

        The copy's metadata says whose work it is and which save of the world's file it is based on (see
        `voxedit.session.recovery`), so that a later session offers it only while it is news."""
        if not self.modified:
            return None
        path = self.recovery_path()
        path.parent.mkdir(parents=True, exist_ok=True)
        self._store_view()
        record = recovery_record(self.session_id, self.document)
        copy = replace(self.document, metadata={**self.document.metadata, RECOVERY_KEY: record})
        save_world(self.world, path, document=copy, as_copy=True)  # the copy takes what the save does to it
        return path

    def pending_recovery(self) -> Path | None:
        """The recovery file to offer for the world now open (`recover` takes it, `discard_recovery` declines
        it), or None: one left by another session, based on the save the world's file holds now (the
        rules are in `voxedit.session.recovery`). A read-only copy has none.

        A recovery there that must not be offered (older than the file, this session's own, unreadable) is
        set aside as NAME-stale-N, and a message says so: nothing is deleted that was not saved."""
        path = self.recovery_path()
        if self.document.copy_of is not None or not path.is_file():
            return None
        if is_offered(read_record(path), self.session_id, self.document.path):
            return path
        try:
            kept = f"kept as {set_aside(path).name}"
        except OSError as error:  # a read-only folder: it stays, and is looked at again next time
            kept = f"left as it is ({error.strerror})"
        self.events.message.emit(f"{path} holds no unsaved work on this world as it is now; {kept}")
        return None

    def discard_recovery(self) -> None:
        self.recovery_path().unlink(missing_ok=True)

    def recover(self) -> None:
        """Replace the world with its autosave (after a crash): the work it holds is unsaved until the next save.

        The world stays the document's: its path and the file it was opened from, so the next save goes
        into that file as into any other. The autosave is a complete file, so every chunk it stores is
        unsaved, and so is every chunk the world's own file stores: one that the autosave no longer has
        (cleared to air) must go from that file too."""
        world, recovered = open_document(self.recovery_path(), skip_damaged=True)
        self._report_damage(world)
        own = stored_keys(self.document.path) if self.document.path else set()
        metadata = {k: v for k, v in recovered.metadata.items() if k != RECOVERY_KEY}
        chunks = recovered.edited | own
        document = replace(self.document, metadata=metadata, unsaved=set(chunks), edited=chunks, copy_of=None)
        self.replace_world(world, document=document)

    def _report_damage(self, world: World) -> None:
        """Chunks are read as the world needs them: tell of each damaged one as it is found (it reads as
        missing, and a save leaves it in its file as it is)."""
        if isinstance(world.source, StoredChunks):
            for key in world.damaged_chunks:
                self._tell_damage(key, f"{world.source.label}: chunk {key} is no chunk of a world; it is left out")
            world.source.on_damaged = lambda key, error: self._tell_damage(key, f"{error}; it reads as missing")

    def _tell_damage(self, key, text: str) -> None:
        self.events.damaged_chunk.emit(key, text)
        self.events.message.emit(text)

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
        self.memory_budget = prefs.memory_budget_mib * 2**20
        self.set_render_distance(prefs.render_distance)
        if prefs.mesher != self.mesher:
            self.set_mesher(prefs.mesher)
        self.events.preferences_changed.emit(prefs)

    def preferences(self) -> Preferences:
        """The session's state as preferences, to be written to the store."""
        known = {f.name for f in fields(Preferences)}
        values = {
            "render_distance": self.render_distance,
            "mouse_sensitivity": self.look_sensitivity,
            "invert_y": self.invert_y,
            "fov": self.view.camera.fov,
            "brush_shape": self.tools.brush.shape,
            "brush_mode": self.tools.brush.mode,
            "brush_radius": self.tools.brush.radius,
            "block": self.world.palette[self.tools.brush.block].name,
            "history_budget_mib": self.history.budget // 2**20,
            "horizontal_flight": self.horizontal_flight,
            "memory_budget_mib": self.memory_budget // 2**20,
            "palette_sort": self.colours.sort,
            "mesher": self.mesher,
            **{k: v for k, v in asdict(self.view.render).items() if k in known},
        }
        return Preferences(**values)
