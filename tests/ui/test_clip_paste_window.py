"""What the window does with what another program put on the system clipboard as a voxedit clip."""

import numpy as np
import pytest
from PySide6 import QtCore, QtWidgets

from voxedit.edit import MAX_CLIP_CELLS, Clip
from voxedit.edit.clipboard import CLIP_MIME

HOSTILE = {
    "infinity": b'voxedit-clip\n{"shape": [Infinity, 1, 1], "origin": [0, 0, 0]}\n',
    "a-gib": b'voxedit-clip\n{"shape": [1024, 256, 4096], "origin": [0, 0, 0]}\n' + bytes(32_000),
    "garbage": b"voxedit-clip\n\xff\xfe",
}


def put_on_clipboard(payload: bytes) -> None:
    data = QtCore.QMimeData()
    data.setData(CLIP_MIME, QtCore.QByteArray(payload))
    QtWidgets.QApplication.clipboard().setMimeData(data)


def ctrl(qtbot, window, key, shift: bool = False) -> None:
    modifiers = QtCore.Qt.KeyboardModifier.ControlModifier
    if shift:
        modifiers |= QtCore.Qt.KeyboardModifier.ShiftModifier
    qtbot.keyClick(window.viewport.canvas, key, modifiers)


@pytest.mark.parametrize("payload", HOSTILE.values(), ids=HOSTILE.keys())
def test_a_hostile_clip_is_refused_with_a_message_and_pastes_nothing(qtbot, floor_window, payload):
    """`Infinity` in the header raised OverflowError out of the paste slot."""
    session = floor_window.session
    session.set_clipboard(Clip(np.ones((1, 1, 1), np.uint8)))  # not pasted in its place either
    put_on_clipboard(payload)
    ctrl(qtbot, floor_window, QtCore.Qt.Key.Key_V)
    assert session.tools.name != "paste"
    assert floor_window.statusBar().currentMessage().startswith("Cannot paste the clip on the clipboard")
    ctrl(qtbot, floor_window, QtCore.Qt.Key.Key_V, shift=True)  # Paste in Place: the same
    assert session.history.index == 0


def test_a_clip_too_large_for_other_windows_stays_in_this_one(floor_window):
    actions, session = floor_window.clipboard, floor_window.session
    small = Clip(np.ones((1, 1, 1), np.uint8))
    session.set_clipboard(small)
    actions._publish(Clip(np.zeros((1, 256, MAX_CLIP_CELLS // 256 + 1), np.uint8)))
    data = QtWidgets.QApplication.clipboard().mimeData()
    assert not data.hasFormat(CLIP_MIME) and "too large for other windows" in data.text()
    assert "pastes in this window only" in floor_window.statusBar().currentMessage()
    assert actions.clip() is small
