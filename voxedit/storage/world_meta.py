"""What a world file keeps beside its chunks, checked before anything trusts it.

The metadata is one row of JSON text per key in the file's ``meta`` table.
From format 4 on, a ``checksums`` row holds a CRC-32 of each other row (its
key and its text), so damage is found as it is in the chunks: 43 of 60
one-digit changes to a palette entry, the camera or the seed used to open
silently as another world. `meta_rows` writes the rows with their checksums
and `read_metadata` checks them: a damaged view setting (camera, render,
canvas) is left out with a MetadataWarning, as an unusable one is; a damaged
row of anything else, or a checksum for a row that is gone, refuses the file
with WorldFileError naming the row, since the world itself is in doubt (a
palette read wrong recolours every voxel). A file of format 3 or older has
no checksums and is read as before.

The metadata is JSON, so a file can hold anything there, and a wrong type
used to surface far from the file: a seed of "abc" opened, then failed on the
first voxel. `validate_metadata` holds every entry the program reads to its
type and range when the file is opened:

- ``app`` is "voxedit", and ``format`` an integer from 1 to FORMAT_VERSION;
- ``seed`` is an integer of 64 bits;
- ``generator`` is null, or an object with a string ``name``; a "terrain"
  one holds only TerrainGenerator's settings, each of its type and range;
- ``camera`` is an object of finite numbers: x, y and z within 2^30 cells of
  the origin, yaw, pitch strictly between -90 and 90 (straight up or down
  has no view matrix) and, if present, fov within 1..179;
- ``render`` is an object of RenderSettings fields (all but ``preview``, any
  of them may be missing), each of its type and range;
- ``palette``, where there is one, is a list of block records that
  `voxedit.blocks.Palette.from_records` takes: the built-in blocks first,
  with their names, unique names, colours of four bytes, opacity and
  emission of their types and ranges (a file without one has the built-in
  palette).

- ``world_id`` (fixed at a world's first save) and ``save_id`` (new at every
  save), where there are, are short strings: together with the file's
  identity they tell a save whether the file at the path is still the one
  the world came from (see `voxedit.storage.world_file`).

Booleans are not numbers here, though Python counts them as integers.

A bad app, format, seed, generator or palette means the world itself is in doubt, so
the file is refused with WorldFileError. A bad camera or render entry only
loses a view: it is left out, so the editor shows its default view, and a
MetadataWarning says what was wrong. Other keys are kept as they are.
"""

from __future__ import annotations

import json
import math
import reprlib
import warnings
import zlib

from voxedit.blocks import Palette
from voxedit.storage.errors import WorldFileError

FORMAT_VERSION = 4  # 3: a palette may have free ids (see world_file); 4: the metadata rows are checksummed
META_CHECKSUMS_FROM = 4
APP = "voxedit"
CHECKSUMS = "checksums"  # the row of the other rows' CRC-32s
VIEW_KEYS = ("camera", "render", "canvas")  # damage to these loses a view, not the world
IDENTITY_KEYS = ("world_id", "save_id")
MAX_CAMERA_COORDINATE = 2**30
OVERLAYS = ("none", "quads", "light")


def _number(low: float = -math.inf, high: float = math.inf):
    return lambda v: type(v) in (int, float) and math.isfinite(v) and low <= v <= high


def _integer(v) -> bool:
    return type(v) is int


def _flag(v) -> bool:
    return type(v) is bool


def _seed(v) -> bool:
    return _integer(v) and -(2**63) <= v < 2**63


def _identity(v) -> bool:
    return isinstance(v, str) and 0 < len(v) <= 64 and v.isalnum()


def _pitch(v) -> bool:
    return _number()(v) and -90 < v < 90


_TERRAIN = {"seed": _seed, "sea_level": _integer, "tree_density": _number(), "cave_amount": _number()}
_COORDINATE = _number(-MAX_CAMERA_COORDINATE, MAX_CAMERA_COORDINATE)
_CAMERA = {"x": _COORDINATE, "y": _COORDINATE, "z": _COORDINATE, "yaw": _number(), "pitch": _pitch}
_CAMERA_OPTIONAL = {"fov": _number(1, 179)}
#: RenderSettings' fields as a file keeps them (voxedit.render cannot be imported here: it needs wgpu)
RENDER_FIELDS = {
    "ao": _flag,
    "overlay": lambda v: v in OVERLAYS,
    "wireframe": _flag,
    "chunk_borders": _flag,
    "frustum_culling": _flag,
    "occlusion_culling": _flag,
    "daylight": _number(0, 1),
    "fog_chunks": _number(1, 1024),
}


class MetadataWarning(UserWarning):
    """A view setting in a world file was unusable and was left out; the world itself is intact."""


def validate_metadata(meta: dict, path) -> dict:
    """`meta` as read from the world file at `path`, checked; a copy without the unusable view settings.

    Raises WorldFileError for a bad app, format, seed, generator or palette, and
    warns (MetadataWarning) for each camera or render entry it leaves out.
    """
    if meta.get("app") != APP:
        raise WorldFileError(f"{path} is not a voxedit world")
    version = meta.get("format")
    if not _integer(version) or version < 1:
        raise WorldFileError(f"{path} has an impossible format version {reprlib.repr(version)}")
    if version > FORMAT_VERSION:
        raise WorldFileError(
            f"{path} was written by a newer voxedit (format {version}; this one reads up to {FORMAT_VERSION})"
        )
    if "seed" in meta and not _seed(meta["seed"]):
        raise WorldFileError(f"{path} has a damaged seed {reprlib.repr(meta['seed'])}")
    _check_generator(meta.get("generator"), path)
    for key in IDENTITY_KEYS:
        if key in meta and not _identity(meta[key]):
            raise WorldFileError(f"{path} has a damaged {key} {reprlib.repr(meta[key])}")
    if "palette" in meta:
        try:
            Palette.from_records(meta["palette"])
        except ValueError as error:
            raise WorldFileError(f"{path} has a damaged palette: {error}") from error
    cleaned = dict(meta)
    for key, fields, optional in (("camera", _CAMERA, _CAMERA_OPTIONAL), ("render", {}, RENDER_FIELDS)):
        if key in meta and not _is_record(meta[key], fields, optional):
            unusable = f"{path}: the saved {key} {reprlib.repr(meta[key])} is unusable; the default is used instead"
            warnings.warn(unusable, MetadataWarning, stacklevel=2)
            del cleaned[key]
    return cleaned


def meta_rows(meta: dict) -> list[tuple[str, str]]:
    """The rows of the meta table that keep `meta`: one JSON text per key, then the checksums row over them."""
    rows = [(key, json.dumps(value)) for key, value in meta.items() if key != CHECKSUMS]
    return [*rows, checksums_row(rows)]


def checksums_row(rows: list[tuple[str, str]]) -> tuple[str, str]:
    """The checksums row over meta rows of (key, JSON text)."""
    sums = {key: _row_checksum(key.encode(), text.encode()) for key, text in rows}
    return CHECKSUMS, json.dumps(sums, sort_keys=True)


def read_metadata(rows: list[tuple[bytes, bytes]], path) -> dict:
    """The metadata of a world file from its meta rows (key and value as stored bytes): checksums checked
    (see the module's docstring), JSON decoded and `validate_metadata` applied."""
    rows = dict(rows)
    damaged = _damaged_rows(rows, path)
    for key in damaged:
        if key not in VIEW_KEYS:
            raise WorldFileError(f"{path} has damaged metadata: its {key} row fails its checksum")
        warnings.warn(f"{path}: the saved {key} is damaged; the default is used instead", MetadataWarning, 3)
    try:
        texts = {str(key, "utf-8"): value for key, value in rows.items()}
        meta = {key: json.loads(value) for key, value in texts.items() if key not in damaged and key != CHECKSUMS}
    except (ValueError, TypeError, RecursionError) as error:  # bad UTF-8 or JSON, 5000 digits, nesting, a NULL
        raise WorldFileError(f"{path} has damaged metadata: {error}") from error
    return validate_metadata(meta, path)


def _damaged_rows(rows: dict, path) -> set[str]:
    """The keys whose rows fail their checksums (a checksum whose row is gone included); none in a file
    from before checksums, which has no checksums row and says so by its format."""
    stored = rows.get(CHECKSUMS.encode())
    if stored is None:
        if _unchecked_format(rows.get(b"format")):
            return set()
        raise WorldFileError(f"{path} has damaged metadata: its checksums row is missing")
    try:
        sums = json.loads(stored)
        if not isinstance(sums, dict) or not all(type(v) is int for v in sums.values()):
            raise ValueError("not an object of integers")
    except (ValueError, TypeError, RecursionError) as error:
        raise WorldFileError(f"{path} has damaged metadata: its checksums row ({error})") from error
    sums = {key.encode("utf-8", "surrogatepass"): value for key, value in sums.items()}
    keys = set(sums) | set(rows) - {CHECKSUMS.encode()}
    damaged = {key for key in keys if key not in rows or sums.get(key) != _row_checksum(key, rows[key])}
    return {key.decode("utf-8", "replace") for key in damaged}


def _unchecked_format(text) -> bool:
    """Whether a format row's text names a format from before the metadata had checksums."""
    try:
        version = json.loads(text)
    except (ValueError, TypeError, RecursionError):
        return False
    return type(version) is int and version < META_CHECKSUMS_FROM


def _row_checksum(key: bytes, text) -> int:
    """CRC-32 of a row's key and text; a value SQLite holds as another type (a number, a NULL) is damage."""
    if not isinstance(text, bytes):
        return -1
    return zlib.crc32(text, zlib.crc32(key + b"\0"))


def stored_palette(meta: dict) -> Palette:
    """The palette of a world file's metadata (checked by validate_metadata); the built-in one when the
    file has none."""
    return Palette.from_records(meta["palette"]) if "palette" in meta else Palette()


def terrain_generator(settings: dict):
    """The TerrainGenerator of a world file's "terrain" generator settings (checked by validate_metadata)."""
    from voxedit.terrain import TerrainGenerator

    return TerrainGenerator(**{k: v for k, v in settings.items() if k != "name"})


def _check_generator(settings, path) -> None:
    if settings is None:
        return
    if not isinstance(settings, dict) or not isinstance(settings.get("name"), str):
        raise WorldFileError(f"{path} has damaged generator settings {reprlib.repr(settings)}")
    if settings["name"] != "terrain":
        return  # another generator's record (the demo's): kept, never built
    if not _is_record({k: v for k, v in settings.items() if k != "name"}, {}, _TERRAIN):
        raise WorldFileError(f"{path} has damaged terrain settings {reprlib.repr(settings)}")
    try:
        terrain_generator(settings)  # its own ranges: sea level, densities
    except ValueError as error:
        raise WorldFileError(f"{path} has damaged terrain settings: {error}") from error


def _is_record(value, required: dict, optional: dict) -> bool:
    """Whether `value` is an object with every `required` key and no other but `optional` ones, each fitting."""
    checks = {**required, **optional}
    return (
        isinstance(value, dict)
        and set(required) <= set(value) <= set(checks)
        and all(checks[k](v) for k, v in value.items())
    )
