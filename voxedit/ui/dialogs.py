"""Small pieces the window's dialogs and menus are made of."""

from __future__ import annotations

from contextlib import contextmanager

from PySide6 import QtCore, QtGui, QtWidgets

Buttons = QtWidgets.QDialogButtonBox.StandardButton


def add_buttons(dialog: QtWidgets.QDialog, layout, extra=Buttons.NoButton) -> QtWidgets.QDialogButtonBox:
    """OK and Cancel (and `extra`) at the bottom of `layout`, accepting and rejecting `dialog`."""
    buttons = QtWidgets.QDialogButtonBox(Buttons.Ok | Buttons.Cancel | extra)
    buttons.accepted.connect(dialog.accept)
    buttons.rejected.connect(dialog.reject)
    if isinstance(layout, QtWidgets.QFormLayout):
        layout.addRow(buttons)
    else:
        layout.addWidget(buttons)
    return buttons


def spin_row(values, minimum: int, maximum: int) -> tuple[QtWidgets.QHBoxLayout, list[QtWidgets.QSpinBox]]:
    """A row of number boxes (x, y, z) holding `values`, each within [minimum, maximum] (one bound per box
    when given as sequences)."""
    row, spins = QtWidgets.QHBoxLayout(), []
    for i, value in enumerate(values):
        spin = QtWidgets.QSpinBox()
        low = minimum[i] if isinstance(minimum, (list, tuple)) else minimum
        high = maximum[i] if isinstance(maximum, (list, tuple)) else maximum
        spin.setRange(low, high)
        spin.setValue(value)
        row.addWidget(spin)
        spins.append(spin)
    return row, spins


def make_action(parent, name: str, text: str, shortcut: str, slot) -> QtGui.QAction:
    """A QAction named `name` (menus, toolbars and tests find it by that) with its shortcut, calling
    `slot()` when triggered."""
    action = QtGui.QAction(text, parent)
    action.setObjectName(name)
    action.setShortcut(QtGui.QKeySequence(shortcut))
    action.triggered.connect(lambda *_: slot())
    return action


@contextmanager
def busy_cursor():
    """The wait cursor while a change that may take a moment (a search of a big world's file) runs."""
    QtWidgets.QApplication.setOverrideCursor(QtCore.Qt.CursorShape.WaitCursor)
    try:
        yield
    finally:
        QtWidgets.QApplication.restoreOverrideCursor()
