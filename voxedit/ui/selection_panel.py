"""The Selection dock: how the selection tool selects, and the selection's corners as editable numbers."""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from voxedit.edit import Box, Selection
from voxedit.session import EditorSession
from voxedit.session.settings import SELECTION_MODES, SELECTION_SHAPES
from voxedit.ui.dialogs import spin_row
from voxedit.ui.panels import quiet
from voxedit.world import WORLD_HEIGHT


class SelectionPanel(QtWidgets.QWidget):
    """New, add or subtract; box or wand; lo and hi of the selection (editing them reshapes it)."""

    def __init__(self, session: EditorSession, actions: dict):
        super().__init__()
        self.session = session
        form = QtWidgets.QFormLayout(self)
        tools = session.tools
        self.modes = self._choices(
            form, "Drawing", SELECTION_MODES, tools.selection_mode, lambda mode: setattr(tools, "selection_mode", mode)
        )
        self.shapes = self._choices(form, "Selects", SELECTION_SHAPES, tools.selection_shape, self._on_shape_chosen)
        tools.events.selection_mode.connect(lambda mode: self.modes[mode].setChecked(True))  # a script set it
        tools.events.selection_shape.connect(lambda shape: self.shapes[shape].setChecked(True))
        self.corners = []
        for title in ("From (x, y, z)", "To (x, y, z), exclusive"):
            row, spins = spin_row((0, 0, 0), [-1_000_000, 0, -1_000_000], [1_000_000, WORLD_HEIGHT, 1_000_000])
            for spin in spins:
                spin.editingFinished.connect(self._on_corner_edited)
            form.addRow(title, row)
            self.corners += spins
        self.size = QtWidgets.QLabel()
        form.addRow("Size", self.size)
        buttons = QtWidgets.QGridLayout()
        for i, name in enumerate(("select", "deselect", "fill_selection", "replace", "delete", "copy")):
            button = QtWidgets.QToolButton()
            button.setDefaultAction(actions[name])
            button.setToolButtonStyle(QtCore.Qt.ToolButtonStyle.ToolButtonTextOnly)
            button.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding, QtWidgets.QSizePolicy.Policy.Fixed)
            buttons.addWidget(button, i // 2, i % 2)
        form.addRow(buttons)
        session.events.selection_changed.connect(self._on_selection_changed)
        self._on_selection_changed(session.selection)

    def _choices(self, form, title: str, names, current: str, choose) -> dict[str, QtWidgets.QRadioButton]:
        row = QtWidgets.QHBoxLayout()
        group = QtWidgets.QButtonGroup(self)
        buttons = {}
        for name in names:
            button = QtWidgets.QRadioButton(name)
            button.setChecked(name == current)
            button.toggled.connect(lambda on, n=name: on and choose(n))
            group.addButton(button)
            row.addWidget(button)
            buttons[name] = button
        form.addRow(title, row)
        return buttons

    def _on_shape_chosen(self, shape: str) -> None:
        self.session.tools.selection_shape = shape
        self.session.tools.name = "select"

    def _on_corner_edited(self) -> None:
        values = [spin.value() for spin in self.corners]
        lo, hi = values[:3], values[3:]
        try:
            box = Box(tuple(min(a, b) for a, b in zip(lo, hi)), tuple(max(a, b) for a, b in zip(lo, hi)))
        except ValueError:
            return
        self.session.select(Selection(box))

    def _on_selection_changed(self, selection) -> None:
        with quiet(*self.corners):
            box = None if selection is None else selection.box
            for spin, value in zip(self.corners, (*box.lo, *box.hi) if box else (0,) * 6):
                spin.setValue(value)
        if selection is None:
            self.size.setText("nothing selected")
        else:
            sx, sy, sz = selection.box.shape
            self.size.setText(f"{sx} × {sy} × {sz}, {selection.count:,} cells")
