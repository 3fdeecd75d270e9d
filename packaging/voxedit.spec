# PyInstaller spec: a one-folder app, `pyinstaller packaging/voxedit.spec` from the project root
# (packaging/build.sh does that in a fresh virtual environment).
# Every data folder the program loads at run time (voxedit.resources.DATA_FOLDERS) is listed in DATA;
# tests/test_packaging.py checks that.
from pathlib import Path

from PyInstaller.utils.hooks import collect_data_files, collect_dynamic_libs

ROOT = Path(SPECPATH).parent
DATA = [
    (str(ROOT / "shaders"), "shaders"),
    (str(ROOT / "resources"), "resources"),
]

analysis = Analysis(
    [str(ROOT / "packaging" / "launch.py")],
    pathex=[str(ROOT)],
    binaries=collect_dynamic_libs("wgpu"),
    datas=DATA + collect_data_files("wgpu") + collect_data_files("rendercanvas"),
    hiddenimports=["rendercanvas.qt", "rendercanvas.offscreen", "wgpu.backends.wgpu_native"],
    excludes=["tkinter"],
)
pyz = PYZ(analysis.pure)
exe = EXE(
    pyz,
    analysis.scripts,
    exclude_binaries=True,
    name="voxedit",
    icon=str(ROOT / "resources" / "icons" / "voxedit-256.png"),
    console=False,
)
COLLECT(exe, analysis.binaries, analysis.datas, name="voxedit")
