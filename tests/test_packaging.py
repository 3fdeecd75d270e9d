"""Packaging: the spec ships every data folder, and one lookup finds them in every layout."""

import configparser
import re
import sys
import tomllib
from pathlib import Path

import pytest

from voxedit import resources
from voxedit.resources import DATA_FOLDERS, data_dir, load_shader

ROOT = Path(__file__).resolve().parent.parent


def test_spec_lists_every_data_folder_the_program_loads():
    spec = (ROOT / "packaging" / "voxedit.spec").read_text()
    shipped = set(re.findall(r'\(str\(ROOT / "(\w+)"\), "(\w+)"\)', spec))
    assert {(name, name) for name in DATA_FOLDERS} <= shipped


def test_wheel_installs_the_data_folders_where_the_lookup_looks():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    installed = config["tool"]["setuptools"]["data-files"]
    assert any(target == "share/voxedit/shaders" and "shaders/*.wgsl" in files for target, files in installed.items())
    assert any(target.startswith("share/voxedit/resources") for target in installed)


def test_desktop_entry_and_icons():
    entry = configparser.ConfigParser(interpolation=None)
    entry.optionxform = str
    entry.read(ROOT / "packaging" / "voxedit.desktop")
    desktop = entry["Desktop Entry"]
    assert desktop["Type"] == "Application" and desktop["Icon"] == "voxedit" and desktop["Exec"].startswith("voxedit")
    icons = ROOT / "resources" / "icons"
    assert (icons / "voxedit.svg").read_text().startswith("<svg")
    for size in (16, 32, 48, 64, 128, 256):
        assert (icons / f"voxedit-{size}.png").stat().st_size > 100


@pytest.mark.parametrize("layout", ["checkout", "frozen", "installed"])
def test_one_lookup_finds_shaders_in_every_layout(layout, tmp_path, monkeypatch):
    data_dir.cache_clear()
    load_shader.cache_clear()
    if layout == "frozen":
        (tmp_path / "shaders").mkdir()
        (tmp_path / "shaders" / "voxel.wgsl").write_text("// frozen copy")
        monkeypatch.setattr(sys, "_MEIPASS", str(tmp_path), raising=False)
    elif layout == "installed":
        (tmp_path / "share" / "voxedit" / "shaders").mkdir(parents=True)
        (tmp_path / "share" / "voxedit" / "shaders" / "voxel.wgsl").write_text("// installed copy")
        monkeypatch.setattr(sys, "prefix", str(tmp_path))
        monkeypatch.setattr(resources, "__file__", str(tmp_path / "site-packages" / "voxedit" / "resources.py"))
    try:
        source = load_shader("voxel")
        expected = {"checkout": "@vertex", "frozen": "// frozen copy", "installed": "// installed copy"}[layout]
        assert expected in source
    finally:
        data_dir.cache_clear()
        load_shader.cache_clear()


def test_unknown_folder_is_refused():
    with pytest.raises(ValueError):
        data_dir("plugins")
