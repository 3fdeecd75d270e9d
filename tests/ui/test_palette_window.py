"""The palette dock and the eyedropper in the real window: add a colour, paint with it, edit it, pick it."""

import pytest
from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import block_id
from voxedit.ui import palette_panel
from voxedit.ui.palette_panel import ask_replacement

from .conftest import click_swatch
from .test_editing import centre, click

STONE, LAVA, DIRT = block_id("stone"), block_id("lava"), block_id("dirt")
CTRL = QtCore.Qt.KeyboardModifier.ControlModifier


@pytest.fixture
def window(floor_window):
    return floor_window


def panel(window) -> palette_panel.PalettePanel:
    return window.docks["palette"].widget()


def add_green(qtbot, window, monkeypatch) -> int:
    monkeypatch.setattr(QtWidgets.QColorDialog, "getColor", lambda *args: QtGui.QColor(10, 200, 30))
    qtbot.mouseClick(panel(window).add, QtCore.Qt.MouseButton.LeftButton)
    green = window.session.palette.id_of("#0ac81e")
    qtbot.waitUntil(lambda: panel(window).item_of(green) is not None)  # the swatches are rebuilt once, soon
    return green


def test_a_new_colour_gets_a_swatch_and_a_click_paints_with_it(qtbot, window, monkeypatch):
    green = add_green(qtbot, window, monkeypatch)
    assert panel(window).current_id() == green and panel(window).item_of(green).text() == "#0ac81e"
    click(qtbot, window)
    qtbot.waitUntil(lambda: window.session.world.get_voxel(8, 11, 8) == green, timeout=5_000)
    assert window.history.stack.count() == 2  # the colour, then the voxel
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Z, CTRL)
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Z, CTRL)
    assert window.session.world.get_voxel(8, 11, 8) == 0 and green not in window.session.palette
    qtbot.waitUntil(lambda: panel(window).item_of(green) is None)


def test_editing_a_colour_by_double_click_is_one_undo_step(qtbot, window, monkeypatch):
    green = add_green(qtbot, window, monkeypatch)

    def answer(dialog):
        dialog.set_colour((250, 120, 0, 255))
        dialog.name.setText("ember")
        dialog.emission.setValue(9)
        return QtWidgets.QDialog.DialogCode.Accepted

    monkeypatch.setattr(palette_panel.ColourDialog, "exec", answer)
    swatches = panel(window).list
    swatches.scrollToItem(panel(window).item_of(green))
    rect = swatches.visualItemRect(panel(window).item_of(green))
    # what a person's double-click sends: a click, then the double-click (QTest's alone has no press first)
    qtbot.mouseClick(swatches.viewport(), QtCore.Qt.MouseButton.LeftButton, pos=rect.center())
    qtbot.mouseDClick(swatches.viewport(), QtCore.Qt.MouseButton.LeftButton, pos=rect.center())
    block = window.session.palette[green]
    assert (block.name, block.color, block.emission) == ("ember", (250, 120, 0), 9)
    qtbot.waitUntil(lambda: panel(window).item_of(green).text() == "ember")
    assert window.history.stack.count() == 2
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_Z, CTRL)
    block = window.session.palette[green]
    assert (block.name, block.color, block.emission) == ("#0ac81e", (10, 200, 30), 0)


def test_alt_click_and_the_i_tool_take_the_block_under_the_cursor(qtbot, window):
    session = window.session
    session.world.set_voxel(8, 10, 8, "lava")
    qtbot.mouseClick(
        window.viewport.canvas, QtCore.Qt.MouseButton.LeftButton, QtCore.Qt.KeyboardModifier.AltModifier, centre(window)
    )
    qtbot.waitUntil(lambda: session.tools.brush.block == LAVA, timeout=5_000)
    assert panel(window).current_id() == LAVA and window.history.stack.count() == 0  # nothing placed
    assert "Picked lava" in window.statusBar().currentMessage()
    session.world.set_voxel(8, 10, 8, "dirt")
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_I)
    assert window.tool_actions["eyedropper"].isChecked()
    click(qtbot, window)
    qtbot.waitUntil(lambda: session.tools.brush.block == DIRT, timeout=5_000)
    assert session.tools.name == "brush" and window.tool_actions["brush"].isChecked()
    assert window.history.stack.count() == 0


def test_deleting_a_used_colour_asks_which_replaces_it(qtbot, window, monkeypatch):
    green = add_green(qtbot, window, monkeypatch)
    click(qtbot, window)
    qtbot.waitUntil(lambda: window.session.world.get_voxel(8, 11, 8) == green, timeout=5_000)
    asked = []
    monkeypatch.setattr(palette_panel, "ask_replacement", lambda parent, session, i: asked.append(i) or DIRT)
    qtbot.mouseClick(panel(window).delete, QtCore.Qt.MouseButton.LeftButton)
    assert asked == [green] and green not in window.session.palette
    qtbot.waitUntil(lambda: panel(window).item_of(green) is None)
    assert window.session.world.get_voxel(8, 11, 8) == DIRT and window.session.tools.brush.block == DIRT
    click_swatch(qtbot, window, STONE)
    assert not panel(window).delete.isEnabled()  # built-in blocks stay


def test_keys_choose_the_first_nine_swatches_as_shown(qtbot, window):
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_2)
    assert window.session.tools.brush.block == DIRT
    qtbot.mouseClick(panel(window).sort, QtCore.Qt.MouseButton.LeftButton)
    first = window.session.colours.swatch_ids()[0]
    assert first != STONE
    qtbot.waitUntil(lambda: panel(window).list.item(0).data(palette_panel.ID_ROLE) == first)
    qtbot.keyClick(window.viewport.canvas, QtCore.Qt.Key.Key_1)
    assert window.session.tools.brush.block == first
    texts = {a.text() for a in window.findChildren(QtGui.QAction)}
    assert f"Block 1: {window.session.palette[first].name}" in texts


def test_a_palette_file_imports_and_a_broken_one_says_why(qtbot, window, dialogs, tmp_path):
    (tmp_path / "two.gpl").write_text("GIMP Palette\n1 2 3 ink\n250 250 250 chalk\n")
    panel(window).import_palette(str(tmp_path / "two.gpl"))
    assert window.session.palette["ink"].color == (1, 2, 3)
    qtbot.waitUntil(lambda: panel(window).item_of(window.session.palette.id_of("chalk")) is not None)
    assert window.statusBar().currentMessage() == "two.gpl: 2 of 2 colours added"
    (tmp_path / "bad.gpl").write_text("GIMP Palette\n1 2\n")
    panel(window).import_palette(str(tmp_path / "bad.gpl"))
    assert dialogs[-1][:2] == ("warning", "Import Palette") and "line 2" in dialogs[-1][2]


def test_the_colour_dialog_turns_see_through_and_back(qtbot, window):
    dialog = palette_panel.ColourDialog(window.session.palette["stone"], True, window)
    qtbot.addWidget(dialog)
    assert not dialog.name.isEnabled()  # a built-in block keeps its name
    dialog.see_through.setChecked(True)
    assert dialog.changes() == {"color": (125, 125, 125, 128)}
    dialog.see_through.setChecked(False)
    dialog.emission.setValue(3)
    assert dialog.changes() == {"emission": 3}
    dialog.set_colour((1, 2, 3, 200))
    assert dialog.see_through.isChecked() and dialog.colour.text() == "#010203c8"


def test_a_glowing_colour_is_offered_by_the_lights_dock(qtbot, window, monkeypatch):
    green = add_green(qtbot, window, monkeypatch)
    window.session.colours.edit(green, emission=10)
    emitter = window.docks["light"].widget().emitter
    assert emitter.findData(green) >= 0 and "(light 10)" in emitter.itemText(emitter.findData(green))
    emitter.setCurrentIndex(emitter.findData(green))
    assert window.session.tools.light.block == green and window.session.tools.name == "light"


def test_an_unused_colour_goes_without_a_question_and_the_replacement_offered_is_the_nearest(
    qtbot, window, monkeypatch
):
    green = add_green(qtbot, window, monkeypatch)
    monkeypatch.setattr(palette_panel, "ask_replacement", lambda *args: pytest.fail("nothing to replace"))
    qtbot.mouseClick(panel(window).delete, QtCore.Qt.MouseButton.LeftButton)
    assert green not in window.session.palette and window.history.stack.count() == 2
    leaf = window.session.colours.add((60, 121, 41))  # beside the built-in leaves (58, 120, 40)
    monkeypatch.setattr(QtWidgets.QDialog, "exec", lambda dialog: QtWidgets.QDialog.DialogCode.Accepted)
    assert ask_replacement(window, window.session, leaf) == block_id("leaves")


def test_the_palette_exports_as_png_and_gpl(qtbot, window, monkeypatch, tmp_path):
    add_green(qtbot, window, monkeypatch)
    for name, chosen in (("mine", "MagicaVoxel palette (*.png)"), ("mine.gpl", "GIMP palette (*.gpl)")):
        monkeypatch.setattr(
            QtWidgets.QFileDialog, "getSaveFileName", lambda *a, n=name, c=chosen: (str(tmp_path / n), c)
        )
        panel(window).export_dialog()
    assert (tmp_path / "mine.png").is_file() and "#0ac81e" in (tmp_path / "mine.gpl").read_text()
    assert window.statusBar().currentMessage() == f"Palette written to {tmp_path / 'mine.gpl'}"


def test_every_swatch_name_gets_the_room_it_needs(qtbot, window, monkeypatch):
    """Names were cut to the first swatch's width ("glowst…", "#0a…") until the swatches were rebuilt."""
    add_green(qtbot, window, monkeypatch)
    swatches = panel(window).list
    for row in range(swatches.count()):
        item = swatches.item(row)
        needed = swatches.sizeHintForIndex(swatches.indexFromItem(item)).width()
        assert swatches.visualItemRect(item).width() >= needed, item.text()
