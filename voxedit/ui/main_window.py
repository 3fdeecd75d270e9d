"""The main window: the viewport in the middle, menus, toolbars and the docks around it, all following
the session."""

from __future__ import annotations

import signal
import sys
from dataclasses import replace

from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.edit import pick
from voxedit.render_settings import RenderSettings
from voxedit.session import EditorSession, Preferences, menu_tools, tool_info
from voxedit.storage import WorldFileError
from voxedit.ui.clipboard_actions import ClipboardActions
from voxedit.ui.dialogs import add_buttons, make_action, spin_row
from voxedit.ui.errors import DamageStatus, ErrorReporter
from voxedit.ui.files import FileActions, default_box
from voxedit.ui.help import show_about, show_shortcuts
from voxedit.ui.history_view import HistoryMirror
from voxedit.ui.panels import editing_docks
from voxedit.ui.preferences import PreferencesDialog
from voxedit.ui.selection_panel import SelectionPanel
from voxedit.ui.stats_panel import StatsPanel
from voxedit.ui.terrain_stream import StreamStatus
from voxedit.ui.viewport import Viewport

#: View toggles: (object name, menu text, shortcut, setting, value when on, value when off)
VIEW_TOGGLES = (
    ("ao", "&Ambient Occlusion", "F2", "ao", True, False),
    ("quads", "Greedy &Quads Overlay", "F3", "overlay", "quads", "none"),
    ("light", "&Light Levels", "F4", "overlay", "light", "none"),
    ("wireframe", "&Wireframe", "F5", "wireframe", True, False),
    ("borders", "Chunk &Borders", "F6", "chunk_borders", True, False),
    ("occlusion", "&Occlusion Culling", "F8", "occlusion_culling", True, False),  # cave culling; F7 freezes it too
)
#: how soon a close that waits for a running save looks again (ms)
CLOSE_RETRY_MS = 100


class MainWindow(QtWidgets.QMainWindow):
    def __init__(self, session: EditorSession):
        super().__init__()
        self.session = session
        self.settings = QtCore.QSettings()
        self.resize(1280, 800)
        self.viewport = Viewport(session, self)
        self.setCentralWidget(self.viewport.canvas)
        self.history = HistoryMirror(session.history, self)
        self.stats = StatsPanel(self.viewport.presenter.adapter_name, self)
        self.clipboard = ClipboardActions(self, session)
        self.docks = editing_docks(session, self.history, self)
        self.docks["selection"] = QtWidgets.QDockWidget("Selection", self)
        self.docks["selection"].setObjectName("selection")
        left, right = QtCore.Qt.DockWidgetArea.LeftDockWidgetArea, QtCore.Qt.DockWidgetArea.RightDockWidgetArea
        for name in ("brush", "palette", "light"):
            self.addDockWidget(left, self.docks[name])
        self.addDockWidget(right, self.stats)
        self.addDockWidget(right, self.docks["selection"])
        self.addDockWidget(right, self.docks["history"])
        self.tabifyDockWidget(self.stats, self.docks["selection"])
        self.cursor_info = QtWidgets.QLabel()
        self.statusBar().addPermanentWidget(self.cursor_info)
        self.viewport.cursor_info.connect(self.cursor_info.setText)
        self.viewport.frame_drawn.connect(self.stats.show_stats)
        self.view_actions: dict[str, QtGui.QAction] = {}
        self.tool_actions: dict[str, QtGui.QAction] = {}
        self.files = FileActions(self, session, self.settings)
        self.errors = ErrorReporter(self)
        self.stream_status = StreamStatus(session, self.statusBar())
        self.damage_status = DamageStatus(session, self.statusBar())
        self._interrupts = 0  # Ctrl+C in the terminal, counted: the first asks, the next quits
        self._keeping_work = False  # a later Ctrl+C wrote the recovery file: close without asking, and keep it
        self._close_waiting = False  # a close waits for a running save
        self._build_menus()
        commands = {**self.clipboard.actions, "select": self.tool_actions["select"]}
        self.docks["selection"].setWidget(SelectionPanel(session, commands))
        events = session.events
        events.document_changed.connect(self._update_title)
        session.view.events.render.connect(self._show_render_settings)
        session.tools.events.name.connect(self._on_tool_changed)
        events.message.connect(lambda text: self.statusBar().showMessage(text, 8000))
        self._restore_preferences()
        self._update_title()
        self.statusBar().showMessage(f"Rendering with {self.viewport.presenter.adapter_name}", 15000)
        self.viewport.canvas.setFocus()

    # ---------------------------------------------------------------- menus
    def _build_menus(self) -> None:
        file_menu = self.menuBar().addMenu("&File")
        files = self.files
        self._action(file_menu, "new", "&New", "Ctrl+N", files.new)
        self._action(file_menu, "open", "&Open…", "Ctrl+O", files.open_dialog)
        recent = file_menu.addMenu("Open &Recent")
        recent.aboutToShow.connect(lambda: files.fill_recent_menu(recent))
        files.fill_recent_menu(recent)
        self._action(file_menu, "save", "&Save", "Ctrl+S", files.save)
        self._action(file_menu, "save_as", "Save &As…", "Ctrl+Shift+S", files.save_as)
        file_menu.addSeparator()
        self._action(file_menu, "import_vox", "&Import .vox…", "Ctrl+I", files.import_vox_dialog)
        self._action(file_menu, "export_vox", "Export .&vox…", "Ctrl+E", files.export_vox_dialog)
        self._action(file_menu, "export_mesh", "Export &Mesh (glTF)…", "Ctrl+Shift+E", files.export_mesh_dialog)
        self._action(file_menu, "screenshot", "Export Screens&hot…", "F12", self._on_screenshot_triggered)
        file_menu.addSeparator()
        self._action(file_menu, "quit", "&Quit", QtGui.QKeySequence.StandardKey.Quit, self.close)
        self._build_edit_menu()
        self._build_tools_menu()
        self._build_view_menu()
        help_menu = self.menuBar().addMenu("&Help")
        self._action(help_menu, "shortcuts", "&Keyboard Shortcuts", "F1", lambda: show_shortcuts(self))
        self._action(help_menu, "about", "&About voxedit", "", self._on_about_triggered)

    def _build_edit_menu(self) -> None:
        menu = self.menuBar().addMenu("&Edit")
        stack = self.history.stack
        undo = stack.createUndoAction(self, "&Undo")
        undo.setObjectName("undo")
        undo.setShortcuts([QtGui.QKeySequence("Ctrl+Z")])
        redo = stack.createRedoAction(self, "&Redo")
        redo.setObjectName("redo")
        redo.setShortcuts([QtGui.QKeySequence("Ctrl+Shift+Z"), QtGui.QKeySequence("Ctrl+Y")])
        menu.addActions([undo, redo])
        menu.addSeparator()
        clip = self.clipboard.actions
        menu.addActions([clip[name] for name in ("cut", "copy", "paste", "paste_in_place", "delete")])
        menu.addSeparator()
        menu.addActions([clip[name] for name in ("fill_selection", "replace", "deselect")])
        self._action(menu, "abort", "&Cancel", "Esc", self._on_cancel_triggered)
        selection = menu.addMenu("Nudge and &Move Selection")
        selection.addActions([a for name, a in clip.items() if name.startswith(("nudge_", "move_"))])
        paste = menu.addMenu("Paste Pre&view")
        paste.addActions([clip[name] for name in ("turn", "flip_x", "flip_z", "paste_replaces")])
        menu.addSeparator()
        self._action(menu, "preferences", "&Preferences…", "Ctrl+,", self._on_preferences_triggered)

    def _build_tools_menu(self) -> None:
        menu = self.menuBar().addMenu("&Tools")
        toolbar = self.addToolBar("Tools")
        toolbar.setObjectName("tools toolbar")
        group = QtGui.QActionGroup(self)
        for tool in menu_tools():  # every tool registered where its class is defined (voxedit.session)
            name = tool.name
            action = self._toggle(
                menu, name, tool.text, tool.shortcut, lambda on, n=name: on and setattr(self.session.tools, "name", n)
            )
            action.setChecked(name == self.session.tools.name)
            action.setStatusTip(tool.hint)
            group.addAction(action)
            toolbar.addAction(action)
            self.tool_actions[name] = action
        toolbar.addAction(self.clipboard.actions["paste_replaces"])
        menu.addSeparator()
        next_mode = self.session.tools.next_brush_mode
        self._action(menu, "brush_mode", "Next Brush &Mode (add, remove, paint)", "Tab", next_mode)
        self._action(menu, "smaller", "Smaller Brush", "[", lambda: self._step_radius(-1))
        self._action(menu, "bigger", "Bigger Brush", "]", lambda: self._step_radius(1))
        blocks = menu.addMenu("Block")
        blocks.addActions(self.docks["palette"].widget().number_shortcuts(self))

    def _build_view_menu(self) -> None:
        view_menu = self.menuBar().addMenu("&View")
        toolbar = self.addToolBar("View")
        toolbar.setObjectName("view toolbar")
        overlays = QtGui.QActionGroup(self)
        overlays.setExclusionPolicy(QtGui.QActionGroup.ExclusionPolicy.ExclusiveOptional)
        for name, text, shortcut, setting, on, off in VIEW_TOGGLES:
            slot = lambda state, s=setting, a=on, b=off: setattr(
                self.session.view, "render", replace(self.session.view.render, **{s: a if state else b})
            )  # noqa: E731
            action = self._toggle(view_menu, name, text, shortcut, slot)
            if setting == "overlay":
                overlays.addAction(action)
            toolbar.addAction(action)
            self.view_actions[name] = action
        self._show_render_settings(self.session.view.render)
        view_menu.addSeparator()
        freeze = self._toggle(
            view_menu, "freeze", "&Freeze Culling", "F7", lambda on: setattr(self.session.view, "frozen_culling", on)
        )
        self.session.view.events.frozen_culling.connect(lambda on: freeze.setChecked(on))  # a script may set it
        toolbar.addAction(freeze)
        self.view_actions["freeze"] = freeze
        view_menu.addSeparator()
        orbit = self._toggle(view_menu, "orbit", "&Orbit Camera", "O", self._on_orbit_toggled)
        toolbar.addAction(orbit)
        self.view_actions["orbit"] = orbit
        self.session.view.events.camera_mode.connect(lambda mode: orbit.setChecked(mode == "orbit"))
        self._action(view_menu, "frame", "&Frame Selection", "F", self._on_frame_triggered)
        self._action(view_menu, "home", "&Home View", "Home", self.session.home)
        canvas_size = self._action(view_menu, "canvas_size", "&Canvas Size…", "", self._on_canvas_size_triggered)
        canvas_size.setEnabled(self.session.canvas is not None)
        self.session.events.canvas_changed.connect(lambda canvas: canvas_size.setEnabled(canvas is not None))
        view_menu.addSeparator()
        for dock in (self.stats, *self.docks.values()):
            view_menu.addAction(dock.toggleViewAction())

    def _show_render_settings(self, settings: RenderSettings) -> None:
        """Check the View toggles as the session's render settings say (without sending them back)."""
        for name, _, _, setting, on, _ in VIEW_TOGGLES:
            action = self.view_actions[name]
            was = action.blockSignals(True)
            action.setChecked(getattr(settings, setting) == on)
            action.blockSignals(was)

    def _on_tool_changed(self, name: str) -> None:
        if name in self.tool_actions:  # the paste preview has no button: it comes from Paste and Import
            self.tool_actions[name].setChecked(True)
        self.statusBar().showMessage(tool_info(name).hint, 8000)

    def _on_orbit_toggled(self, on: bool) -> None:
        self.session.view.camera_mode = "orbit" if on else "fly"

    def _on_frame_triggered(self) -> None:
        """Show the selection whole, or the voxel under the cursor's neighbourhood."""
        if self.session.selection is not None:
            self.session.frame()
            return
        hit = self.viewport.hit_under_pointer()
        if hit is not None:
            self.session.frame((tuple(c - 4 for c in hit.voxel), tuple(c + 5 for c in hit.voxel)))

    def _on_canvas_size_triggered(self) -> None:
        """Grow the empty world's canvas (it never shrinks below what it is)."""
        canvas = self.session.canvas
        dialog = QtWidgets.QDialog(self)
        dialog.setWindowTitle("Canvas Size")
        form = QtWidgets.QFormLayout(dialog)
        row, spins = spin_row(canvas.size, list(canvas.size), 1024)
        form.addRow("Size (x, y, z)", row)
        add_buttons(dialog, form)
        if dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted:
            grown = [s.value() - c for s, c in zip(spins, canvas.size)]  # split evenly on x and z, up on y
            lo = (canvas.lo[0] - grown[0] // 2, canvas.lo[1], canvas.lo[2] - grown[2] // 2)
            hi = (
                canvas.hi[0] + grown[0] - grown[0] // 2,
                canvas.hi[1] + grown[1],
                canvas.hi[2] + grown[2] - grown[2] // 2,
            )
            self.session.set_canvas(canvas.grown_to(lo, hi))

    def _on_cancel_triggered(self) -> None:
        """Esc: cancel what the tool is doing (a stroke, a box being drawn, a paste preview), else deselect."""
        session = self.session
        busy = session.history.in_stroke or session.tools.name == "paste"
        busy = busy or (session.tools.name == "select" and session.tool.drawing)
        if busy:
            session.tool.abort()
        else:
            session.deselect()

    def _step_radius(self, step: int) -> None:
        brush = self.session.tools.brush
        self.session.tools.brush = replace(self.session.tools.brush, radius=max(0, min(32, brush.radius + step)))

    def _action(self, menu, name, text, shortcut, slot) -> QtGui.QAction:
        action = make_action(self, name, text, shortcut, slot)
        menu.addAction(action)
        return action

    def _toggle(self, menu, name, text, shortcut, slot) -> QtGui.QAction:
        action = self._action(menu, name, text, shortcut, lambda *_: None)
        action.setCheckable(True)
        action.setToolTip(f"{text.replace('&', '')} ({shortcut})")
        action.toggled.connect(slot)
        return action

    # ---------------------------------------------------------------- title
    def _update_title(self) -> None:
        path, copy_of = self.session.document.path, self.session.document.copy_of
        name = QtCore.QFileInfo(path).fileName() if path else "untitled"
        if not path and copy_of:  # opened while another editor held the file
            name = f"{QtCore.QFileInfo(copy_of).fileName()} (read-only copy)"
        self.setWindowTitle(f"{name}[*] — voxedit")
        self.setWindowModified(self.session.modified)

    # ---------------------------------------------------------------- slots
    def _on_screenshot_triggered(self) -> None:
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self, "Export Screenshot", "screenshot.png", "PNG (*.png)")
        if path:
            self.save_screenshot(path)

    def save_screenshot(self, path: str) -> None:
        """Write what the viewport shows to a PNG, without the crosshair and labels drawn over it; a dialog
        says so when it cannot."""
        overlay = self.viewport.overlay
        overlay.hide()
        try:
            image = self.viewport.canvas.grab()
        finally:
            overlay.show()
        if not image.save(path, "PNG"):
            QtWidgets.QMessageBox.warning(self, "Export Screenshot", f"Could not write {path}.")

    def _on_about_triggered(self) -> None:
        show_about(self, self.viewport.presenter.adapter_name)

    def _on_preferences_triggered(self) -> None:
        dialog = PreferencesDialog(self.session.preferences(), self)
        if dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted:
            self.session.apply_preferences(dialog.values())
            self.save_preferences()

    # ---------------------------------------------------------- preferences
    def _restore_preferences(self) -> None:
        geometry, state = self.settings.value("window/geometry"), self.settings.value("window/state")
        if state is not None:
            self.restoreState(state)
        if geometry is not None:  # after the docks, which would otherwise resize the window again
            self.restoreGeometry(geometry)
        self.session.apply_preferences(Preferences.load(self.settings))

    def save_preferences(self) -> None:
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        self.session.preferences().save(self.settings)
        self.settings.sync()

    # ---------------------------------------------------------------- world
    def cursor_cell(self) -> tuple[int, int, int]:
        """The cell in front of the face at the middle of the view, or 8 blocks ahead of the camera."""
        canvas = self.viewport.canvas
        origin, direction = self.viewport.ray(canvas.width() / 2, canvas.height() / 2)
        hit = pick(self.session.world, origin, direction)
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
            row, spins = spin_row(values, -1_000_000, 1_000_000)
            form.addRow(label, row)
            boxes += spins
        form.addRow(QtWidgets.QLabel(f"At most {limit} cells a side."))
        add_buttons(dialog, form)
        if dialog.exec() != QtWidgets.QDialog.DialogCode.Accepted:
            return None
        values = [b.value() for b in boxes]
        return tuple(values[:3]), tuple(values[3:])

    # ------------------------------------------------------------- closing
    def interrupt(self) -> bool:
        """Ctrl+C in the terminal (SIGINT); True when the editor should end now.

        The first closes the window as Ctrl+Q does, asking about unsaved changes (Cancel keeps it open).
        Any later one, also while that question is up (the signal's timer runs in the dialog's event loop
        too), quits keeping the work: see `_quit_keeping_work`."""
        self._interrupts += 1
        if self._interrupts == 1:
            return self.close()
        return self._quit_keeping_work()

    def _quit_keeping_work(self) -> bool:
        """Write unsaved work to the recovery file, say where on stderr, and close without asking; True when
        the editor should end. A close already asking its question closes once the app's exit ends it.

        When the recovery cannot be written, the window stays open (the work is only here) and says why."""
        try:
            recovery = self.session.files.autosave()
        except WorldFileError as error:
            print(f"voxedit: unsaved work could not be written, so the editor stays open: {error}", file=sys.stderr)
            return False
        if recovery is not None:
            print(f"voxedit: unsaved work written to {recovery}", file=sys.stderr)
        self._keeping_work = True
        return self.close()  # False while a save runs: the window then closes, and the editor ends, after it

    def closeEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self.files.busy:  # a save runs under its progress dialog: close once it is done, never mid-write
            event.ignore()
            if not self._close_waiting:
                self._close_waiting = True
                QtCore.QTimer.singleShot(CLOSE_RETRY_MS, self._close_after_work)
            return
        if not self._may_close():
            event.ignore()
            return
        self.save_preferences()
        self.stream_status.stop()
        self.session.close()
        self.session.executor.shutdown()  # no job may report to a canvas that is gone
        self.errors.uninstall()
        self.viewport.shutdown()
        super().closeEvent(event)

    def _close_after_work(self) -> None:
        """The close that waited for a save; after a later Ctrl+C the editor then ends as it would have."""
        self._close_waiting = False
        if self.close() and self._keeping_work:
            QtWidgets.QApplication.exit(128 + signal.SIGINT)

    def _may_close(self) -> bool:
        """Whether the window may close: once unsaved changes are saved or discarded (their recovery file goes
        then), or at once after a later Ctrl+C, which keeps the recovery file (also one that came while the
        question was up: the question then ends unanswered)."""
        if self._keeping_work:
            return True
        answered = self.files.maybe_save()
        if self._keeping_work:
            return True
        if answered:
            self.session.files.discard_recovery()
        return answered

    def event(self, event) -> bool:
        if event.type() == QtCore.QEvent.Type.WindowBlocked:  # a modal dialog took the keyboard
            self.viewport.release_keys()
        return super().event(event)

    def focusOutEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.viewport.release_keys()
        super().focusOutEvent(event)
