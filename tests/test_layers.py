"""The core never loads Qt or wgpu: checked in a fresh interpreter."""

import subprocess
import sys

CORE = [
    "voxedit.blocks",
    "voxedit.world",
    "voxedit.meshing",
    "voxedit.packing",
    "voxedit.kernels.light",
    "voxedit.bench",
    "voxedit.cli",
]


def test_core_imports_neither_qt_nor_wgpu():
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in CORE)
        + "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'wgpu', 'rendercanvas'))\n"
        + "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
