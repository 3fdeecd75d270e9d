"""Finding the program's data folders (shaders/, resources/) wherever it runs.

One lookup serves a source checkout (the folders beside the package), an
installed wheel (the folders installed under `<prefix>/share/voxedit`) and a
frozen app (the folders inside the bundle, `sys._MEIPASS`).
"""

from __future__ import annotations

import sys
from functools import cache
from pathlib import Path

DATA_FOLDERS = ("shaders", "resources")


def _candidates(name: str) -> list[Path]:
    roots = []
    frozen = getattr(sys, "_MEIPASS", None)
    if frozen:
        roots.append(Path(frozen))
    roots.append(Path(__file__).resolve().parent.parent)
    roots.append(Path(sys.prefix) / "share" / "voxedit")
    return [root / name for root in roots]


@cache
def data_dir(name: str) -> Path:
    """The folder `name` (one of DATA_FOLDERS); FileNotFoundError if it is nowhere."""
    if name not in DATA_FOLDERS:
        raise ValueError(f"unknown data folder {name!r}; known: {DATA_FOLDERS}")
    for path in _candidates(name):
        if path.is_dir():
            return path
    searched = ", ".join(str(p) for p in _candidates(name))
    raise FileNotFoundError(f"voxedit's {name}/ folder is missing (looked in {searched})")


@cache
def load_shader(name: str) -> str:
    """The WGSL source of shaders/<name>.wgsl."""
    return (data_dir("shaders") / f"{name}.wgsl").read_text(encoding="utf-8")
