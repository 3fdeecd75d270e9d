import json
import subprocess
import sys

import numpy as np
from PIL import Image

from voxedit import __version__


def run(*args):
    return subprocess.run([sys.executable, "-m", "voxedit", *args], capture_output=True, text=True, timeout=600)


def test_version_and_help():
    out = run("--version")
    assert out.returncode == 0 and __version__ in out.stdout
    out = run("--help")
    assert out.returncode == 0 and all(name in out.stdout for name in ("open", "render", "bench"))


def test_render_writes_a_png_and_prints_stats(tmp_path):
    shot = tmp_path / "shot.png"
    out = run(
        "render", "--out", str(shot), "--size", "200x120", "--radius", "1", "--stats", "--camera", "16,75,70,0,-20"
    )
    assert out.returncode == 0, out.stderr
    stats = json.loads(out.stdout)
    assert stats["triangles"] > 0 and stats["draw_calls"] > 0
    assert {"chunks_visible", "chunks_culled"} <= stats.keys()
    image = np.asarray(Image.open(shot))
    assert image.shape == (120, 200, 3)
    assert image[2, :, 2].mean() > image[2, :, 0].mean() + 40  # sky at the top


def test_render_rejects_a_bad_camera():
    out = run("render", "--out", "x.png", "--camera", "1,2,3")
    assert out.returncode == 2 and "x,y,z,yaw,pitch" in out.stderr


def test_bench_quick_prints_targets_beside_figures():
    out = run("bench", "--quick")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert any("mesh_voxels greedy+AO, terrain chunk" in line and "<= 80" in line for line in lines)
    assert any("mesh_chunk greedy+AO+light, terrain chunk" in line and "<= 150" in line for line in lines)
    assert any("torch" in line and "<= 1000" in line for line in lines)
    assert any("frame time, greedy meshes" in line for line in lines)
    assert any("radius-4 sphere" in line and "<= 8" in line for line in lines)
    assert any("radius-8 sphere" in line and "<= 30" in line for line in lines)
    assert any("place or remove a torch" in line and "<= 5" in line for line in lines)
    assert any("save one changed chunk in a world of" in line for line in lines)
    assert any(line.strip().startswith("file size") and "MiB" in line for line in lines)
    assert any("triangles drawn, culled meshes" in line for line in lines)
