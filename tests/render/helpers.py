"""Projecting world points to pixels, to look at what a rendered image shows there."""

import numpy as np

from voxedit.camera import Camera


def pixel_of(camera: Camera, size, point) -> tuple[int, int]:
    """(row, column) of a world point in an image of `size` (width, height)."""
    width, height = size
    camera.aspect = width / height
    clip = camera.view_projection() @ np.array([*point, 1.0])
    ndc = clip[:3] / clip[3]
    return int((1 - ndc[1]) / 2 * height), int((ndc[0] + 1) / 2 * width)


def brightness(image, row, col, radius=2) -> float:
    patch = image[row - radius : row + radius + 1, col - radius : col + radius + 1, :3].astype(float)
    return float(patch.mean())


def showing(world):
    """An off-screen renderer that shows `world`, fed by a session that meshes every change at once."""
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession

    offscreen = OffscreenRenderer()
    offscreen.session = EditorSession(world)
    offscreen.session.feed.attach(offscreen.renderer)
    return offscreen
