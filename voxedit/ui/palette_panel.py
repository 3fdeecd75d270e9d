"""The palette dock: the world's colours as swatches, and the dialogs that add, edit and delete them.

It shows the session's palette and writes every change through the
session, so each is one undo step and the dock redraws from the
`palette_changed` event like any other view (an undo, an import and a
script's change look the same here). Keys 1-9 choose the first nine
swatches in the order shown; their number is painted on the swatch.
"""

from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import MAX_LIGHT, Block, hex_colour
from voxedit.session import BrushSettings, EditorSession
from voxedit.storage import PaletteFileError
from voxedit.ui.dialogs import add_buttons, busy_cursor

SWATCH = 30
PALETTE_FILTER = "GIMP palette (*.gpl);;MagicaVoxel palette (*.png)"
ID_ROLE = QtCore.Qt.ItemDataRole.UserRole


def swatch(color, size: int = 22, label: str = "") -> QtGui.QIcon:
    """A square of `color` (RGB, or RGBA drawn over a checkerboard), with `label` in its corner."""
    pixmap = QtGui.QPixmap(size, size)
    pixmap.fill(QtGui.QColor(255, 255, 255))
    painter = QtGui.QPainter(pixmap)
    half = size // 2
    painter.fillRect(0, 0, half, half, QtGui.QColor(190, 190, 190))
    painter.fillRect(half, half, size - half, size - half, QtGui.QColor(190, 190, 190))
    painter.fillRect(0, 0, size, size, QtGui.QColor(*color))
    if label:
        r, g, b = color[:3]
        ink = QtGui.QColor(0, 0, 0) if r * 0.3 + g * 0.59 + b * 0.11 > 140 else QtGui.QColor(255, 255, 255)
        painter.setPen(ink)
        painter.drawText(QtCore.QRect(2, 1, size - 3, size - 2), QtCore.Qt.AlignmentFlag.AlignLeft, label)
    painter.end()
    return QtGui.QIcon(pixmap)


def describe(block: Block) -> str:
    """A swatch's tooltip: its name, colour and what is special about it."""
    parts = [block.name, hex_colour(block.rgba)]
    if block.see_through:
        parts.append(f"see-through ({block.rgba[3] * 100 // 255} % opaque)")
    if block.emission:
        parts.append(f"light {block.emission}")
    return "  ".join(parts)


class PalettePanel(QtWidgets.QWidget):
    """The swatches, and buttons to add, edit, delete, sort, import and export colours."""

    def __init__(self, session: EditorSession):
        super().__init__()
        self.session = session
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        buttons = QtWidgets.QHBoxLayout()
        self.add = self._button(buttons, "add_colour", "+", "Add a colour (the colour dialog)", self.add_colour)
        self.delete = self._button(buttons, "delete_colour", "−", "Delete the chosen colour", self.delete_colour)
        self.edit = self._button(
            buttons, "edit_colour", "Edit…", "Edit the chosen colour (double-click)", self.edit_colour
        )
        self.sort = self._button(buttons, "sort_hue", "Hue", "Show the colours sorted by hue", self._on_sort_toggled)
        self.sort.setCheckable(True)
        buttons.addStretch()
        self.files = self._button(buttons, "palette_files", "⋯", "Import or export a palette", None)
        menu = QtWidgets.QMenu(self.files)
        menu.addAction("Import Palette…", self.import_dialog).setObjectName("import_palette")
        menu.addAction("Export Palette…", self.export_dialog).setObjectName("export_palette")
        self.files.setMenu(menu)
        self.files.setPopupMode(QtWidgets.QToolButton.ToolButtonPopupMode.InstantPopup)
        layout.addLayout(buttons)
        self.list = QtWidgets.QListWidget()
        self.list.setObjectName("swatches")
        self.list.setViewMode(QtWidgets.QListView.ViewMode.IconMode)
        self.list.setResizeMode(QtWidgets.QListView.ResizeMode.Adjust)
        self.list.setMovement(QtWidgets.QListView.Movement.Static)
        self.list.setIconSize(QtCore.QSize(SWATCH, SWATCH))
        self.list.setGridSize(QtCore.QSize(66, 62))
        self.list.setWordWrap(True)
        font = self.list.font()
        font.setPointSizeF(font.pointSizeF() * 0.85)  # names under the swatches, two short lines at most
        self.list.setFont(font)
        layout.addWidget(self.list)
        self._shortcuts: list[QtGui.QAction] = []
        # an import adds its colours one by one: the swatches are rebuilt once, when the event loop is back
        self._refresh_soon = QtCore.QTimer(self, singleShot=True, interval=0)
        self._refresh_soon.timeout.connect(self.refresh)
        self.list.currentItemChanged.connect(self._on_current_changed)
        self.list.itemDoubleClicked.connect(lambda _item: self.edit_colour())
        session.events.palette_changed.connect(lambda _change: self._refresh_soon.start())
        session.tools.events.brush.connect(self._on_brush_changed)
        self.refresh()

    def _button(self, row, name, text, tip, slot) -> QtWidgets.QToolButton:
        button = QtWidgets.QToolButton()
        button.setObjectName(name)
        button.setText(text)
        button.setToolTip(tip)
        if slot is not None:
            button.clicked.connect(slot)
        row.addWidget(button)
        return button

    # ------------------------------------------------------------- showing
    def refresh(self) -> None:
        """Show the palette as it is now, in the session's order, the current block chosen."""
        palette = self.session.palette
        was = self.list.blockSignals(True)
        self.list.clear()
        for i, block_id in enumerate(self.session.colours.swatch_ids()):
            block = palette[block_id]
            key = str(i + 1) if i < 9 else ""
            item = QtWidgets.QListWidgetItem(swatch(block.rgba, SWATCH, key), block.name)
            item.setData(ID_ROLE, block_id)
            item.setToolTip(describe(block) + (f"  (key {key})" if key else ""))
            self.list.addItem(item)
        self.list.blockSignals(was)
        self.sort.setChecked(self.session.colours.sort == "hue")
        self._on_brush_changed(self.session.tools.brush)
        self._name_shortcuts()

    def item_of(self, block_id: int) -> QtWidgets.QListWidgetItem | None:
        for row in range(self.list.count()):
            item = self.list.item(row)
            if item.data(ID_ROLE) == block_id:
                return item
        return None

    def current_id(self) -> int | None:
        item = self.list.currentItem()
        return None if item is None else int(item.data(ID_ROLE))

    def _on_brush_changed(self, brush: BrushSettings) -> None:
        item = self.item_of(brush.block)
        if item is not None and item is not self.list.currentItem():
            was = self.list.blockSignals(True)
            self.list.setCurrentItem(item)
            self.list.blockSignals(was)
        builtin = self.session.palette.is_builtin(brush.block)
        self.delete.setEnabled(not builtin)
        self.delete.setToolTip("Built-in blocks stay in every palette" if builtin else "Delete the chosen colour")

    def _on_current_changed(self, item, _previous) -> None:
        if item is not None:
            self.session.set_block(int(item.data(ID_ROLE)))

    def _on_sort_toggled(self) -> None:
        self.session.colours.sort = "hue" if self.sort.isChecked() else "id"

    # ----------------------------------------------------------- shortcuts
    def number_shortcuts(self, parent: QtWidgets.QWidget) -> list[QtGui.QAction]:
        """Actions for keys 1-9: the first nine swatches as shown."""
        for i in range(9):
            action = QtGui.QAction(parent)
            action.setShortcut(QtGui.QKeySequence(str(i + 1)))
            action.triggered.connect(lambda _=False, n=i: self._choose_swatch(n))
            parent.addAction(action)
            self._shortcuts.append(action)
        self._name_shortcuts()
        return self._shortcuts

    def _choose_swatch(self, n: int) -> None:
        ids = self.session.colours.swatch_ids()
        if n < len(ids):
            self.session.set_block(ids[n])

    def _name_shortcuts(self) -> None:
        ids = self.session.colours.swatch_ids()
        for i, action in enumerate(self._shortcuts):
            name = self.session.palette[ids[i]].name if i < len(ids) else "(none)"
            action.setText(f"Block {i + 1}: {name}")

    # ------------------------------------------------------------- editing
    def add_colour(self) -> None:
        """The colour dialog; the colour chosen becomes a new entry, and the current block."""
        current = self.session.palette[self.session.tools.brush.block].rgba
        options = QtWidgets.QColorDialog.ColorDialogOption.ShowAlphaChannel
        color = QtWidgets.QColorDialog.getColor(QtGui.QColor(*current), self, "Add a Colour", options)
        if color.isValid():
            self._attempt(lambda: self.session.colours.add(color.getRgb()))

    def edit_colour(self) -> None:
        """Edit the chosen entry's colour, name, light and see-through flag, as one undo step."""
        block_id = self.current_id()
        if block_id is None:
            return
        palette = self.session.palette
        dialog = ColourDialog(palette[block_id], palette.is_builtin(block_id), self)
        if dialog.exec() == QtWidgets.QDialog.DialogCode.Accepted:
            self._attempt(lambda: self.session.colours.edit(block_id, **dialog.changes()))

    def delete_colour(self) -> None:
        """Delete the chosen entry; if voxels hold it, ask which entry takes their place."""
        block_id = self.current_id()
        if block_id is None:
            return
        with busy_cursor():
            used = self.session.colours.in_use(block_id)
        replacement = None
        if used:
            replacement = ask_replacement(self, self.session, block_id)
            if replacement is None:
                return
        self._attempt(lambda: self.session.colours.delete(block_id, replacement))

    def _attempt(self, change) -> None:
        """Make a palette change (it may search a big world's stored chunks: a busy cursor meanwhile)."""
        try:
            with busy_cursor():
                change()
        except ValueError as error:
            QtWidgets.QMessageBox.warning(self, "Palette", str(error))

    # --------------------------------------------------------------- files
    def import_dialog(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self, "Import Palette", "", PALETTE_FILTER)
        if path:
            self.import_palette(path)

    def import_palette(self, path: str) -> None:
        try:
            message = self.session.colours.import_palette(path)
        except PaletteFileError as error:
            QtWidgets.QMessageBox.warning(self, "Import Palette", str(error))
            return
        self.session.events.message.emit(message)

    def export_dialog(self) -> None:
        path, chosen = QtWidgets.QFileDialog.getSaveFileName(self, "Export Palette", "palette.gpl", PALETTE_FILTER)
        if not path:
            return
        if not path.lower().endswith((".gpl", ".png")):
            path += ".png" if "png" in chosen else ".gpl"
        try:
            self.session.colours.export_palette(path)
        except (OSError, PaletteFileError) as error:
            QtWidgets.QMessageBox.warning(self, "Export Palette", str(error))
            return
        self.session.events.message.emit(f"Palette written to {path}")


class ColourDialog(QtWidgets.QDialog):
    """One entry's colour, name, emission (0-15) and see-through flag; a built-in block keeps its name."""

    def __init__(self, block: Block, builtin: bool, parent=None):
        super().__init__(parent)
        self.setWindowTitle(f"Edit {block.name}")
        self.block = block
        self.rgba = block.rgba
        form = QtWidgets.QFormLayout(self)
        self.colour = QtWidgets.QPushButton("Choose…")
        self.colour.setObjectName("colour")
        self.colour.clicked.connect(self._choose_colour)
        self.name = QtWidgets.QLineEdit(block.name)
        self.name.setEnabled(not builtin)
        self.name.setToolTip("Built-in blocks keep their names" if builtin else "")
        self.emission = QtWidgets.QSpinBox()
        self.emission.setRange(0, MAX_LIGHT)
        self.emission.setValue(block.emission)
        self.emission.setToolTip("The light it gives off, as a torch (14) or glowstone (15)")
        self.see_through = QtWidgets.QCheckBox("drawn blended, like water and glass")
        self.see_through.setChecked(block.see_through)
        self.see_through.toggled.connect(self._on_see_through)
        form.addRow("Colour", self.colour)
        form.addRow("Name", self.name)
        form.addRow("Light", self.emission)
        form.addRow("See-through", self.see_through)
        add_buttons(self, form)
        self._show_colour()

    def _choose_colour(self) -> None:
        options = QtWidgets.QColorDialog.ColorDialogOption.ShowAlphaChannel
        color = QtWidgets.QColorDialog.getColor(QtGui.QColor(*self.rgba), self, "Colour", options)
        if color.isValid():
            self.set_colour(color.getRgb())

    def set_colour(self, rgba) -> None:
        self.rgba = tuple(rgba)
        was = self.see_through.blockSignals(True)
        self.see_through.setChecked(self.rgba[3] < 255)
        self.see_through.blockSignals(was)
        self._show_colour()

    def _on_see_through(self, on: bool) -> None:
        alpha = (self.block.rgba[3] if self.block.see_through else 128) if on else 255
        self.rgba = (*self.rgba[:3], alpha)
        self._show_colour()

    def _show_colour(self) -> None:
        self.colour.setIcon(swatch(self.rgba, 22))
        self.colour.setText(hex_colour(self.rgba))

    def changes(self) -> dict:
        """What `session.colours.edit` takes: only what differs from the entry."""
        changes = {}
        if self.rgba != self.block.rgba:
            changes["color"] = self.rgba
        if self.name.text().strip() != self.block.name:
            changes["name"] = self.name.text().strip()
        if self.emission.value() != self.block.emission:
            changes["emission"] = self.emission.value()
        return changes


def ask_replacement(parent, session: EditorSession, block_id: int) -> int | None:
    """Which entry takes the place of `block_id` in the voxels that hold it (None: cancelled)."""
    palette = session.palette
    dialog = QtWidgets.QDialog(parent)
    dialog.setWindowTitle(f"Delete {palette[block_id].name}")
    form = QtWidgets.QFormLayout(dialog)
    form.addRow(
        QtWidgets.QLabel(f"Voxels of {palette[block_id].name} remain in the world.\nWhich colour replaces them?")
    )
    combo = QtWidgets.QComboBox()
    combo.setObjectName("replacement")
    others = [palette[i] for i in session.colours.swatch_ids() if i != block_id]
    for other in others:
        combo.addItem(swatch(other.rgba), other.name, other.id)
    combo.setCurrentIndex(combo.findData(palette.nearest(palette[block_id].rgba, exclude={block_id})))
    form.addRow("Replace with", combo)
    add_buttons(dialog, form)
    if dialog.exec() != QtWidgets.QDialog.DialogCode.Accepted:
        return None
    return combo.currentData()
