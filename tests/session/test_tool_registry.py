"""Tools register where their class is defined: the session makes one of each, and nothing else names them."""

import pytest

from voxedit.session import EditorSession, menu_tools, register_tool, tool_info, tool_names, tool_registry
from voxedit.session.tools import Tool
from voxedit.world import World


def test_every_tool_the_editor_knows_is_registered_once_with_its_key():
    assert set(tool_names()) == {"brush", "fill", "light", "select", "paste", "eyedropper"}
    keys = [tool.shortcut for tool in menu_tools()]
    assert keys == ["B", "G", "T", "M", "I"] and len(set(keys)) == len(keys)
    assert tool_info("paste").text is None  # reached through Paste and Import, not the menu
    session = EditorSession(World())
    assert {name: type(tool).name for name, tool in session.toolbox.items()} == {n: n for n in tool_names()}


def test_a_new_tool_is_one_registered_class(monkeypatch):
    monkeypatch.setattr(tool_registry, "_TOOLS", dict(tool_registry._TOOLS))  # registered for this test alone

    @register_tool("stamp", "S&tamp", "Shift+S", "Stamp: click to stamp", order=45)
    class StampTool(Tool):
        def __init__(self, session):
            self.session, self.pressed = session, []

        def press(self, ray, modifiers=()):
            self.pressed.append(ray)

    session = EditorSession(World())
    session.tools.name = "stamp"
    session.tool.press(((0, 0, 0), (0, -1, 0)))
    assert session.tool.pressed and StampTool.name == "stamp"
    assert [tool.name for tool in menu_tools()] == ["brush", "fill", "light", "select", "stamp", "eyedropper"]
    with pytest.raises(ValueError, match="registered already"):
        register_tool("stamp", "Again")(type("Again", (Tool,), {}))


def test_an_unknown_tool_is_refused_by_name():
    with pytest.raises(ValueError, match="unknown tool 'chisel'.*brush"):
        EditorSession(World()).tools.name = "chisel"
