"""The session's selection, paste preview and canvas drawn in the 3-D view: ghost meshes and lines.

The selection's cells are shown as a tinted ghost of their own blocks, over
the world's surfaces, and its box as an outline; the paste preview as a
ghost of the clip where a click would put it, with its box; the brush
preview's extent as an outline in its tint (the shader tints the surfaces
inside it, but over empty ground there is none); an empty world's canvas as
a ground grid and an outline of its size.
"""

from __future__ import annotations

import numpy as np

from voxedit.edit import Clip, copy
from voxedit.edit.clipboard import preview_voxels
from voxedit.meshing import mesh_pieces
from voxedit.render.overlays import box_edges, colored, grid_lines
from voxedit.session import EditorSession
from voxedit.world.chunk import chunk_keys_in

SELECTION_TINT = (0.35, 0.7, 1.0, 0.45)
SELECTION_LINES = (0.55, 0.85, 1.0, 1.0)
PASTE_TINT = (1.0, 0.9, 0.4, 0.6)
PASTE_LINES = (1.0, 0.85, 0.3, 1.0)
GRID_LINES = (0.85, 0.85, 0.85, 0.5)
CANVAS_LINES = (0.6, 0.6, 0.6, 0.8)
#: a selection of more cells than this shows only its outline (meshing its ghost would stall the window)
MAX_GHOST_CELLS = 1 << 21


class SceneOverlays:
    """Follows the session's events and keeps the renderer's ghosts and lines up to date."""

    def __init__(self, session: EditorSession, renderer):
        self.session = session
        self.renderer = renderer
        self._ghost_keys: dict[str, list] = {"selection": [], "paste": []}
        self._paste_meshes: tuple[Clip | None, list] = (None, [])
        self._paste_box = None
        self._canvas_parts: tuple = (None, [])  # (canvas, its lines)
        events = session.events
        events.selection_changed.connect(self._on_selection_changed)
        events.paste_preview_changed.connect(self._on_paste_preview_changed)
        events.canvas_changed.connect(lambda _canvas: self._show_lines())
        self._preview = None
        session.view.events.render.connect(self._on_render_changed)
        self._world = session.world
        self._world.events.changed.connect(self._on_world_changed)
        events.world_replaced.connect(self._on_world_replaced)

    def _on_world_replaced(self, world) -> None:
        self._world.events.changed.disconnect(self._on_world_changed)
        self._world = world
        world.events.changed.connect(self._on_world_changed)
        self._ghost_keys = {"selection": [], "paste": []}  # the renderer dropped every mesh
        self._show_lines()

    def _on_render_changed(self, settings) -> None:
        if settings.preview != self._preview:
            self._preview = settings.preview
            self._show_lines()

    def _on_world_changed(self, change) -> None:
        selection = self.session.selection
        if selection is None or change.generated or not change.edited:
            return
        if not change.edited.isdisjoint(chunk_keys_in(selection.box.lo, selection.box.hi)):
            self._on_selection_changed(selection)  # its cells may have changed: show them as they are now

    def _on_selection_changed(self, selection) -> None:
        pieces = []
        if selection is not None and selection.box.volume <= MAX_GHOST_CELLS:
            world = self.session.world
            pieces = mesh_pieces(copy(world, selection).voxels, world.palette.tables)
        self._show_ghost("selection", selection.box.lo if selection else None, pieces, SELECTION_TINT)
        self._show_lines()

    def _on_paste_preview_changed(self, clip, at) -> None:
        if clip is None or at is None:
            self._paste_box = None
            self._show_ghost("paste", None, [], PASTE_TINT)
        else:
            if clip is not self._paste_meshes[0]:
                palette = self.session.world.palette
                self._paste_meshes = (clip, mesh_pieces(preview_voxels(clip, palette), palette.tables))
            self._paste_box = (at, tuple(a + s for a, s in zip(at, clip.shape)))
            self._show_ghost("paste", at, self._paste_meshes[1], PASTE_TINT)
        self._show_lines()

    def _show_ghost(self, name: str, at, pieces, tint) -> None:
        self.renderer.remove(self._ghost_keys[name])
        keys = []
        for offset, mesh in pieces:
            key = ("ghost", name, *offset)
            self.renderer.upload(key, mesh, tuple(a + o for a, o in zip(at, offset)), 1, tint)
            keys.append(key)
        self._ghost_keys[name] = keys

    def _canvas_lines(self, canvas) -> list:
        """The canvas's ground grid and outline, kept while the canvas stays: the other lines change as the
        brush preview moves, and a large canvas's grid is thousands of segments."""
        if self._canvas_parts[0] is not canvas:
            (x0, y, z0), (x1, _, z1) = canvas.lo, canvas.hi
            grid = colored(grid_lines((x0, z0), (x1, z1), y + 0.002), GRID_LINES)
            self._canvas_parts = (canvas, [grid, colored(box_edges(canvas.lo, canvas.hi, inset=0.0), CANVAS_LINES)])
        return self._canvas_parts[1]

    def _show_lines(self) -> None:
        parts = []
        selection, canvas = self.session.selection, self.session.canvas
        if selection is not None:
            parts.append(colored(box_edges(selection.box.lo, selection.box.hi), SELECTION_LINES))
        if self._paste_box is not None:
            parts.append(colored(box_edges(*self._paste_box), PASTE_LINES))
        if self._preview is not None:
            *centre, radius, _shape, tint = self._preview
            lo, hi = (c - radius for c in centre), (c + radius + 1 for c in centre)
            parts.append(colored(box_edges(tuple(lo), tuple(hi)), (*tint, 0.9)))
        if canvas is not None:
            parts += self._canvas_lines(canvas)
        segments = np.concatenate([p[0] for p in parts]) if parts else np.zeros((0, 2, 3))
        colors = np.concatenate([p[1] for p in parts]) if parts else np.zeros((0, 4))
        self.renderer.set_lines(segments, colors)
