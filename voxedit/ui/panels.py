"""The editing docks: brush settings, the block palette and light placement."""

from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets

from voxedit.blocks import all_blocks
from voxedit.edit import MAX_RADIUS, MODES, SHAPES
from voxedit.ui.edit_controller import EditController


def _dock(title: str, name: str, body: QtWidgets.QWidget, parent) -> QtWidgets.QDockWidget:
    dock = QtWidgets.QDockWidget(title, parent)
    dock.setObjectName(name)
    dock.setWidget(body)
    return dock


class BrushPanel(QtWidgets.QWidget):
    """Shape, mode, radius (slider and number) and mirror planes of the brush."""

    def __init__(self, controller: EditController):
        super().__init__()
        self.controller = controller
        form = QtWidgets.QFormLayout(self)
        self.shape = QtWidgets.QComboBox()
        self.shape.addItems(SHAPES)
        self.shape.setToolTip("Brush shape")
        self.mode = QtWidgets.QComboBox()
        self.mode.addItems(MODES)
        self.mode.setToolTip("add fills air, remove carves, paint recolours visible solid cells")
        self.radius_slider = QtWidgets.QSlider(QtCore.Qt.Orientation.Horizontal)
        self.radius = QtWidgets.QSpinBox()
        for widget in (self.radius_slider, self.radius):
            widget.setRange(0, MAX_RADIUS)
            widget.setValue(controller.brush.radius)
            widget.setToolTip("Brush radius in voxels ([ and ] change it)")
        self.radius_slider.valueChanged.connect(self.radius.setValue)
        self.radius.valueChanged.connect(self.radius_slider.setValue)
        radius_row = QtWidgets.QHBoxLayout()
        radius_row.addWidget(self.radius_slider)
        radius_row.addWidget(self.radius)
        form.addRow("Shape", self.shape)
        form.addRow("Mode", self.mode)
        form.addRow("Radius", radius_row)
        self.mirror_x, self.mirror_x_at = self._mirror_row(form, "Mirror X at x =")
        self.mirror_z, self.mirror_z_at = self._mirror_row(form, "Mirror Z at z =")
        self.shape.currentTextChanged.connect(self._on_settings_changed)
        self.mode.currentTextChanged.connect(self._on_settings_changed)
        self.radius.valueChanged.connect(self._on_settings_changed)
        for widget in (self.mirror_x, self.mirror_z):
            widget.toggled.connect(self._on_settings_changed)
        for widget in (self.mirror_x_at, self.mirror_z_at):
            widget.valueChanged.connect(self._on_settings_changed)

    def _mirror_row(self, form, title):
        check = QtWidgets.QCheckBox()
        check.setToolTip("Every dab is repeated mirrored across this plane")
        at = QtWidgets.QSpinBox()
        at.setRange(-100_000, 100_000)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(check)
        row.addWidget(at)
        form.addRow(title, row)
        return check, at

    def _on_settings_changed(self, *_) -> None:
        brush = self.controller.brush
        brush.shape = self.shape.currentText()
        brush.mode = self.mode.currentText()
        brush.radius = self.radius.value()
        brush.mirror_x = self.mirror_x_at.value() if self.mirror_x.isChecked() else None
        brush.mirror_z = self.mirror_z_at.value() if self.mirror_z.isChecked() else None
        self.controller.set_tool("brush")


def swatch(rgb) -> QtGui.QIcon:
    pixmap = QtGui.QPixmap(22, 22)
    pixmap.fill(QtGui.QColor(*rgb))
    return QtGui.QIcon(pixmap)


class PalettePanel(QtWidgets.QWidget):
    """Every block as a colour swatch; the chosen one stays pressed; keys 1-9 pick the first nine."""

    def __init__(self, controller: EditController):
        super().__init__()
        self.controller = controller
        grid = QtWidgets.QGridLayout(self)
        self.group = QtWidgets.QButtonGroup(self)
        self.buttons: dict[int, QtWidgets.QToolButton] = {}
        for i, block in enumerate(b for b in all_blocks() if b.id != 0):
            button = QtWidgets.QToolButton()
            button.setIcon(swatch(block.color))
            button.setCheckable(True)
            button.setText(block.name)
            button.setToolButtonStyle(QtCore.Qt.ToolButtonStyle.ToolButtonTextUnderIcon)
            key = f" ({i + 1})" if i < 9 else ""
            button.setToolTip(f"{block.name}{key}")
            button.setObjectName(f"block_{block.name}")
            self.group.addButton(button, block.id)
            grid.addWidget(button, i // 4, i % 4)
            self.buttons[block.id] = button
        self.group.idClicked.connect(controller.set_block)
        controller.block_changed.connect(self._on_block_changed)
        self._on_block_changed(controller.brush.block)

    def number_shortcuts(self, parent: QtWidgets.QWidget) -> list[QtGui.QAction]:
        """Actions for keys 1-9 choosing the first nine blocks."""
        actions = []
        for i, block_id in enumerate(list(self.buttons)[:9]):
            action = QtGui.QAction(f"Block {i + 1}: {self.buttons[block_id].text()}", parent)
            action.setShortcut(QtGui.QKeySequence(str(i + 1)))
            action.triggered.connect(lambda _=False, b=block_id: self.controller.set_block(b))
            parent.addAction(action)
            actions.append(action)
        return actions

    def _on_block_changed(self, block: int) -> None:
        if block in self.buttons:
            self.buttons[block].setChecked(True)


class LightPanel(QtWidgets.QWidget):
    """Choose an emitter and whether clicks place or remove lights; picking one selects the light tool."""

    def __init__(self, controller: EditController):
        super().__init__()
        self.controller = controller
        layout = QtWidgets.QVBoxLayout(self)
        self.emitter = QtWidgets.QComboBox()
        for block in all_blocks():
            if block.emission:
                self.emitter.addItem(swatch(block.color), f"{block.name} (light {block.emission})", block.id)
        self.emitter.setToolTip("The light-emitting block to place")
        self.place = QtWidgets.QRadioButton("Place")
        self.remove = QtWidgets.QRadioButton("Remove")
        self.place.setChecked(True)
        self.use = QtWidgets.QPushButton("Use light tool (T)")
        self.use.setToolTip("Left click places or removes a light; the light spreads and recedes at once")
        for widget in (self.emitter, self.place, self.remove, self.use):
            layout.addWidget(widget)
        layout.addStretch()
        self.emitter.currentIndexChanged.connect(self._on_changed)
        self.place.toggled.connect(self._on_changed)
        self.use.clicked.connect(self._on_changed)

    def _on_changed(self, *_) -> None:
        self.controller.light_block = self.emitter.currentData()
        self.controller.light_mode = "place" if self.place.isChecked() else "remove"
        self.controller.set_tool("light")


def editing_docks(controller: EditController, parent) -> dict[str, QtWidgets.QDockWidget]:
    """The brush, palette, light and history docks of the main window."""
    history = QtWidgets.QUndoView(controller.undo_stack)
    history.setEmptyLabel("<opened>")
    return {
        "brush": _dock("Brush", "brush", BrushPanel(controller), parent),
        "palette": _dock("Blocks", "palette", PalettePanel(controller), parent),
        "light": _dock("Lights", "light", LightPanel(controller), parent),
        "history": _dock("History", "history", history, parent),
    }
