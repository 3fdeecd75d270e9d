"""Editing: brushes (shape x mode), the paint bucket, picking, selections and the clipboard, palette edits,
the one commit path with undoable records, and the undo history.

This layer imports neither Qt nor wgpu; the window's Edit menu and History
dock are views of a `History`. Every operation that changes the world
returns an `Edit` (or an `EditGroup`) that undoes and redoes exactly, light
included.
"""

from voxedit.edit.brush import MAX_RADIUS, MODES, SHAPES, Brush
from voxedit.edit.clipboard import MAX_CLIP_CELLS, PASTE_MODES, Clip, ClipFormatError, copy, move, paste
from voxedit.edit.edits import Edit, EditGroup, commit
from voxedit.edit.fill import Fill, FillResult
from voxedit.edit.history import History
from voxedit.edit.palette_edit import PaletteEdit, add_colour, added_entries, remove_colour, update_colour
from voxedit.edit.picking import Hit, pick
from voxedit.edit.selection import Box, Selection, fill_selection, replace_in_selection, select_block, select_connected

__all__ = [
    "MAX_CLIP_CELLS",
    "MAX_RADIUS",
    "MODES",
    "PASTE_MODES",
    "SHAPES",
    "Box",
    "Brush",
    "Clip",
    "ClipFormatError",
    "Edit",
    "EditGroup",
    "Fill",
    "FillResult",
    "Hit",
    "History",
    "PaletteEdit",
    "Selection",
    "add_colour",
    "added_entries",
    "commit",
    "copy",
    "fill_selection",
    "move",
    "paste",
    "pick",
    "remove_colour",
    "replace_in_selection",
    "select_block",
    "select_connected",
    "update_colour",
]
