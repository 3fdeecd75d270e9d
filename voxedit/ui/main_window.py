"""The main window: the viewport in the middle, menus, toolbars and the docks around it."""

from __future__ import annotations

from PySide6 import QtGui, QtWidgets

from voxedit.camera import Camera
from voxedit.ui.edit_controller import EditController
from voxedit.ui.panels import editing_docks
from voxedit.ui.stats_panel import StatsPanel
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
    def __init__(self, world: World, title: str = "demo world", camera: Camera | None = None):
        super().__init__()
        self.world = world
        self.setWindowTitle(f"{title} — voxedit")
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
        self._build_menus()
        self.statusBar().showMessage(f"Rendering with {self.viewport.presenter.adapter_name}")
        self.viewport.canvas.setFocus()

    # ---------------------------------------------------------------- menus
    def _build_menus(self) -> None:
        file_menu = self.menuBar().addMenu("&File")
        self._action(file_menu, "screenshot", "Export &Screenshot…", "Ctrl+Shift+S", self._on_screenshot_triggered)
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

    def _build_tools_menu(self) -> None:
        menu = self.menuBar().addMenu("&Tools")
        toolbar = self.addToolBar("Tools")
        toolbar.setObjectName("tools toolbar")
        group = QtGui.QActionGroup(self)
        for name, text, shortcut in (("brush", "&Brush", "B"), ("light", "&Light", "T")):
            action = self._toggle(
                menu, name, text, shortcut, name == "brush", lambda on, n=name: on and self.editing.set_tool(n)
            )
            group.addAction(action)
            toolbar.addAction(action)
            self.tool_actions[name] = action
            self.view_actions.pop(name)
        self.editing.tool_changed.connect(lambda name: self.tool_actions[name].setChecked(True))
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

    def closeEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.viewport.shutdown()
        super().closeEvent(event)

    def focusOutEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.viewport.release_keys()
        super().focusOutEvent(event)
