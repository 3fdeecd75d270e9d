"""The main window: the viewport in the middle, menus, toolbars and the docks around it."""

from __future__ import annotations

from dataclasses import asdict, replace

from PySide6 import QtGui, QtWidgets

from voxedit.camera import Camera
from voxedit.edit import pick
from voxedit.ui.document import Document, default_box
from voxedit.ui.edit_controller import EditController
from voxedit.ui.errors import ErrorReporter
from voxedit.ui.help import show_about, show_shortcuts
from voxedit.ui.panels import editing_docks
from voxedit.ui.preferences import Preferences, PreferencesDialog, apply_preferences, current_preferences
from voxedit.ui.stats_panel import StatsPanel
from voxedit.ui.terrain_stream import TerrainStream
from voxedit.ui.viewport import Viewport
from voxedit.world import World

#: View toggles: (object name, menu text, shortcut, setting, value when on, value when off, on at start)
VIEW_TOGGLES = (
    ("ao", "&Ambient Occlusion", "F2", "ao", True, False, True),
    ("quads", "Greedy &Quads Overlay", "F3", "overlay", "quads", "none", False),
    ("light", "&Light Levels", "F4", "overlay", "light", "none", False),
    ("wireframe", "&Wireframe", "F5", "wireframe", True, False, False),
    ("borders", "Chunk &Borders", "F6", "chunk_borders", True, False, False),
)


class MainWindow(QtWidgets.QMainWindow):
    def __init__(self, world: World, camera: Camera | None = None):
        super().__init__()
        self.world = world
        self.resize(1280, 800)
        self.viewport = Viewport(world, camera, self)
        self.setCentralWidget(self.viewport.canvas)
        self.editing = EditController(self.viewport, self)
        self.stats = StatsPanel(self.viewport.presenter.adapter_name, self)
        self.docks = editing_docks(self.editing, self)
        left, right = QtGui.Qt.DockWidgetArea.LeftDockWidgetArea, QtGui.Qt.DockWidgetArea.RightDockWidgetArea
        for name in ("brush", "palette", "light"):
            self.addDockWidget(left, self.docks[name])
        self.addDockWidget(right, self.stats)
        self.addDockWidget(right, self.docks["history"])
        self.viewport.frame_drawn.connect(self.stats.show_stats)
        self.view_actions: dict[str, QtGui.QAction] = {}
        self.tool_actions: dict[str, QtGui.QAction] = {}
        self.document = Document(self)
        self.errors = ErrorReporter(self)
        self.terrain: TerrainStream | None = None
        self._build_menus()
        self._restore_preferences()
        self._follow_generator()
        self.statusBar().showMessage(f"Rendering with {self.viewport.presenter.adapter_name}")
        self.viewport.canvas.setFocus()

    # ---------------------------------------------------------------- menus
    def _build_menus(self) -> None:
        file_menu = self.menuBar().addMenu("&File")
        doc = self.document
        self._action(file_menu, "new", "&New", "Ctrl+N", doc.new)
        self._action(file_menu, "open", "&Open…", "Ctrl+O", doc.open_dialog)
        recent = file_menu.addMenu("Open &Recent")
        recent.aboutToShow.connect(lambda: doc.fill_recent_menu(recent))
        doc.fill_recent_menu(recent)
        self._action(file_menu, "save", "&Save", "Ctrl+S", doc.save)
        self._action(file_menu, "save_as", "Save &As…", "Ctrl+Shift+S", doc.save_as)
        file_menu.addSeparator()
        self._action(file_menu, "import_vox", "&Import .vox…", "Ctrl+I", doc.import_vox_dialog)
        self._action(file_menu, "export_vox", "Export .&vox…", "Ctrl+E", doc.export_vox_dialog)
        self._action(file_menu, "export_mesh", "Export &Mesh (glTF)…", "Ctrl+Shift+E", doc.export_mesh_dialog)
        self._action(file_menu, "screenshot", "Export Screens&hot…", "F12", self._on_screenshot_triggered)
        file_menu.addSeparator()
        self._action(file_menu, "quit", "&Quit", QtGui.QKeySequence.StandardKey.Quit, self.close)

        self._build_edit_menu()
        self._build_tools_menu()
        view_menu = self.menuBar().addMenu("&View")
        toolbar = self.addToolBar("View")
        toolbar.setObjectName("view toolbar")
        overlays = QtGui.QActionGroup(self)
        overlays.setExclusionPolicy(QtGui.QActionGroup.ExclusionPolicy.ExclusiveOptional)
        for name, text, shortcut, setting, on, off, checked in VIEW_TOGGLES:
            action = self._toggle(
                view_menu,
                name,
                text,
                shortcut,
                checked,
                lambda state, s=setting, a=on, b=off: self.viewport.set_setting(s, a if state else b),
            )
            if setting == "overlay":
                overlays.addAction(action)
            toolbar.addAction(action)
        view_menu.addSeparator()
        freeze = self._toggle(view_menu, "freeze", "&Freeze Culling", "F7", False, self.viewport.set_culling_frozen)
        toolbar.addAction(freeze)
        view_menu.addSeparator()
        for dock in (self.stats, *self.docks.values()):
            view_menu.addAction(dock.toggleViewAction())
        help_menu = self.menuBar().addMenu("&Help")
        self._action(help_menu, "shortcuts", "&Keyboard Shortcuts", "F1", lambda: show_shortcuts(self))
        self._action(help_menu, "about", "&About voxedit", "", self._on_about_triggered)

    def _build_edit_menu(self) -> None:
        menu = self.menuBar().addMenu("&Edit")
        stack = self.editing.undo_stack
        undo = stack.createUndoAction(self, "&Undo")
        undo.setObjectName("undo")
        undo.setShortcuts([QtGui.QKeySequence("Ctrl+Z")])
        redo = stack.createRedoAction(self, "&Redo")
        redo.setObjectName("redo")
        redo.setShortcuts([QtGui.QKeySequence("Ctrl+Shift+Z"), QtGui.QKeySequence("Ctrl+Y")])
        menu.addActions([undo, redo])
        menu.addSeparator()
        self._action(menu, "abort", "&Cancel Stroke", "Esc", self.editing.abort_stroke)
        menu.addSeparator()
        self._action(menu, "preferences", "&Preferences…", "Ctrl+,", self._on_preferences_triggered)

    def _build_tools_menu(self) -> None:
        menu = self.menuBar().addMenu("&Tools")
        toolbar = self.addToolBar("Tools")
        toolbar.setObjectName("tools toolbar")
        group = QtGui.QActionGroup(self)
        for name, text, shortcut in (("brush", "&Brush", "B"), ("fill", "&Fill", "G"), ("light", "&Light", "T")):
            action = self._toggle(
                menu, name, text, shortcut, name == "brush", lambda on, n=name: on and self.editing.set_tool(n)
            )
            group.addAction(action)
            toolbar.addAction(action)
            self.tool_actions[name] = action
            self.view_actions.pop(name)
        self.editing.tool_changed.connect(lambda name: self.tool_actions[name].setChecked(True))
        self.editing.message.connect(lambda text: self.statusBar().showMessage(text, 8000))
        menu.addSeparator()
        self._action(menu, "smaller", "Smaller Brush", "[", lambda: self._step_radius(-1))
        self._action(menu, "bigger", "Bigger Brush", "]", lambda: self._step_radius(1))
        blocks = menu.addMenu("Block")
        blocks.addActions(self.docks["palette"].widget().number_shortcuts(self))

    def _step_radius(self, step: int) -> None:
        panel = self.docks["brush"].widget()
        panel.radius.setValue(panel.radius.value() + step)

    def _action(self, menu, name, text, shortcut, slot) -> QtGui.QAction:
        action = QtGui.QAction(text, self)
        action.setObjectName(name)
        action.setShortcut(QtGui.QKeySequence(shortcut))
        action.triggered.connect(slot)
        menu.addAction(action)
        return action

    def _toggle(self, menu, name, text, shortcut, checked, slot) -> QtGui.QAction:
        action = self._action(menu, name, text, shortcut, lambda *_: None)
        action.setCheckable(True)
        action.setChecked(checked)
        action.setToolTip(f"{text.replace('&', '')} ({shortcut})")
        action.toggled.connect(slot)
        self.view_actions[name] = action
        return action

    # ---------------------------------------------------------------- slots
    def _on_screenshot_triggered(self) -> None:
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self, "Export Screenshot", "screenshot.png", "PNG (*.png)")
        if path:
            self.save_screenshot(path)

    def save_screenshot(self, path: str) -> None:
        """Write what the viewport shows to a PNG; a dialog says so when it cannot."""
        if not self.viewport.canvas.grab().save(path, "PNG"):
            QtWidgets.QMessageBox.warning(self, "Export Screenshot", f"Could not write {path}.")

    # ---------------------------------------------------------- preferences
    def _restore_preferences(self) -> None:
        settings = self.document.settings
        geometry, state = settings.value("window/geometry"), settings.value("window/state")
        if state is not None:
            self.restoreState(state)
        if geometry is not None:  # after the docks, which would otherwise resize the window again
            self.restoreGeometry(geometry)
        apply_preferences(self, Preferences.load(settings))

    def save_preferences(self) -> None:
        settings = self.document.settings
        settings.setValue("window/geometry", self.saveGeometry())
        settings.setValue("window/state", self.saveState())
        current_preferences(self).save(settings)
        settings.sync()

    def _on_about_triggered(self) -> None:
        show_about(self, self.viewport.presenter.adapter_name)

    def _on_preferences_triggered(self) -> None:
        dialog = PreferencesDialog(current_preferences(self), self)
        if dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted:
            apply_preferences(self, dialog.values())
            if self.terrain is not None:
                self.terrain.set_distance(dialog.values().render_distance)
            self.save_preferences()

    # ---------------------------------------------------------------- world
    def set_world(self, world: World, camera: Camera | None = None) -> None:
        """Show another world: fresh undo history, its saved camera (or `camera`), streaming if generated."""
        self.world = world
        self.editing.undo_stack.clear()
        saved = world.metadata.get("camera")
        if saved:
            self.viewport.camera = replace(self.viewport.camera, **saved)
        elif camera is not None:
            self.viewport.camera = replace(camera, fov=self.viewport.camera.fov)
        self.viewport.set_world(world)
        self._follow_generator()

    def _follow_generator(self) -> None:
        """Stream terrain around the camera while the world has a generator."""
        if self.terrain is not None:
            self.terrain.close()
            self.terrain = None
        if self.world.generator is not None:
            self.terrain = TerrainStream(self, int(self.viewport.settings.fog_chunks))

    def store_view_in(self, world: World) -> None:
        """Put the camera and render settings into the world's metadata, to be saved with it."""
        c = self.viewport.camera
        world.metadata["camera"] = {"x": c.x, "y": c.y, "z": c.z, "yaw": c.yaw, "pitch": c.pitch}
        world.metadata["render"] = {k: v for k, v in asdict(self.viewport.settings).items() if k != "preview"}

    def cursor_cell(self) -> tuple[int, int, int]:
        """The cell in front of the face at the middle of the view, or 8 blocks ahead of the camera."""
        width, height = self.viewport.canvas.get_logical_size()
        origin, direction = self.viewport.ray(width / 2, height / 2)
        hit = pick(self.world, origin, direction)
        if hit is not None:
            return hit.outside
        return tuple(int(v) for v in origin + 8 * direction)

    def ask_box(self, title: str, limit: int):
        """A box [lo, hi) chosen in a dialog, starting from the chunk under the view; None if cancelled."""
        lo, hi = default_box(self.cursor_cell())
        dialog = QtWidgets.QDialog(self)
        dialog.setWindowTitle(title)
        form = QtWidgets.QFormLayout(dialog)
        boxes = []
        for label, values in (("From (x, y, z)", lo), ("To (x, y, z), exclusive", hi)):
            row = QtWidgets.QHBoxLayout()
            for v in values:
                spin = QtWidgets.QSpinBox()
                spin.setRange(-1_000_000, 1_000_000)
                spin.setValue(v)
                row.addWidget(spin)
                boxes.append(spin)
            form.addRow(label, row)
        form.addRow(QtWidgets.QLabel(f"At most {limit} cells a side."))
        buttons = QtWidgets.QDialogButtonBox(
            QtWidgets.QDialogButtonBox.StandardButton.Ok | QtWidgets.QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(dialog.accept)
        buttons.rejected.connect(dialog.reject)
        form.addRow(buttons)
        if dialog.exec() != QtWidgets.QDialog.DialogCode.Accepted:
            return None
        values = [b.value() for b in boxes]
        return tuple(values[:3]), tuple(values[3:])

    def closeEvent(self, event) -> None:  # noqa: N802 - Qt override
        if not self.document.maybe_save():
            event.ignore()
            return
        self.document.discard_recovery()
        self.save_preferences()
        if self.terrain is not None:
            self.terrain.close()
        self.errors.uninstall()
        self.viewport.shutdown()
        super().closeEvent(event)

    def focusOutEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.viewport.release_keys()
        super().focusOutEvent(event)
