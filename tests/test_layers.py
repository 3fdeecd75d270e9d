"""Layers import in one direction: checked on the source and in a fresh interpreter."""

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "voxedit"
CORE = [
    "voxedit.blocks",
    "voxedit.world",
    "voxedit.meshing",
    "voxedit.packing",
    "voxedit.kernels.light",
    "voxedit.camera",
    "voxedit.demo",
    "voxedit.terrain",
    "voxedit.edit",
    "voxedit.jobs",
    "voxedit.storage",
    "voxedit.vox",
    "voxedit.export",
    "voxedit.resources",
    "voxedit.bench",
    "voxedit.cli",
]
#: top-level module -> the only package of voxedit allowed to import it
OWNERS = {"wgpu": "render", "PySide6": "ui", "rendercanvas": "ui"}


def imported_modules(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_only_render_imports_wgpu_and_only_ui_imports_qt():
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        package = path.relative_to(PACKAGE).parts[0]
        for module in imported_modules(path) & OWNERS.keys():
            if OWNERS[module] != package:
                offenders.append(f"{path.relative_to(PACKAGE)} imports {module}")
    assert offenders == []


def test_render_never_imports_ui():
    for path in (PACKAGE / "render").rglob("*.py"):
        assert "voxedit.ui" not in path.read_text(), path


def test_core_loads_neither_qt_nor_wgpu():
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in CORE)
        + "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'wgpu', 'rendercanvas'))\n"
        + "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
