"""Recovery files: what an autosave says about itself, and when one is offered.

An autosave (`EditorSession.autosave`) writes a complete copy of the world
to NAME.voxw.recovery beside its file, or to the app-data folder while the
world is untitled. The copy's metadata carries a record under "recovery":
the session that wrote it, the save of the world's file it was based on
(the file's `save_id` when it was opened or last saved, None for a world
never saved) and the world's path (None while untitled).

The record is what keeps a recovery from coming back as a state that never
existed. A recovery is offered when its world is opened only if it holds
another session's unsaved work on the file as it is now:

- it exists and can be read, and has a record;
- the record names another session than the one asking (this session's own
  autosave holds work that it has in memory, or discarded);
- it belongs where it was found: a path in the record for a saved world's
  recovery, none for the untitled world's;
- for a saved world, it was based on the save the file holds now. A file
  saved after the recovery was written (by a later session, another
  machine, a sync client) holds another save id, and the recovery would
  bring back old work over newer.

A session that saves or discards the work deletes its recovery, and one
that declines an offered recovery deletes it too, so the work of an earlier
session that was then saved or discarded is gone. A recovery found that
must not be offered is never deleted: it is set aside, renamed to
NAME.voxw.recovery-stale-N, so nothing is lost.
"""

from __future__ import annotations

import os
from pathlib import Path

from voxedit.storage import WorldDocument, WorldFileError, open_document, read_file_ids

#: the metadata key of a recovery file's record
RECOVERY_KEY = "recovery"


def recovery_record(session_id: str, document: WorldDocument) -> dict:
    """The record an autosave of `document`'s world by the session `session_id` carries."""
    path = document.path
    return {
        "session": session_id,
        "based_on": document.save_id if path else None,
        "path": os.path.abspath(path) if path else None,
    }


def read_record(path: Path) -> dict | None:
    """The record of the recovery file at `path`; None for one that cannot be read or has none."""
    try:
        world, document = open_document(path)
    except WorldFileError:
        return None
    world.source.close()
    record = document.metadata.get(RECOVERY_KEY)
    return record if isinstance(record, dict) else None


def is_offered(record: dict | None, session_id: str, world_path: str | None) -> bool:
    """Whether a recovery with `record`, found for the world at `world_path` (None: untitled) that the session
    `session_id` has open, holds work to offer (the rules are in the module's docstring)."""
    if record is None or record.get("session") == session_id:
        return False
    if world_path is None:
        return record.get("path") is None and record.get("based_on") is None
    return record.get("path") is not None and record.get("based_on") == file_save_id(world_path)


def file_save_id(path) -> str | None:
    """The save the world file at `path` holds now (None: no readable file, or one from before save ids)."""
    ids = read_file_ids(path)
    return None if ids is None else ids[1]


def set_aside(path: Path) -> Path:
    """Rename the recovery file at `path` to the first free NAME-stale-N beside it; returns the new path."""
    number = 1
    while (aside := path.with_name(f"{path.name}-stale-{number}")).exists():
        number += 1
    path.rename(aside)
    return aside
