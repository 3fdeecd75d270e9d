"""The File menu's side of the window: New, Open, Save, Save As, recent files, autosave and recovery,
.vox import and export, mesh export.

The session does the work; this asks the questions and shows what went
wrong. Nothing is lost: unsaved changes are asked about, and an error closes
any progress dialog before its message appears, so the message can be read
and dismissed, and the open world stays. A world file open in another editor
is refused with who holds it, and a read-only copy is offered instead. A file
replaced under the open world (a sync client, a checkout) is not saved over
without asking. Unsaved work that an editor left in a recovery file is
offered whenever its world is opened (the session says which is news).
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path

from PySide6 import QtCore, QtWidgets

from voxedit.session import EditorSession
from voxedit.storage import (
    SUFFIX,
    WorldFileError,
    WorldLockedError,
    WorldReplacedError,
    export_vox,
    read_vox_clip,
)
from voxedit.storage.gltf import export_glb
from voxedit.storage.vox import VoxFormatError
from voxedit.storage.vox_import import ClipTooLargeError
from voxedit.terrain import spawn_camera
from voxedit.ui.dialogs import busy_cursor
from voxedit.ui.terrain_stream import NewWorldDialog
from voxedit.world import CHUNK_SIZE, World

AUTOSAVE_MS = 3 * 60 * 1000
MAX_RECENT = 8
WORLD_FILTER = f"voxedit worlds (*{SUFFIX})"
Buttons = QtWidgets.QMessageBox.StandardButton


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
        self.dialog.hide()


class FileActions(QtCore.QObject):
    """The window's file dialogs around its session; keeps the recent files in `settings`."""

    def __init__(self, window, session: EditorSession, settings: QtCore.QSettings):
        super().__init__(window)
        self.window = window
        self.session = session
        self.settings = settings
        self.autosave_timer = QtCore.QTimer(self)
        self.autosave_timer.setInterval(AUTOSAVE_MS)
        self.autosave_timer.timeout.connect(self.autosave)
        self.autosave_timer.start()
        #: a save or an open is running; its progress dialog lets events through, so the window waits for it
        self.busy = False

    # -------------------------------------------------------- new / open
    def maybe_save(self) -> bool:
        """Ask about unsaved changes; True when it is fine to throw the world away now."""
        if not self.session.modified:
            return True
        answer = QtWidgets.QMessageBox.question(
            self.window,
            "Unsaved changes",
            "The world has unsaved changes. Save them first?",
            Buttons.Save | Buttons.Discard | Buttons.Cancel,
        )
        if answer == Buttons.Save:
            return self.save()
        return answer == Buttons.Discard

    def new(self) -> None:
        """A new world from the New World dialog: generated terrain, or an empty canvas for a model."""
        if not self.maybe_save():
            return
        dialog = NewWorldDialog(self.session.feed.render_distance, self.window)
        if dialog.exec() != QtWidgets.QDialog.DialogCode.Accepted:
            return
        self.session.files.discard_recovery()
        if dialog.wants_canvas:
            self.session.new_canvas(dialog.canvas_size(), dialog.ground.value())
            return
        generator = dialog.generator()
        self.session.view.render_distance = dialog.distance.value()
        self.session.replace_world(World(generator=generator), spawn_camera(generator))
        self.session.view.camera_mode = "fly"

    def open_dialog(self) -> None:
        if not self.maybe_save():
            return
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self.window, "Open World", "", WORLD_FILTER)
        if path:
            self.open(path)

    def open(self, path: str, keep_recovery: bool = False) -> bool:
        """Open a world file; on error a dialog says why and the current world stays. Unsaved work on it that
        an editor left behind is offered.

        The autosave of the world it replaces is deleted (its changes were saved or discarded), unless
        `keep_recovery`: at start-up, the untitled world's autosave waits to be offered another time.
        """
        previous_recovery = None if keep_recovery else self.session.files.recovery_path()
        name = Path(path).name
        opened = self._with_progress(
            f"Opening {name}…",
            "Open World",
            partial(self.session.files.open, path),
            on_locked=lambda error: self._open_copy(path, error),
        )
        if not opened:
            return False
        if previous_recovery is not None:  # before the offer: reopening a world, its autosave is no news
            previous_recovery.unlink(missing_ok=True)
        self.add_recent(path)
        self.offer_recovery()
        return True

    # --------------------------------------------------------------- save
    def save(self) -> bool:
        if self.session.document.path is None:
            return self.save_as()
        return self._save_to(self.session.document.path)

    def save_as(self) -> bool:
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.window, "Save World As", f"world{SUFFIX}", WORLD_FILTER)
        if not path:
            return False
        if not path.endswith(SUFFIX):
            path += SUFFIX
        return self._save_to(path)

    def _save_to(self, path: str, overwrite: bool = False) -> bool:
        save = partial(self.session.save, path, overwrite=overwrite)
        replaced = partial(self._on_replaced, path)
        if not self._with_progress(f"Saving {Path(path).name}…", "Save World", save, on_replaced=replaced):
            return False
        self.add_recent(path)
        self.window.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def _on_replaced(self, path: str, _error: WorldReplacedError) -> bool:
        """The file at the world's `path` is another one now (a sync client, a checkout): ask before writing
        over it. Overwrite writes the whole world in its place, Save As writes it elsewhere and leaves that
        file be; True when the world was saved."""
        box = QtWidgets.QMessageBox(
            QtWidgets.QMessageBox.Icon.Warning,
            "File replaced",
            f"The file {path} was replaced by another program since it was opened. "
            "Overwrite it with this world, or Save As a new file?",
            parent=self.window,
        )
        overwrite = box.addButton("Overwrite", QtWidgets.QMessageBox.ButtonRole.DestructiveRole)
        save_as = box.addButton("Save As…", QtWidgets.QMessageBox.ButtonRole.AcceptRole)
        box.addButton(Buttons.Cancel)
        box.exec()
        if box.clickedButton() == overwrite:
            return self._save_to(path, overwrite=True)
        return box.clickedButton() == save_as and self.save_as()

    def _open_copy(self, path: str, error: WorldLockedError) -> bool:
        """The file is open in another editor: say who has it, and offer a read-only copy (untitled, so a
        later Save asks for a new name); True when the copy was opened."""
        answer = QtWidgets.QMessageBox.question(
            self.window,
            "World in use",
            f"{error}.\n\nOpen a read-only copy? It opens untitled: saving it asks for a new name, and the "
            "other editor's file is left alone.",
            Buttons.Open | Buttons.Cancel,
        )
        if answer != Buttons.Open:
            return False
        name = Path(path).name
        return self._with_progress(
            f"Opening a copy of {name}…", "Open World", partial(self.session.files.open, path, read_only=True)
        )

    def _with_progress(self, text: str, title: str, work, on_locked=None, on_replaced=None) -> bool:
        """Run `work(progress)` under a progress dialog; on WorldFileError close the dialog first, then say why
        (or hand the error to `on_locked` for a file another editor holds, to `on_replaced` for a file
        replaced under the world, and return what that returns)."""
        progress = Progress(self.window, text)
        self.busy = True
        try:
            work(progress)
        except WorldFileError as error:
            progress.close()
            for kind, handle in ((WorldLockedError, on_locked), (WorldReplacedError, on_replaced)):
                if handle is not None and isinstance(error, kind):
                    return handle(error)
            self.show_error(title, str(error))
            return False
        finally:
            self.busy = False
        progress.close()
        return True

    def autosave(self) -> None:
        """Write a complete copy to the recovery file if there are unsaved changes."""
        try:
            self.session.files.autosave()
        except WorldFileError as error:
            self.window.statusBar().showMessage(f"Autosave failed: {error}", 10000)

    def offer_recovery(self) -> None:
        """Offer the unsaved work that an editor left on the world now open (a crash, a kill, a second Ctrl+C):
        recover it, or throw it away. The session says whether there is any that is news."""
        path = self.session.files.pending_recovery()
        if path is None:
            return
        answer = QtWidgets.QMessageBox.question(
            self.window,
            "Recover",
            f"An editor ended without saving its work on this world. Recover the unsaved work from {path}?",
        )
        if answer != Buttons.Yes:
            self.session.files.discard_recovery()
            return
        try:
            self.session.files.recover()
        except WorldFileError as error:
            self.show_error("Recover", str(error))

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
            self.preview_vox(path)

    def preview_vox(self, path: str) -> None:
        """Show the models of a .vox file where a click would place them (the paste preview)."""
        try:
            clip = read_vox_clip(path)
        except ClipTooLargeError as error:  # a wide, sparse scene: it can be placed, only not shown first
            self._import_at_camera(path, error)
            return
        except (VoxFormatError, OSError) as error:
            self.show_error("Import .vox", str(error))
            return
        self.session.start_paste(clip, f"Import {Path(path).name}")
        sx, sy, sz = clip.shape
        self.window.statusBar().showMessage(
            f"{Path(path).name}: {sx} × {sy} × {sz}. Click to place it; R turns, X and Z flip, Esc cancels", 10000
        )

    def _import_at_camera(self, path: str, error: ClipTooLargeError) -> None:
        """Offer to place a scene too large to preview with its lowest corner at the camera's cell."""
        at = tuple(int(math.floor(v)) for v in self.session.view.camera.position)
        answer = QtWidgets.QMessageBox.question(
            self.window,
            "Import .vox",
            f"{error}.\n\nImport it with its lowest corner at the camera ({at[0]} {at[1]} {at[2]})? "
            "Undo takes it away.",
        )
        if answer != Buttons.Yes:
            return
        try:
            with busy_cursor():
                self.session.import_vox(path, at)
        except (VoxFormatError, OSError) as error:
            self.show_error("Import .vox", str(error))
            return
        self.window.statusBar().showMessage(f"Imported {Path(path).name} with its lowest corner at {at}", 10000)

    def export_vox_dialog(self) -> None:
        def write(path, lo, hi, mask):
            models = export_vox(self.session.world, path, lo, hi, mask)
            shape = " × ".join(str(b - a) for a, b in zip(lo, hi))
            placed = f" as {models} models in a scene" if models > 1 else ""
            self.window.statusBar().showMessage(f"Exported {shape}{placed} to {path}", 5000)

        self._export_box("Export .vox", 1024, "model.vox", "MagicaVoxel (*.vox)", write)

    def export_mesh_dialog(self) -> None:
        def write(path, lo, hi, mask):
            triangles = export_glb(self.session.world, path, lo, hi, mask)
            self.window.statusBar().showMessage(f"Exported {triangles:,} triangles to {path}", 5000)

        self._export_box("Export Mesh", 1024, "mesh.glb", "glTF binary (*.glb)", write)

    def _export_box(self, title: str, limit: int, default_name: str, file_filter: str, write) -> None:
        """Write the selection (its masked-out cells empty) to a file the user names, with `write(path, lo,
        hi, mask)`; with nothing selected a dialog asks for a box. A failure is shown in a dialog."""
        selection = self.session.selection
        if selection is not None:
            box = (selection.box.lo, selection.box.hi, selection.mask)
        else:
            asked = self.window.ask_box(title, limit=limit)
            if asked is None:
                return
            box = (*asked, None)
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.window, title, default_name, file_filter)
        if path:
            try:
                write(path, *box)
            except (ValueError, OSError) as error:
                self.show_error(title, str(error))

    def show_error(self, title: str, message: str) -> None:
        QtWidgets.QMessageBox.critical(self.window, title, message)


def default_box(cell) -> tuple[tuple[int, int, int], tuple[int, int, int]]:
    """The chunk around a cell, as the starting box of export dialogs."""
    lo = tuple((int(c) // CHUNK_SIZE) * CHUNK_SIZE for c in cell)
    return lo, tuple(v + CHUNK_SIZE for v in lo)
