"""The Edit menu's selection and clipboard commands, and the keys that nudge or move a selection.

Copy also puts the clip on the system clipboard, so two editor windows can
exchange one; Paste takes a clip from there first, and shows it where a
click would put it (the paste tool: R turns it, X and Z flip it). Whatever
else is there under the clip's name (damaged, hostile, too large) is
refused with a ClipFormatError, which the status bar shows, and nothing is
pasted. A clip larger than another window would take (MAX_CLIP_CELLS) is
kept for this window only.
"""

from __future__ import annotations

import math

from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.edit.clipboard import CLIP_MIME, MAX_CLIP_CELLS, Clip, ClipFormatError
from voxedit.session import EditorSession
from voxedit.ui.dialogs import add_buttons, make_action
from voxedit.ui.palette_panel import swatch

#: keys that nudge the selection (with Alt: move what it holds): (name, key, direction in the view)
NUDGES = (
    ("left", "Left", "left"),
    ("right", "Right", "right"),
    ("away", "Up", "away"),
    ("toward", "Down", "toward"),
    ("up", "PgUp", "up"),
    ("down", "PgDown", "down"),
)


class ClipboardActions(QtCore.QObject):
    def __init__(self, window, session: EditorSession):
        super().__init__(window)
        self.window = window
        self.session = session
        self.actions: dict[str, QtGui.QAction] = {}
        add = self._add
        add("cut", "Cu&t", "Ctrl+X", self.cut)
        add("copy", "&Copy", "Ctrl+C", self.copy)
        add("paste", "&Paste", "Ctrl+V", self.paste)
        add("paste_in_place", "Paste in &Place", "Ctrl+Shift+V", self.paste_in_place)
        add("delete", "&Delete", QtGui.QKeySequence.StandardKey.Delete, lambda: self._with_selection(session.delete))
        add("fill_selection", "&Fill Selection", "Ctrl+Shift+F", lambda: self._with_selection(session.fill_selection))
        add("replace", "&Replace…", "Ctrl+H", self.replace_dialog)
        add("deselect", "Dese&lect", "Ctrl+D", session.deselect)
        add("turn", "Turn Paste", "R", lambda: self._paste_tool("turn", 1))
        add("flip_x", "Flip Paste Along X", "X", lambda: self._paste_tool("flip", 0))
        add("flip_z", "Flip Paste Along Z", "Z", lambda: self._paste_tool("flip", 2))
        replace = add("paste_replaces", "Paste &Replaces", "", self._on_paste_replaces_toggled)
        replace.setCheckable(True)
        replace.setChecked(session.tools.paste_replaces)
        replace.setToolTip("Pasting writes the clip's air too (off: the clip's air leaves the world alone)")
        session.tools.events.paste_replaces.connect(lambda on: replace.setChecked(on))  # a script may set it
        for name, key, direction in NUDGES:
            add(f"nudge_{name}", f"Nudge Selection {direction.capitalize()}", key, lambda d=direction: self.nudge(d))
            add(
                f"move_{name}",
                f"Move Selection {direction.capitalize()}",
                f"Alt+{key}",
                lambda d=direction: self.nudge(d, True),
            )
        session.tools.events.name.connect(self._on_tool_changed)
        self._on_tool_changed(session.tools.name)

    def _add(self, name, text, shortcut, slot) -> QtGui.QAction:
        action = make_action(self.window, name, text, shortcut, slot)
        self.window.addAction(action)
        self.actions[name] = action
        return action

    def _on_tool_changed(self, name: str) -> None:
        for action in ("turn", "flip_x", "flip_z"):
            self.actions[action].setEnabled(name == "paste")

    def _on_paste_replaces_toggled(self) -> None:
        self.session.tools.paste_replaces = self.actions["paste_replaces"].isChecked()

    def _paste_tool(self, method: str, value: int) -> None:
        if self.session.tools.name == "paste":
            getattr(self.session.tool, method)(value)

    def _with_selection(self, command) -> None:
        if self.session.selection is None:
            self.window.statusBar().showMessage("Nothing is selected: the selection tool is M", 5000)
            return
        command()

    # ------------------------------------------------------------ clipboard
    def copy(self) -> None:
        self._with_selection(lambda: self._publish(self.session.copy()))

    def cut(self) -> None:
        def cut():
            self.session.cut()
            self._publish(self.session.clipboard)

        self._with_selection(cut)

    def _publish(self, clip: Clip) -> None:
        """Put the clip on the system clipboard; one past what `Clip.from_bytes` takes goes there as text
        only, so that a paste here takes the session's clip rather than an older one from there."""
        data = QtCore.QMimeData()
        sx, sy, sz = clip.shape
        if clip.voxels.size <= MAX_CLIP_CELLS:
            data.setData(CLIP_MIME, QtCore.QByteArray(clip.to_bytes()))
            data.setText(f"voxedit clip, {sx} × {sy} × {sz}")
        else:
            data.setText(f"voxedit clip, {sx} × {sy} × {sz}, too large for other windows")
            self.window.statusBar().showMessage(
                f"Copied {sx} × {sy} × {sz}: more than the {MAX_CLIP_CELLS:,} cells another window takes, so it "
                "pastes in this window only",
                8000,
            )
        QtWidgets.QApplication.clipboard().setMimeData(data)

    def clip(self) -> Clip | None:
        """The clip to paste: one another window put on the system clipboard, else the session's. None when
        there is none, or when what the system clipboard holds as a clip is not one (the status bar says
        which)."""
        data = QtWidgets.QApplication.clipboard().mimeData()
        if data is not None and data.hasFormat(CLIP_MIME):
            try:
                return Clip.from_bytes(bytes(data.data(CLIP_MIME)))
            except ClipFormatError as error:
                self.window.statusBar().showMessage(f"Cannot paste the clip on the clipboard: {error}", 10000)
                return None
        if self.session.clipboard is None:
            self.window.statusBar().showMessage("The clipboard is empty", 5000)
        return self.session.clipboard

    def paste(self) -> None:
        clip = self.clip()
        if clip is None:
            return
        self.session.start_paste(clip)
        self.window.statusBar().showMessage("Click to paste; R turns, X and Z flip, Esc cancels", 8000)

    def paste_in_place(self) -> None:
        clip = self.clip()
        if clip is not None:
            try:
                self.session.paste(clip, None, self.session.tools.paste_mode)
            except ValueError as error:
                self.window.statusBar().showMessage(str(error), 8000)

    def replace_dialog(self) -> None:
        """Ask for the block to replace and the block to replace it with, then replace in the selection."""
        if self.session.selection is None:
            self._with_selection(lambda: None)
            return
        dialog = QtWidgets.QDialog(self.window)
        dialog.setWindowTitle("Replace in Selection")
        form = QtWidgets.QFormLayout(dialog)
        choices = []
        for title in ("Replace", "With"):
            combo = QtWidgets.QComboBox()
            for block in self.session.world.palette:
                combo.addItem(swatch(block.color), block.name, block.id)
            choices.append(combo)
            form.addRow(title, combo)
        choices[0].setCurrentIndex(max(0, choices[0].findData(self.session.tools.brush.block)))
        add_buttons(dialog, form)
        if dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted:
            self.session.replace_in_selection(None, choices[0].currentData(), choices[1].currentData())

    # -------------------------------------------------------------- nudging
    def nudge(self, direction: str, move_contents: bool = False) -> None:
        """Move the selection one cell (with its contents, for Alt) in a direction of the view: left, right,
        away and toward snap to the world axis nearest that way on the ground; up and down are y."""
        session = self.session
        if session.selection is None:
            return
        offset = _view_step(session.view.camera.yaw, direction)
        if move_contents:
            try:
                session.move(None, offset)
            except ValueError as error:
                self.window.statusBar().showMessage(str(error), 5000)
        else:
            session.nudge_selection(offset)


def _view_step(yaw: float, direction: str) -> tuple[int, int, int]:
    if direction in ("up", "down"):
        return (0, 1 if direction == "up" else -1, 0)
    angle = math.radians(yaw) + {"away": 0, "right": math.pi / 2, "toward": math.pi, "left": -math.pi / 2}[direction]
    x, z = math.sin(angle), -math.cos(angle)
    return (round(x), 0, 0) if abs(x) >= abs(z) else (0, 0, round(z))
