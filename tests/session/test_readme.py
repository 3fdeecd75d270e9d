"""The README's scripting example runs as written."""

import re
from pathlib import Path

import numpy as np

from voxedit.session import EditorSession
from voxedit.storage import save_world
from voxedit.world import World

from .test_colours import colourful_vox

README = Path(__file__).resolve().parents[2] / "README.md"


def test_the_readme_scripting_example_runs(tmp_path, monkeypatch):
    section = README.read_text().split("## Scripting", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    world = World()
    world.set_region((0, 60, -16), np.full((24, 20, 24), 1, np.uint8))
    monkeypatch.chdir(tmp_path)
    save_world(world, "castle.voxw")
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    s = namespace["s"]
    assert s.world.get_voxel(10, 70, -4) == 0 and not s.modified
    assert EditorSession.open("castle.voxw").world.get_voxel(10, 70, -4) == 0


def test_the_readme_colours_example_runs(tmp_path, monkeypatch):
    section = README.read_text().split("## Colours", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    knight = Path(__file__).resolve().parents[3] / "shared" / "data" / "vox" / "chr_knight.vox"
    if knight.is_file():  # MagicaVoxel's own file (beside the checkout in CI): its 21 colours
        (tmp_path / "chr_knight.vox").symlink_to(knight)
        colours = 21
    else:  # a fresh clone: a stand-in of 12 colours, written with the project's writer
        colours = 12
        colourful_vox(tmp_path / "chr_knight.vox", colours)
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    world, result = namespace["world"], namespace["result"]
    assert world.palette["lamp"].emission == 4 and len(result.added) == colours and not result.merged
    assert (tmp_path / "knight.vox").stat().st_size > 0
