"""Recovery after a crash, the way a person lives it: edit, crash (a child process that exits hard after
its autosave), start again, recover, save, close, open the file again and find what the crashed editor had.

And which recovery is offered: only unsaved work of another session on the file as it is now, so that no
start ever offers a state that never existed (an old autosave over a newer save)."""

import numpy as np
import pytest

from voxedit.blocks import block_id
from voxedit.edit import Brush
from voxedit.session import EditorSession
from voxedit.session.recovery import read_record
from voxedit.storage import open_world, read_file_ids, save_world
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

from .crash import assert_world_has, crash_after_autosave, run_editor

STONE = block_id("stone")


def plain_world_file(path) -> None:
    """A plain world of stone: a floor, and a full chunk at (1, 0, 1) that the crashed editor clears."""
    world = World()
    world.set_region((0, 0, 0), np.full((96, 12, 96), STONE, np.uint8))
    world.set_region((32, 0, 32), np.full((32, 32, 32), STONE, np.uint8))
    save_world(world, path)


def recover_save_and_close(session: EditorSession, path=None) -> None:
    """What a person does after the restart: take the offered recovery, save, close the editor."""
    assert session.files.recovery_path().exists()
    session.files.recover()
    assert session.modified
    session.save(path)
    session.files.discard_recovery()  # the window does so on closing, once nothing is unsaved
    session.close()


def test_a_generated_world_is_recovered_saved_and_reopened_as_the_crashed_editor_had_it(tmp_path):
    path = tmp_path / "w.voxw"
    save_world(World(generator=TerrainGenerator(seed=1)), path)  # the editor's default world, saved once
    crashed = crash_after_autosave("generated", tmp_path, path)
    restarted = EditorSession.open(path, data_dir=tmp_path)
    recover_save_and_close(restarted)
    assert not restarted.files.recovery_path().exists()
    assert_world_has(open_world(path), crashed)


def test_an_untitled_generated_world_is_recovered_and_saved_under_a_new_name(tmp_path):
    crashed = crash_after_autosave("generated", tmp_path / "app-data", tmp=tmp_path)
    restarted = EditorSession(data_dir=tmp_path / "app-data")
    recover_save_and_close(restarted, tmp_path / "named.voxw")
    assert_world_has(open_world(tmp_path / "named.voxw"), crashed)


def test_a_chunk_cleared_to_air_stays_air_through_recovery_of_a_plain_world(tmp_path):
    """The recovery file no longer has the cleared chunk, and the save after recovering wrote only the chunks
    it has: the file's old stone chunk came back, 32,768 cells of it."""
    path = tmp_path / "w.voxw"
    plain_world_file(path)
    crashed = crash_after_autosave("plain", tmp_path, path)
    assert not crashed["blocks"][64:96, 0:32, 64:96].any()  # the crashed editor had cleared it
    restarted = EditorSession.open(path, data_dir=tmp_path)
    recover_save_and_close(restarted)
    assert_world_has(open_world(path), crashed)


# ------------------------------------------------------------ which recovery is offered
A, B, C = (1, 20, 1), (2, 20, 2), (3, 20, 3)  # where the sessions of these tests put their stones


def small_world_file(path) -> None:
    world = World()
    world.set_region((0, 10, 0), np.full((32, 1, 32), STONE, np.uint8))
    save_world(world, path)


def stones(world) -> set:
    """Which of the stones A, B and C `world` holds."""
    return {at for at in (A, B, C) if world.get_voxel(*at) == STONE}


def interrupted_editor(path, data_dir, at):
    """A session that puts a stone at `at`, autosaves and ends keeping its recovery (a second Ctrl+C)."""
    session = EditorSession.open(path, data_dir=data_dir)
    session.apply(Brush("cube", 0, "add", "stone"), at)
    recovery = session.files.autosave()
    session.close()
    return recovery


def test_an_autosave_says_whose_work_it_is_and_which_save_it_was_based_on(tmp_path):
    path = tmp_path / "w.voxw"
    small_world_file(path)
    session = EditorSession.open(path, data_dir=tmp_path)
    session.apply(Brush("cube", 0, "add", "stone"), A)
    record = read_record(session.files.autosave())
    assert record == {"session": session.session_id, "based_on": read_file_ids(path)[1], "path": str(path)}
    assert record["based_on"] is not None
    untitled = EditorSession(World(), data_dir=tmp_path / "data")
    untitled.apply(Brush("cube", 0, "add", "stone"), A)
    assert read_record(untitled.files.autosave()) == {"session": untitled.session_id, "based_on": None, "path": None}
    assert untitled.session_id != session.session_id


def test_the_next_session_on_a_world_is_offered_what_an_interrupted_one_left(tmp_path):
    path = tmp_path / "w.voxw"
    small_world_file(path)
    recovery = interrupted_editor(path, tmp_path, A)
    later = EditorSession.open(path, data_dir=tmp_path)
    assert later.files.pending_recovery() == recovery
    later.files.recover()
    assert stones(later.world) == {A} and later.modified
    later.save()
    assert not recovery.exists() and stones(open_world(path)) == {A}


def test_a_recovery_older_than_its_file_is_set_aside_and_not_offered(tmp_path):
    """The file was saved after the autosave was written, by an editor whose recovery lives elsewhere (another
    machine, through a sync client): the old autosave would bring back A over the newer B."""
    path = tmp_path / "w.voxw"
    small_world_file(path)
    recovery = interrupted_editor(path, tmp_path, A)
    elsewhere = EditorSession.open(path, data_dir=tmp_path)
    elsewhere.apply(Brush("cube", 0, "add", "stone"), B)
    save_world(elsewhere.world, path, document=elsewhere.document)
    elsewhere.close()
    later = EditorSession.open(path, data_dir=tmp_path)
    messages = []
    later.events.message.connect(messages.append)
    assert later.files.pending_recovery() is None
    assert not recovery.exists() and stones(later.world) == {B}
    aside = tmp_path / "w.voxw.recovery-stale-1"
    assert stones(open_world(aside)) == {A}  # nothing lost
    assert any(aside.name in text for text in messages)


def test_a_session_is_never_offered_its_own_autosave(tmp_path):
    """Reopening the file, the session threw its own work away: the autosave of it is no news."""
    path = tmp_path / "w.voxw"
    small_world_file(path)
    session = EditorSession.open(path, data_dir=tmp_path)
    session.apply(Brush("cube", 0, "add", "stone"), A)
    session.files.autosave()
    session.files.open(path)
    assert session.files.pending_recovery() is None
    assert stones(open_world(tmp_path / "w.voxw.recovery-stale-1")) == {A}


def test_the_untitled_worlds_recovery_is_offered_to_the_next_untitled_session_only(tmp_path):
    data = tmp_path / "data"
    first = EditorSession(World(), data_dir=data)
    first.apply(Brush("cube", 0, "add", "stone"), A)
    recovery = first.files.autosave()
    assert first.files.pending_recovery() is None and not recovery.exists()  # its own: set aside
    first.files.autosave()
    assert EditorSession(World(), data_dir=data).files.pending_recovery() == recovery
    path = tmp_path / "w.voxw"
    small_world_file(path)
    moved = recovery.rename(tmp_path / "w.voxw.recovery")  # an untitled world's work is no work on a file
    assert EditorSession.open(path, data_dir=data).files.pending_recovery() is None and not moved.exists()


# B's steps once offered the recovery of an interrupted session A (a stone at A); then what the world's file
# holds, and what the next start is offered (the stones of the recovery it offers, or None: nothing)
KILL_SCENARIOS = {
    "recovered, saved": ([["recover"], ["add", *B], ["save"]], {A, B}, None),
    "recovered, autosaved, killed": ([["recover"], ["add", *B], ["autosave"], ["kill"]], set(), {A, B}),
    "recovered, killed before an autosave": ([["recover"], ["add", *B], ["kill"]], set(), {A}),
    "recovered, saved, edited, killed": ([["recover"], ["add", *B], ["save"], ["add", *C], ["kill"]], {A, B}, None),
    "declined, saved": ([["decline"], ["add", *B], ["save"]], {B}, None),
    "declined, autosaved, killed": ([["decline"], ["add", *B], ["autosave"], ["kill"]], set(), {B}),
    "declined, killed before an autosave": ([["decline"], ["add", *B], ["kill"]], set(), None),
    "declined, saved, edited, autosaved, killed": (
        [["decline"], ["add", *B], ["save"], ["add", *C], ["autosave"], ["kill"]],
        {B},
        {B, C},
    ),
}


@pytest.mark.parametrize("scenario", list(KILL_SCENARIOS))
def test_after_an_interrupt_and_a_kill_the_next_start_offers_only_a_state_that_existed(tmp_path, scenario):
    steps, saved, offered = KILL_SCENARIOS[scenario]
    path = tmp_path / "w.voxw"
    small_world_file(path)
    recovery = interrupted_editor(path, tmp_path, A)
    assert run_editor(path, tmp_path, steps) == str(recovery)  # B is offered A's work
    assert stones(open_world(path)) == saved
    after = EditorSession.open(path, data_dir=tmp_path)
    pending = after.files.pending_recovery()
    assert (None if pending is None else stones(open_world(pending))) == offered
