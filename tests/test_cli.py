import subprocess
import sys

from voxedit import __version__


def run(*args):
    return subprocess.run([sys.executable, "-m", "voxedit", *args], capture_output=True, text=True, timeout=600)


def test_version_and_help():
    out = run("--version")
    assert out.returncode == 0 and __version__ in out.stdout
    out = run("--help")
    assert out.returncode == 0 and "bench" in out.stdout


def test_bench_quick_prints_targets_beside_figures():
    out = run("bench", "--quick")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert any("mesh_voxels greedy+AO, terrain chunk" in line and "<= 80" in line for line in lines)
    assert any("mesh_chunk greedy+AO+light, terrain chunk" in line and "<= 150" in line for line in lines)
    assert any("torch" in line and "<= 1000" in line for line in lines)
    assert any("terrain quads, greedy" in line for line in lines)
