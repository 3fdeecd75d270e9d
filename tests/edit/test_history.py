"""The undo history: steps undo and redo exactly, strokes are one step, aborted ones leave nothing, and the
memory budget drops the oldest steps."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.edit import Brush, Fill, History
from voxedit.world import World

STONE = block_id("stone")
BOX = ((-20, 0, -20), (40, 60, 40))


def snapshot(world):
    return world.get_region(*BOX), world.get_light_region(*BOX)


def assert_same(a, b):
    np.testing.assert_array_equal(a[0], b[0])
    for x, y in zip(a[1], b[1]):
        np.testing.assert_array_equal(x, y)


def floor_world() -> World:
    world = World()
    world.set_region((0, 10, 0), np.full((16, 1, 16), STONE, np.uint8))
    return world


def test_undo_and_redo_restore_voxels_and_light_exactly():
    world = floor_world()
    history = History(world)
    states = [snapshot(world)]
    for tool, at in ((Brush("sphere", 3, "add", "stone"), (5, 12, 5)), (Brush("cube", 0, "add", "torch"), (8, 11, 8))):
        history.push(tool.apply(world, at), tool.label)
        states.append(snapshot(world))
    history.push(Fill("dirt").apply(world, (1, 10, 1)).edit, "Fill")
    states.append(snapshot(world))
    for state in reversed(states[:-1]):
        assert history.undo()
        assert_same(snapshot(world), state)
    assert not history.undo() and history.index == 0
    for state in states[1:]:
        assert history.redo()
        assert_same(snapshot(world), state)
    assert not history.redo()


def test_a_stroke_is_one_step_and_an_aborted_one_leaves_nothing():
    world = floor_world()
    history = History(world)
    before = snapshot(world)
    brush = Brush("sphere", 1, "add", "stone")
    with history.stroke("Add sphere r1"):
        for x in range(2, 12, 2):
            history.add(brush.apply(world, (x, 11, 5)))
    assert len(history.steps) == 1 and history.steps[0].text == "Add sphere r1"
    history.undo()
    assert_same(snapshot(world), before)
    history.redo()
    history.begin_stroke("Remove")
    history.add(Brush("sphere", 2, "remove").apply(world, (6, 11, 5)))
    history.abort_stroke()
    assert len(history.steps) == 1 and history.index == 1
    with pytest.raises(RuntimeError):
        with history.stroke("Broken"):
            history.add(brush.apply(world, (12, 11, 12)))
            raise RuntimeError("the tool broke mid-stroke")
    assert len(history.steps) == 1 and world.get_voxel(12, 11, 12) == 0


def test_a_new_step_after_undo_forgets_the_undone_ones():
    world = floor_world()
    history = History(world)
    history.push(Brush("cube", 0, "add", "stone").apply(world, (1, 11, 1)), "a")
    history.push(Brush("cube", 0, "add", "stone").apply(world, (2, 11, 1)), "b")
    history.undo()
    history.push(Brush("cube", 0, "add", "stone").apply(world, (3, 11, 1)), "c")
    assert [s.text for s in history.steps] == ["a", "c"] and history.index == len(history.steps)


def test_past_the_budget_the_oldest_steps_are_dropped_and_counted():
    world = floor_world()
    history = History(world)
    edits = [Brush("cube", 2, "add", "stone").apply(world, (x * 6, 14, 4)) for x in range(5)]
    history.budget = 2 * edits[0].nbytes + 1
    heard = []
    history.changed.connect(lambda: heard.append(history.dropped))
    for i, edit in enumerate(edits):
        history.push(edit, f"step {i}")
    assert [s.text for s in history.steps] == ["step 3", "step 4"] and history.dropped == 3
    assert history.nbytes <= history.budget and heard[-1] == 3
    history.set_budget(1)  # even a budget below one step keeps the newest step
    assert [s.text for s in history.steps] == ["step 4"] and history.dropped == 4
    assert history.undo() and world.get_voxel(24, 14, 4) == 0 and world.get_voxel(18, 14, 4) == STONE


def test_clear_starts_over_on_another_world():
    world = floor_world()
    history = History(world)
    history.push(Brush("cube", 0, "add", "stone").apply(world, (1, 11, 1)), "a")
    other = World()
    history.clear(other)
    assert history.steps == () and history.world is other and not history.undo()


def test_an_edit_undoes_and_redoes_only_the_cells_around_its_changes():
    """A wide box with one changed cell far from its other chunks: undo and redo write near that cell only."""
    from voxedit.edit.edits import commit

    world = floor_world()
    old = world.get_region((0, 10, 0), (64, 11, 64))
    new = old.copy()
    new[1, 0, 1] = 0
    edit = commit(world, (0, 10, 0), old, new)
    assert (edit.lo, edit.shape, edit.changed) == ((1, 10, 1), (1, 1, 1), 1)
    for step in (edit.undo, edit.redo):
        touched = step(world)
        assert (0, 0, 0) in touched and all(cx <= 0 and cz <= 0 for cx, _, cz in touched)  # none at x, z >= 32
    assert world.get_voxel(1, 10, 1) == 0
