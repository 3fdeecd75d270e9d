"""The editor session: the Qt-free model of the editor that the window follows (see `session.py`).

How this layer works: `EditorSession` owns the world and everything about
editing it, and emits events when any of it changes; its `feed` (`MeshFeed`)
keeps the world meshed for the attached renderers and streamed around the
camera, and the renderers follow the feed's events; preferences are read
into it and written from it; tools are state machines driven by rays, each
registered where its class is defined (`register_tool`), which is all the
session and the window's Tools menu know of them. It
imports neither Qt nor wgpu, so scripts and tests use it directly.
"""

from voxedit.session import box_tools, tools  # noqa: F401 - their tools register themselves
from voxedit.session.feed import FeedEvents, MeshFeed
from voxedit.session.preferences import MemoryStore, Preferences
from voxedit.session.session import EditorSession, SessionEvents
from voxedit.session.settings import BrushSettings, LightSettings, ToolSettings, ViewSettings
from voxedit.session.tool_registry import ToolInfo, menu_tools, register_tool, tool_info, tool_names

__all__ = [
    "BrushSettings",
    "EditorSession",
    "FeedEvents",
    "LightSettings",
    "MemoryStore",
    "MeshFeed",
    "Preferences",
    "SessionEvents",
    "ToolInfo",
    "ToolSettings",
    "ViewSettings",
    "menu_tools",
    "register_tool",
    "tool_info",
    "tool_names",
]
