"""The open world as a document: New, Open, Save, Save As, recent files, autosave and recovery,
.vox import and export, mesh export. Nothing is lost: unsaved changes are asked about, errors
are shown in a dialog and the open world is kept.
"""

from __future__ import annotations

from pathlib import Path

from PySide6 import QtCore, QtWidgets

from voxedit.edit import EditGroup, commit
from voxedit.export import export_glb
from voxedit.storage import SUFFIX, WorldFileError, open_world, save_world
from voxedit.storage.models import box_to_model, merge_models
from voxedit.terrain import spawn_camera
from voxedit.ui.terrain_stream import NewWorldDialog
from voxedit.vox import VoxFormatError, read_vox, write_vox
from voxedit.world import CHUNK_SIZE, WORLD_HEIGHT, World

AUTOSAVE_MS = 3 * 60 * 1000
MAX_RECENT = 8
WORLD_FILTER = f"voxedit worlds (*{SUFFIX})"


def recovery_path(world_path: str | None) -> Path:
    """Where the autosave of a world goes: beside its file, or in the app-data folder while untitled."""
    if world_path:
        return Path(world_path + ".recovery")
    folder = Path(QtCore.QStandardPaths.writableLocation(QtCore.QStandardPaths.StandardLocation.AppDataLocation))
    folder.mkdir(parents=True, exist_ok=True)
    return folder / f"untitled{SUFFIX}.recovery"


class Progress:
    """A progress dialog for long saves and loads; shows itself only after half a second."""

    def __init__(self, parent, text: str):
        self.dialog = QtWidgets.QProgressDialog(text, None, 0, 100, parent)
        self.dialog.setWindowModality(QtCore.Qt.WindowModality.WindowModal)
        self.dialog.setMinimumDuration(500)

    def __call__(self, done: int, total: int) -> None:
        self.dialog.setValue(int(100 * done / max(1, total)))
        QtWidgets.QApplication.processEvents()

    def close(self) -> None:
        self.dialog.reset()


class Document(QtCore.QObject):
    """Owns the file side of the window's world."""

    def __init__(self, window):
        super().__init__(window)
        self.window = window
        self.settings = QtCore.QSettings()
        self.autosave_timer = QtCore.QTimer(self)
        self.autosave_timer.setInterval(AUTOSAVE_MS)
        self.autosave_timer.timeout.connect(self.autosave)
        self.autosave_timer.start()
        self._watch(window.world)

    @property
    def world(self) -> World:
        return self.window.world

    # -------------------------------------------------------------- title
    def _watch(self, world: World) -> None:
        world.add_listener(self._on_world_changed)
        self.update_title()

    def _on_world_changed(self, _keys) -> None:
        self.window.setWindowModified(self.world.modified)

    def update_title(self) -> None:
        name = Path(self.world.path).name if self.world.path else "untitled"
        self.window.setWindowTitle(f"{name}[*] — voxedit")
        self.window.setWindowModified(self.world.modified)

    # -------------------------------------------------------- new / open
    def maybe_save(self) -> bool:
        """Ask about unsaved changes; True when it is fine to throw the world away now."""
        if not self.world.modified:
            return True
        answer = QtWidgets.QMessageBox.question(
            self.window,
            "Unsaved changes",
            "The world has unsaved changes. Save them first?",
            QtWidgets.QMessageBox.StandardButton.Save
            | QtWidgets.QMessageBox.StandardButton.Discard
            | QtWidgets.QMessageBox.StandardButton.Cancel,
        )
        if answer == QtWidgets.QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QtWidgets.QMessageBox.StandardButton.Discard

    def new(self) -> None:
        """A new generated world, from the settings of the New World dialog."""
        if not self.maybe_save():
            return
        dialog = NewWorldDialog(int(self.window.viewport.settings.fog_chunks), self.window)
        if dialog.exec() != QtWidgets.QDialog.DialogCode.Accepted:
            return
        generator = dialog.generator()
        self.window.viewport.set_setting("fog_chunks", float(dialog.distance.value()))
        self.replace_world(World(generator=generator), spawn_camera(generator))

    def open_dialog(self) -> None:
        if not self.maybe_save():
            return
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self.window, "Open World", "", WORLD_FILTER)
        if path:
            self.open(path)

    def open(self, path: str) -> bool:
        """Open a world file; on error a dialog says why and the current world stays."""
        progress = Progress(self.window, f"Opening {Path(path).name}…")
        try:
            world = open_world(path, progress)
        except WorldFileError as error:
            self.show_error("Open World", str(error))
            return False
        finally:
            progress.close()
        self.replace_world(world)
        self.add_recent(path)
        return True

    def replace_world(self, world: World, camera=None) -> None:
        self.world.remove_listener(self._on_world_changed)
        self.discard_recovery()
        self.window.set_world(world, camera)
        self._watch(world)

    # --------------------------------------------------------------- save
    def save(self) -> bool:
        if self.world.path is None:
            return self.save_as()
        return self._save_to(self.world.path)

    def save_as(self) -> bool:
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.window, "Save World As", f"world{SUFFIX}", WORLD_FILTER)
        if not path:
            return False
        if not path.endswith(SUFFIX):
            path += SUFFIX
        return self._save_to(path)

    def _save_to(self, path: str) -> bool:
        self.window.store_view_in(self.world)
        old_recovery = recovery_path(self.world.path)
        progress = Progress(self.window, f"Saving {Path(path).name}…")
        try:
            save_world(self.world, path, progress)
        except WorldFileError as error:
            self.show_error("Save World", str(error))
            return False
        finally:
            progress.close()
        old_recovery.unlink(missing_ok=True)
        self.add_recent(path)
        self.update_title()
        self.window.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def autosave(self) -> None:
        """Write a complete copy beside the world (or to app data) if there are unsaved changes."""
        if not self.world.modified:
            return
        try:
            save_world(self.world, recovery_path(self.world.path), as_copy=True)
        except WorldFileError as error:
            self.window.statusBar().showMessage(f"Autosave failed: {error}", 10000)

    def discard_recovery(self) -> None:
        recovery_path(self.world.path).unlink(missing_ok=True)

    def offer_recovery(self) -> None:
        """After a crash an autosave is left behind: offer to open it."""
        path = recovery_path(self.world.path)
        if not path.exists():
            return
        answer = QtWidgets.QMessageBox.question(
            self.window, "Recover", f"voxedit did not close properly. Recover the autosave from {path}?"
        )
        if answer == QtWidgets.QMessageBox.StandardButton.Yes:
            try:
                world = open_world(path)
            except WorldFileError as error:
                self.show_error("Recover", str(error))
                return
            world.path = self.world.path
            world.unsaved_chunks = set(world.chunk_keys())  # recovered work is not saved yet
            self.world.remove_listener(self._on_world_changed)
            self.window.set_world(world)
            self._watch(world)
        else:
            path.unlink(missing_ok=True)

    # ------------------------------------------------------------ recents
    def recent_files(self) -> list[str]:
        value = self.settings.value("recent_files", [])
        return [value] if isinstance(value, str) else list(value or [])

    def add_recent(self, path: str) -> None:
        path = str(Path(path).resolve())
        recent = [path] + [p for p in self.recent_files() if p != path]
        self.settings.setValue("recent_files", recent[:MAX_RECENT])

    def fill_recent_menu(self, menu: QtWidgets.QMenu) -> None:
        menu.clear()
        for path in self.recent_files():
            menu.addAction(path, lambda p=path: self.maybe_save() and self.open(p))
        menu.setEnabled(bool(self.recent_files()))

    # ----------------------------------------------------- import / export
    def import_vox_dialog(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self.window, "Import .vox", "", "MagicaVoxel (*.vox)")
        if path:
            self.import_vox(path, self.window.cursor_cell())

    def import_vox(self, path: str, at) -> None:
        """Place the models of a .vox file with their lowest corner at cell `at`, as one undo step."""
        try:
            models = read_vox(path)
        except (VoxFormatError, OSError) as error:
            self.show_error("Import .vox", str(error))
            return
        _, blocks = merge_models(models)
        lo = [int(a) for a in at]
        lo[1] = max(0, min(lo[1], WORLD_HEIGHT - blocks.shape[1]))
        size = [min(s, WORLD_HEIGHT - lo[1]) if axis == 1 else s for axis, s in enumerate(blocks.shape)]
        blocks = blocks[:, : size[1], :]
        hi = [a + s for a, s in zip(lo, blocks.shape)]
        old = self.world.get_region(lo, hi)
        new = old.copy()
        new[blocks != 0] = blocks[blocks != 0]
        group = EditGroup()
        group.add(commit(self.world, lo, old, new))
        self.window.editing.push_done(group, f"Import {Path(path).name}")

    def export_vox_dialog(self) -> None:
        self._export_box(
            "Export .vox",
            256,
            "model.vox",
            "MagicaVoxel (*.vox)",
            lambda path, box: write_vox(path, *box_to_model(self.world, *box)),
        )

    def export_mesh_dialog(self) -> None:
        def write(path, box):
            triangles = export_glb(self.world, path, *box)
            self.window.statusBar().showMessage(f"Exported {triangles:,} triangles to {path}", 5000)

        self._export_box("Export Mesh", 1024, "mesh.glb", "glTF binary (*.glb)", write)

    def _export_box(self, title: str, limit: int, default_name: str, file_filter: str, write) -> None:
        """Ask for a box and a file, then `write(path, box)`; a failure is shown in a dialog."""
        box = self.window.ask_box(title, limit=limit)
        if box is None:
            return
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.window, title, default_name, file_filter)
        if path:
            try:
                write(path, box)
            except (ValueError, OSError) as error:
                self.show_error(title, str(error))

    def show_error(self, title: str, message: str) -> None:
        QtWidgets.QMessageBox.critical(self.window, title, message)


def default_box(cell) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    """The chunk around a cell, as the starting box of export dialogs."""
    lo = tuple((int(c) // CHUNK_SIZE) * CHUNK_SIZE for c in cell)
    return lo, tuple(v + CHUNK_SIZE for v in lo)
