"""The session's selection and clipboard: the same operations as `voxedit.edit`, on the session's world,
recorded in its history, with the current selection and the clipboard as session state.

A mixin of `EditorSession`: it uses the session's world, history and events.
Where an operation takes a selection, None means the current one.
"""

from __future__ import annotations

from voxedit import edit
from voxedit.edit import Box, Clip, Edit, Selection
from voxedit.edit.fill import FILL_LIMIT


class SelectionActions:
    selection: Selection | None
    clipboard: Clip | None

    # ------------------------------------------------------------ selecting
    def select(self, selection: Selection | None) -> None:
        """Make `selection` the current one (None: nothing selected)."""
        if selection is not None and selection.count == 0:
            selection = None
        self.selection = selection
        self.events.selection_changed.emit(selection)

    def deselect(self) -> None:
        self.select(None)

    def select_connected(self, at, max_voxels: int = FILL_LIMIT) -> Selection:
        """Select the face-connected body of the block at `at`, as the paint bucket finds it."""
        selection = edit.select_connected(self.world, at, max_voxels)
        self.select(selection)
        return selection

    def select_block(self, box: Box, block) -> Selection:
        """Select the cells of `block` in `box`."""
        selection = edit.select_block(self.world, box, block)
        self.select(selection)
        return selection

    def nudge_selection(self, offset) -> None:
        """Move the selection (not what it holds) by `offset`; it stays where it is at the world's top or bottom."""
        if self.selection is not None:
            try:
                self.select(self.selection.moved(offset))
            except ValueError:
                pass

    def _current(self, selection: Selection | None) -> Selection:
        selection = selection or self.selection
        if selection is None:
            raise ValueError("nothing is selected")
        return selection

    # ------------------------------------------------------------ clipboard
    def copy(self, selection: Selection | None = None) -> Clip:
        """Copy the selection into the clipboard; returns the clip."""
        clip = edit.copy(self.world, self._current(selection))
        self.set_clipboard(clip)
        return clip

    def set_clipboard(self, clip: Clip | None) -> None:
        self.clipboard = clip
        self.events.clipboard_changed.emit(clip)

    def cut(self, selection: Selection | None = None) -> Edit:
        """Copy the selection, then empty it, as one undo step."""
        selection = self._current(selection)
        self.copy(selection)
        return self._record(edit.fill_selection(self.world, selection, "air"), "Cut")

    def delete(self, selection: Selection | None = None) -> Edit:
        """Empty the selected cells."""
        return self._record(edit.fill_selection(self.world, self._current(selection), "air"), "Delete")

    def paste(self, clip: Clip | None = None, at=None, mode: str = "replace", label: str = "Paste") -> Edit:
        """Paste `clip` (the clipboard by default) with its [0, 0, 0] at `at` (by default where it was copied
        from), as the history step `label`; the pasted box becomes the selection."""
        clip = clip or self.clipboard
        if clip is None:
            raise ValueError("the clipboard is empty")
        at = clip.origin if at is None else tuple(int(v) for v in at)
        before = {b.id for b in self.world.palette}
        result = edit.paste(self.world, clip, at, mode)  # adds the entries its colours need
        self.colours.record_adding([b.id for b in self.world.palette if b.id not in before], result, label)
        self.select(Selection(Box(at, tuple(a + s for a, s in zip(at, clip.shape)))))
        return result

    # -------------------------------------------------------------- editing
    def fill_selection(self, selection: Selection | None = None, block=None) -> Edit:
        """Every selected cell becomes `block` (the brush's block by default; "air" deletes)."""
        block = self.tools.brush.block if block is None else block
        return self._record(edit.fill_selection(self.world, self._current(selection), block), "Fill selection")

    def replace_in_selection(self, selection: Selection | None, old_block, new_block) -> Edit:
        """The selected cells of `old_block` become `new_block`."""
        changed = edit.replace_in_selection(self.world, self._current(selection), old_block, new_block)
        return self._record(changed, "Replace")

    def move(self, selection: Selection | None = None, offset=(0, 0, 0)) -> Edit:
        """Move the selected cells by `offset` as one undo step; the selection moves with them."""
        current = self._current(selection)
        moved = self._record(edit.move(self.world, current, offset), "Move")
        if selection is None or selection is self.selection:
            self.select(current.moved(offset))
        return moved

    def _record(self, change: Edit, text: str) -> Edit:
        self.history.push(change, text)
        return change
