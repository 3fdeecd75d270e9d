"""The structure holds: no object grows back into one that does many jobs, and no import circle inside a
package (imports inside functions and under TYPE_CHECKING counted), as a reviewer would count them."""

import ast
import inspect
from pathlib import Path

import pytest

from voxedit.session.session import EditorSession
from voxedit.world.world import World

PACKAGE = Path(__file__).resolve().parents[1] / "voxedit"


def methods(cls: type) -> list[str]:
    """Every function, property, static or class method defined on `cls` or a voxedit base class of it,
    private ones and `__init__` included."""
    found = []
    for base in cls.__mro__:
        if base.__module__.startswith("voxedit"):
            found += [
                f"{base.__name__}.{name}"
                for name, value in vars(base).items()
                if inspect.isfunction(value) or isinstance(value, (property, staticmethod, classmethod))
            ]
    return found


@pytest.mark.parametrize("cls, most", [(World, 25), (EditorSession, 40)])
def test_the_big_objects_stay_small(cls, most):
    assert len(methods(cls)) <= most, methods(cls)


def imports_of(path: Path, package: str) -> set[str]:
    """The modules of `package` that the module at `path` imports, anywhere in it."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            continue
        found |= {name for name in names if name.startswith(package + ".")}
    return found


@pytest.mark.parametrize("package", ["session", "world", "storage", "edit", "jobs", "meshing", "render", "ui"])
def test_no_import_circle_inside_a_package(package):
    folder = PACKAGE / package
    if not folder.is_dir():
        pytest.skip(f"voxedit.{package} is a module, not a package")
    dotted = f"voxedit.{package}"
    modules = {f"{dotted}.{p.stem}": p for p in folder.glob("*.py") if p.stem != "__init__"}
    graph = {name: imports_of(path, dotted) & set(modules) for name, path in modules.items()}

    def circle_from(start, path):
        for nxt in graph[path[-1]]:
            if nxt == start:
                return [*path, nxt]
            if nxt not in path:
                found = circle_from(start, [*path, nxt])
                if found:
                    return found
        return None

    for name in graph:
        circle = circle_from(name, [name])
        assert circle is None, " -> ".join(circle)
