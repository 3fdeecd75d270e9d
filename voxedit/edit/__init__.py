"""Editing: brushes (shape x mode), the paint bucket, picking, and the one commit path with undoable records.

This layer imports neither Qt nor wgpu; the window wraps `Edit`s in
QUndoCommands.
"""

from voxedit.edit.brush import MAX_RADIUS, MODES, SHAPES, Brush
from voxedit.edit.edits import Edit, EditGroup, commit
from voxedit.edit.fill import Fill, FillResult
from voxedit.edit.picking import Hit, pick

__all__ = ["MAX_RADIUS", "MODES", "SHAPES", "Brush", "Edit", "EditGroup", "Fill", "FillResult", "Hit", "commit", "pick"]
