"""Every editing tool, registered where its class is defined, as pygfx registers its render functions.

A tool is one class with `@register_tool(name, text, shortcut, hint)` on it:
its name is what `session.tools.name` takes, its text and shortcut make
its entry in the window's Tools menu and toolbar, and its hint is the status
bar's line while it is active. The session makes one of each registered
tool (`make_tools`) and the window builds its menu from `menu_tools`, so
adding a tool is one class in one file; nothing else names it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol


class ToolHost(Protocol):
    """What a tool drives: the session (`EditorSession`), seen from below so that the tools' modules never
    import the session's: its world, settings, history and events, and the commands the tools call
    (`select`, `paste`, `apply`, `colours`)."""

    world: Any
    tools: Any
    view: Any
    history: Any
    events: Any
    canvas: Any
    toolbox: dict


@dataclass(frozen=True)
class ToolInfo:
    """What the window and the session know of a tool besides its class."""

    name: str
    #: the Tools menu's text, with its mnemonic ("&Brush"); None: no menu entry (the paste preview comes
    #: from Paste and Import instead)
    text: str | None
    shortcut: str | None
    #: the status bar's line while the tool is active: what a click does
    hint: str
    cls: type
    #: where the entry goes in the menu and the toolbar, lowest first
    order: int


_TOOLS: dict[str, ToolInfo] = {}


def register_tool(
    name: str, text: str | None, shortcut: str | None = None, hint: str = "", order: int = 100
) -> Callable[[type], type]:
    """Register the decorated tool class under `name` (which it then carries as `cls.name`)."""

    def register(cls: type) -> type:
        if name in _TOOLS:
            raise ValueError(f"a tool named {name!r} is registered already ({_TOOLS[name].cls.__name__})")
        cls.name = name
        _TOOLS[name] = ToolInfo(name, text, shortcut, hint, cls, order)
        return cls

    return register


def tool_names() -> tuple[str, ...]:
    """The names of every registered tool."""
    return tuple(_TOOLS)


def tool_info(name: str) -> ToolInfo:
    """The registration of the tool `name`; ValueError naming the known ones for any other."""
    try:
        return _TOOLS[name]
    except KeyError:
        raise ValueError(f"unknown tool {name!r}; use one of {tool_names()}") from None


def menu_tools() -> list[ToolInfo]:
    """The tools with an entry in the Tools menu, in menu order."""
    return sorted((info for info in _TOOLS.values() if info.text is not None), key=lambda info: info.order)


def make_tools(session) -> dict:
    """One instance of every registered tool, driving `session`, by name."""
    return {name: info.cls(session) for name, info in _TOOLS.items()}
