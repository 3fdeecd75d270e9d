"""The main window: the viewport in the middle, menus, a view toolbar and the stats dock."""

from __future__ import annotations

from PySide6 import QtGui, QtWidgets

from voxedit.camera import Camera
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
        self.stats = StatsPanel(self.viewport.presenter.adapter_name, self)
        self.addDockWidget(QtGui.Qt.DockWidgetArea.RightDockWidgetArea, self.stats)
        self.viewport.frame_drawn.connect(self.stats.show_stats)
        self.view_actions: dict[str, QtGui.QAction] = {}
        self._build_menus()
        self.statusBar().showMessage(f"Rendering with {self.viewport.presenter.adapter_name}")
        self.viewport.canvas.setFocus()

    # ---------------------------------------------------------------- menus
    def _build_menus(self) -> None:
        file_menu = self.menuBar().addMenu("&File")
        self._action(file_menu, "screenshot", "Export &Screenshot…", "Ctrl+Shift+S", self._on_screenshot_triggered)
        file_menu.addSeparator()
        self._action(file_menu, "quit", "&Quit", QtGui.QKeySequence.StandardKey.Quit, self.close)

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
        view_menu.addAction(self.stats.toggleViewAction())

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
