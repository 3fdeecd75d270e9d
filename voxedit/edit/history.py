"""The undo history: steps of applied edits, undone and redone through the one edit path.

The history is the truth; the window's Edit menu and History dock are views
of it. A drag stroke is one step: its dabs are applied as they come and
collected, and an aborted stroke is undone at once and leaves nothing
behind. Steps are kept within a memory budget: past it the oldest steps are
dropped (the newest one is always kept), and `dropped` counts them.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from psygnal import Signal

from voxedit.edit.edits import EditGroup, Undoable
from voxedit.world import World

DEFAULT_BUDGET = 512 * 2**20


@dataclass(frozen=True)
class Step:
    text: str
    edit: Undoable


class History:
    """Undo and redo for one world; `changed` is emitted after every change of the steps or the position."""

    changed = Signal()

    def __init__(self, world: World, budget: int = DEFAULT_BUDGET):
        self.world = world
        self.budget = budget
        #: steps dropped so far to stay within the budget
        self.dropped = 0
        self._steps: list[Step] = []
        self._index = 0  # steps[:index] are done, the rest undone (redoable)
        self._stroke: EditGroup | None = None
        self._stroke_text = ""

    # ------------------------------------------------------------ reading
    @property
    def steps(self) -> tuple[Step, ...]:
        return tuple(self._steps)

    @property
    def index(self) -> int:
        """How many steps are done: the next undo takes back step index - 1."""
        return self._index

    @property
    def nbytes(self) -> int:
        return sum(step.edit.nbytes for step in self._steps)

    # ---------------------------------------------------------- recording
    def push(self, edit: Undoable, text: str) -> None:
        """Record an edit that has been applied already as one step; the steps that were undone are gone."""
        if not edit.changed:
            return
        del self._steps[self._index :]
        self._steps.append(Step(text, edit))
        self._index = len(self._steps)
        self._keep_budget()
        self.changed.emit()

    def begin_stroke(self, text: str) -> None:
        """Collect the edits that follow into one step (`add`), until `end_stroke` or `abort_stroke`."""
        self.end_stroke()
        self._stroke, self._stroke_text = EditGroup(), text

    def add(self, edit: Undoable) -> None:
        """Add an applied edit to the open stroke (or record it as a step of its own when none is open)."""
        if self._stroke is None:
            self.push(edit, "Edit")
        elif isinstance(edit, EditGroup):
            for part in edit.edits:
                self._stroke.add(part)
        else:
            self._stroke.add(edit)

    def end_stroke(self) -> None:
        stroke, self._stroke = self._stroke, None
        if stroke is not None:
            self.push(stroke, self._stroke_text)

    def abort_stroke(self) -> None:
        """Undo what the open stroke applied and forget it."""
        stroke, self._stroke = self._stroke, None
        if stroke is not None:
            stroke.undo(self.world)

    @property
    def in_stroke(self) -> bool:
        return self._stroke is not None

    @contextmanager
    def stroke(self, text: str) -> Iterator[None]:
        """`with history.stroke("Paint"): ...` groups the edits added inside into one step; an exception
        aborts the stroke."""
        self.begin_stroke(text)
        try:
            yield
        except BaseException:
            self.abort_stroke()
            raise
        self.end_stroke()

    # ------------------------------------------------------- undo / redo
    def undo(self) -> bool:
        """Take back the last step (an open stroke first); False when there is nothing to undo."""
        if self._stroke is not None:
            self.abort_stroke()
            return True
        if self._index == 0:
            return False
        self._index -= 1
        self._steps[self._index].edit.undo(self.world)
        self.changed.emit()
        return True

    def redo(self) -> bool:
        if self._index == len(self._steps):
            return False
        self._steps[self._index].edit.redo(self.world)
        self._index += 1
        self.changed.emit()
        return True

    def clear(self, world: World | None = None) -> None:
        """Forget every step (a new world: pass it)."""
        self._stroke = None
        self._steps.clear()
        self._index = 0
        self.dropped = 0
        if world is not None:
            self.world = world
        self.changed.emit()

    def set_budget(self, budget: int) -> None:
        self.budget = budget
        if self._keep_budget():
            self.changed.emit()

    def _keep_budget(self) -> bool:
        """Drop the oldest steps while over the budget, keeping the newest; returns whether any went."""
        total = self.nbytes
        dropped = 0
        while total > self.budget and len(self._steps) > 1 and self._index > 0:
            total -= self._steps.pop(0).edit.nbytes
            self._index -= 1
            dropped += 1
        self.dropped += dropped
        return dropped > 0
