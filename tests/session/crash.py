"""Editors that crash: a child process edits a world through a session, autosaves, writes down what it
had (blocks and light of a box) and exits hard, as a crash would, leaving its recovery file behind; or
one that runs a list of steps (take or decline the recovery it is offered, edit, autosave, save, kill)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

CRASH_SCRIPT = r"""
import os, sys
import numpy as np
from voxedit.edit import Brush
from voxedit.session import EditorSession
from voxedit.world.chunk import SKY_LIGHT

kind, data_dir, path, out = sys.argv[1:5]
s = EditorSession.open(path, data_dir=data_dir) if path else EditorSession(data_dir=data_dir)
world = s.world
if kind == "generated":
    # the editor's default world: carve into the land at the spawn, light it, and clear a whole chunk at the
    # surface (air under open sky, which a file must keep: the seed would make land there again)
    cx, cz = int(s.view.camera.x) // 32, int(s.view.camera.z) // 32
    x, z = cx * 32 + 16, cz * 32 + 16
    top = int(np.nonzero(world.get_region((x, 0, z), (x + 1, 256, z + 1))[0, :, 0])[0].max())
    s.apply(Brush("sphere", 5, "remove"), (x, top - 2, z))
    s.apply(Brush("cube", 0, "add", "glowstone"), (x - 3, top - 4, z))  # its light stops short of cx + 1
    column = world.get_region(((cx + 1) * 32, 0, cz * 32), ((cx + 2) * 32, 256, (cz + 1) * 32))
    cy = int(np.nonzero(column.any(axis=(0, 2)))[0].max()) // 32  # the highest chunk with land: air above
    lo = ((cx + 1) * 32, cy * 32, cz * 32)
    world.set_region(lo, np.zeros((32, 32, 32), np.uint8))
    cleared = world.chunk((cx + 1, cy, cz))
    assert cleared.light.uniform and cleared.light.value == SKY_LIGHT, "the cleared chunk is not under open sky"
    box = ((cx - 1) * 32, 0, (cz - 1) * 32), ((cx + 3) * 32, 256, (cz + 2) * 32)
else:
    # a plain world: clear the stone chunk (1, 0, 1) to air, put a torch in a cave and carve the floor
    world.set_region((32, 0, 32), np.zeros((32, 32, 32), np.uint8))
    s.apply(Brush("cube", 0, "add", "torch"), (70, 20, 70))
    s.apply(Brush("sphere", 3, "remove"), (10, 40, 10))
    box = (-32, 0, -32), (128, 256, 128)
assert s.files.autosave() is not None
sun, block = world.get_light_region(*box)
np.savez(out, blocks=world.get_region(*box), sun=sun, block=block, lo=box[0], hi=box[1])
sys.stdout.flush()
os._exit(9)  # no clean-up of any kind: the recovery file stays, as after a crash
"""


def crash_after_autosave(kind: str, data_dir, path=None, tmp=None) -> dict:
    """Run an editor that edits (`kind`: "generated" or "plain"), autosaves and crashes; returns the blocks,
    sun and block light of the box it wrote down, and the box (lo, hi)."""
    out = Path(tmp or data_dir) / "crashed.npz"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    args = [sys.executable, "-c", CRASH_SCRIPT, kind, str(data_dir), str(path or ""), str(out)]
    done = subprocess.run(args, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 9, done.stderr
    with np.load(out) as data:
        return {name: data[name] for name in data.files}


def assert_world_has(world, crashed: dict) -> None:
    """The blocks and light of `world` in the crashed editor's box are what that editor had."""
    lo, hi = tuple(int(v) for v in crashed["lo"]), tuple(int(v) for v in crashed["hi"])
    np.testing.assert_array_equal(world.get_region(lo, hi), crashed["blocks"])
    sun, block = world.get_light_region(lo, hi)
    np.testing.assert_array_equal(sun, crashed["sun"])
    np.testing.assert_array_equal(block, crashed["block"])


EDITOR_SCRIPT = r"""
import json, os, sys
from voxedit.edit import Brush
from voxedit.session import EditorSession

path, data_dir, steps = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
s = EditorSession.open(path, data_dir=data_dir)
pending = s.files.pending_recovery()
print(json.dumps(str(pending) if pending else None), flush=True)
for step, *args in steps:
    if step == "recover":
        s.files.recover()
    elif step == "decline":
        s.files.discard_recovery()
    elif step == "add":
        s.apply(Brush("cube", 0, "add", "stone"), tuple(args))
    elif step == "autosave":
        s.files.autosave()
    elif step == "save":
        s.save()
    elif step == "kill":
        os._exit(9)  # kill -9: no clean-up of any kind
s.close()  # it ends keeping its recovery file, as a second Ctrl+C does
"""


def run_editor(path, data_dir, steps) -> str | None:
    """Run an editor on the world file at `path` that does `steps` ((name, *args): "recover" or "decline" the
    recovery offered, "add" a stone at x, y, z, "autosave", "save", "kill" itself as kill -9 would), then
    ends keeping its recovery file; returns the path of the recovery it was offered, or None."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    args = [sys.executable, "-c", EDITOR_SCRIPT, str(path), str(data_dir), json.dumps(steps)]
    done = subprocess.run(args, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == (9 if ["kill"] in steps else 0), done.stderr
    return json.loads(done.stdout.splitlines()[0])
