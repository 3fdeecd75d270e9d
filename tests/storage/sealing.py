"""Test helper: write a world file's metadata rows by hand and checksum them as a save would, so a test of
what a value means is not refused as damage first."""

from voxedit.storage.world_meta import CHECKSUMS, checksums_row


def reseal(connection) -> None:
    """Checksum the meta rows as they are now (in a connection of the test's own, committed by the caller)."""
    rows = connection.execute("SELECT key, value FROM meta WHERE key != ?", (CHECKSUMS,)).fetchall()
    connection.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", checksums_row([(str(k), str(v)) for k, v in rows]))
