"""World file metadata: what opens, what is refused, and which view settings fall back to defaults."""

import dataclasses
import json
import math
import sqlite3

import pytest

from tests.storage.sealing import reseal
from voxedit.camera import Camera
from voxedit.storage import MetadataWarning, WorldDocument, WorldFileError, open_document, open_world, save_world
from voxedit.storage.world_meta import OVERLAYS, RENDER_FIELDS
from voxedit.terrain import TerrainGenerator
from voxedit.world import World

CAMERA = {"x": 1.5, "y": 80.0, "z": -3.0, "yaw": 10.0, "pitch": -5.0}
RENDER = {"ao": True, "overlay": "quads", "wireframe": False, "daylight": 0.5, "fog_chunks": 12.0}


def world_file(tmp_path, **raw):
    """A terrain world's file with its metadata, and then each of `raw` (key: JSON text) written over it."""
    world = World(generator=TerrainGenerator(seed=3))
    path = tmp_path / "w.voxw"
    save_world(world, path, document=WorldDocument(metadata={"camera": CAMERA, "render": RENDER}))
    connection = sqlite3.connect(path)
    connection.executemany("INSERT OR REPLACE INTO meta VALUES (?, ?)", raw.items())
    reseal(connection)
    connection.commit()
    connection.close()
    return path


def terrain(**settings) -> str:
    return json.dumps({**TerrainGenerator(seed=3).settings, **settings})


@pytest.mark.parametrize(
    "raw",
    [
        pytest.param({"generator": terrain(seed="abc")}, id="terrain-seed=abc"),
        pytest.param({"generator": terrain(seed=1.5)}, id="terrain-seed=1.5"),
        pytest.param({"generator": terrain(seed=None)}, id="terrain-seed=None"),
        pytest.param({"generator": terrain(seed=True)}, id="terrain-seed=True"),
        pytest.param({"generator": terrain(sea_level=50.5)}, id="terrain-sea_level=50.5"),
        pytest.param({"generator": terrain(sea_level=2)}, id="terrain-sea_level=2"),
        pytest.param({"generator": terrain(tree_density=math.nan)}, id="terrain-tree_density=NaN"),
        pytest.param({"generator": terrain(cave_amount=2)}, id="terrain-cave_amount=2"),
        pytest.param({"generator": terrain(roughness=1)}, id="terrain-roughness=1"),
        {"generator": '"terrain"'},
        {"generator": '{"seed": 3}'},
        {"seed": '"abc"'},
        {"seed": "1.5"},
        {"seed": "null"},
        {"seed": str(2**64)},
        {"format": "-1"},
        {"format": "0"},
        {"format": "true"},
        {"format": "2.0"},
        {"format": '"2"'},
        {"app": '"other"'},
        {"seed": "1" * 5000},  # past Python's digit limit: a ValueError, not a JSONDecodeError
        {"camera": "[" * 100_000 + "]" * 100_000},  # past the recursion limit
        {"render": "{"},
    ],
    ids=lambda raw: "{}={:.20}".format(*next(iter(raw.items()))),
)
def test_damaged_or_hostile_metadata_is_refused_at_open(tmp_path, raw):
    with pytest.raises(WorldFileError):
        open_world(world_file(tmp_path, **raw))


@pytest.mark.parametrize(
    "key, value",
    [
        ("camera", {**CAMERA, "x": math.nan}),
        ("camera", {**CAMERA, "yaw": math.inf}),
        ("camera", [1, 2, 3, 4, 5]),
        ("camera", {**CAMERA, "roll": 0.0}),
        ("camera", {k: v for k, v in CAMERA.items() if k != "pitch"}),
        ("camera", {**CAMERA, "pitch": 90.0}),  # straight up: the view matrix divides by zero
        ("camera", {**CAMERA, "fov": 180.0}),
        ("camera", {**CAMERA, "z": "3"}),
        ("camera", {**CAMERA, "y": True}),
        ("camera", {**CAMERA, "x": 1e300}),
        ("camera", None),
        ("render", {**RENDER, "ao": "yes"}),
        ("render", {**RENDER, "overlay": "fancy"}),
        ("render", {**RENDER, "daylight": -1}),
        ("render", {**RENDER, "shadows": True}),
        ("render", ["ao"]),
    ],
)
def test_an_unusable_view_setting_opens_with_a_warning_and_the_default_view(tmp_path, key, value):
    path = world_file(tmp_path, **{key: json.dumps(value)})
    with pytest.warns(MetadataWarning, match=key):
        world, document = open_document(path)
    assert key not in document.metadata
    assert document.metadata[{"camera": "render", "render": "camera"}[key]]  # the other one is kept
    assert world.generator is not None and world.get_voxel(0, 0, 0) != 0  # the world itself opens


def test_valid_metadata_is_kept_as_saved(tmp_path):
    camera = {**CAMERA, "pitch": -89.9, "fov": 90.0}  # looking all but straight down
    _, document = open_document(world_file(tmp_path, camera=json.dumps(camera), extra='{"note": [1, 2]}'))
    assert document.metadata["camera"] == camera and document.metadata["render"] == RENDER
    assert document.metadata["extra"] == {"note": [1, 2]}  # keys this program does not read are kept
    view = Camera(**{**vars(Camera()), **document.metadata["camera"]})  # as `voxedit render FILE` builds it
    assert all(math.isfinite(v) for v in view.view_matrix().flat)


def test_render_fields_follow_render_settings():
    from voxedit.render.renderer import OVERLAYS as RENDER_OVERLAYS
    from voxedit.render.renderer import RenderSettings

    assert set(RENDER_FIELDS) == {f.name for f in dataclasses.fields(RenderSettings)} - {"preview"}
    assert set(OVERLAYS) == set(RENDER_OVERLAYS)
    assert all(RENDER_FIELDS[k](v) for k, v in dataclasses.asdict(RenderSettings()).items() if k != "preview")
