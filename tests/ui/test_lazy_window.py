"""A world file opened in the window is read lazily: the window draws the stored chunks around the camera,
and only those, and follows the camera as it moves."""

import numpy as np
from PySide6 import QtWidgets

from voxedit.blocks import block_id
from voxedit.camera import Camera
from voxedit.storage import WorldDocument, save_world
from voxedit.world import World

STONE = block_id("stone")


def near(centre, distance) -> set:
    cx, cz = centre
    ring = range(-distance, distance + 1)
    return {(cx + dx, 0, cz + dz) for dx in ring for dz in ring if dx * dx + dz * dz <= distance * distance}


def test_the_window_draws_the_stored_chunks_around_the_camera_and_follows_it(make_window, qtbot, tmp_path):
    world = World()
    for cx in range(24):
        for cz in range(6):
            world.grid.load((cx, 0, cz), STONE, 0)  # a floor of uniform stone chunks
    camera = {"x": 3 * 32 + 16.0, "y": 60.0, "z": 2 * 32 + 16.0, "yaw": 90.0, "pitch": -40.0}
    path = tmp_path / "floor.voxw"
    save_world(world, path, document=WorldDocument(metadata={"camera": camera}))
    window = make_window(World(), Camera())
    window.session.view.render_distance = 3
    assert window.files.open(str(path))
    entries = window.viewport.presenter.renderer.store.entries
    expected = {k for k in near((3, 2), 3) if 0 <= k[0] < 24 and 0 <= k[2] < 6}
    qtbot.waitUntil(lambda: set(entries) == expected, timeout=10_000)
    assert window.session.world.memory_stats()["chunks"] < 24 * 6 / 2
    session = window.session
    session.view.camera = Camera(x=18 * 32 + 16.0, y=60.0, z=2 * 32 + 16.0, yaw=90.0, pitch=-40.0)
    moved = {k for k in near((18, 2), 3) if 0 <= k[0] < 24 and 0 <= k[2] < 6}
    qtbot.waitUntil(lambda: set(entries) == moved, timeout=10_000)
    np.testing.assert_array_equal(session.world.get_region((0, 0, 0), (4, 32, 4)), STONE)


def test_a_damaged_chunk_found_while_drawing_stays_marked_in_the_status_bar(make_window, qtbot, tmp_path):
    import sqlite3

    world = World()
    rng = np.random.default_rng(3)
    for cx in range(3):
        world.set_region((cx * 32, 0, 0), rng.choice([0, STONE], size=(32, 8, 32)).astype(np.uint8))
    path = tmp_path / "flipped.voxw"
    camera = {"x": 48.0, "y": 40.0, "z": 16.0, "yaw": 0.0, "pitch": -60.0}
    save_world(world, path, document=WorldDocument(metadata={"camera": camera}))
    connection = sqlite3.connect(path)
    connection.execute("UPDATE chunks SET blocks = x'00ff' || blocks WHERE cx = 1 AND cy = 0 AND cz = 0")
    connection.commit()
    connection.close()
    window = make_window(World(), Camera())
    assert window.files.open(str(path))
    label = window.findChild(QtWidgets.QLabel, "damaged_chunks")
    qtbot.waitUntil(label.isVisible, timeout=10_000)  # found when the chunk is first read, to be drawn
    assert label.text() == "⚠ 1 damaged chunk" and "(1, 0, 0)" in label.toolTip()
    window.session.replace_world(World())  # another world: nothing damaged there
    assert not label.isVisible()
