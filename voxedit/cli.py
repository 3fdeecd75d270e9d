"""The `voxedit` command line: one entry point, a subcommand per job.

`voxedit` alone (or `voxedit open`) starts the editor; heavy imports (Qt,
wgpu) happen only in the subcommand that needs them.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import replace

from voxedit import __version__

SUBCOMMANDS = ("open", "render", "bench")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="voxedit", description="A voxel editor.")
    parser.add_argument("--version", action="version", version=f"voxedit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="{open,render,bench}")
    open_ = sub.add_parser("open", help="start the editor (the default)")
    open_.add_argument("path", nargs="?", help="a saved world to open")
    render = sub.add_parser("render", help="render a view off-screen to a PNG")
    render.add_argument("world", nargs="?", help="a saved world (default: the procedural world of --seed)")
    render.add_argument("--out", required=True, help="PNG file to write")
    render.add_argument("--size", default="1280x720", type=_size, help="WIDTHxHEIGHT (default 1280x720)")
    render.add_argument("--seed", type=int, default=1, help="seed of the generated world (default 1)")
    render.add_argument("--camera", type=_camera, help="x,y,z,yaw,pitch (degrees)")
    render.add_argument("--no-ao", action="store_true", help="turn ambient occlusion off")
    render.add_argument(
        "--overlay",
        choices=("none", "quads", "light"),
        default="none",
        help="quads: each greedy quad in its own colour; light: light levels",
    )
    render.add_argument("--wireframe", action="store_true", help="draw triangle edges")
    render.add_argument("--chunk-borders", action="store_true", help="mark chunk borders")
    render.add_argument("--no-culling", action="store_true", help="draw every chunk (no frustum culling)")
    render.add_argument(
        "--no-occlusion", action="store_true", help="no occlusion (cave) culling: draw every chunk in the frustum"
    )
    render.add_argument(
        "--time", type=float, default=0.0, help="seconds of the water's ripple (default 0: repeatable renders)"
    )
    render.add_argument(
        "--mesher", choices=("cpu", "gpu"), default="cpu", help="mesh on the CPU (greedy) or the GPU (culled)"
    )
    render.add_argument("--radius", type=int, default=4, help="chunk columns around the camera to generate")
    render.add_argument("--stats", action="store_true", help="print the frame's stats as JSON")
    bench = sub.add_parser("bench", help="benchmark the hot paths and print medians beside their targets")
    bench.add_argument("--quick", action="store_true", help="few repetitions, for a smoke test")
    bench.add_argument("--json", action="store_true", help="print rows as JSON")
    bench.add_argument("--no-render", action="store_true", help="skip the rows that need a GPU adapter")
    parser.epilog = (
        "subcommands and their options:\n"
        + "".join("  " + p.format_usage().replace("usage: ", "") for p in (open_, render, bench))
        + "`voxedit SUBCOMMAND --help` explains each option; `voxedit PATH` opens a world file."
    )
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    return parser


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT, got {text!r}") from None
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise argparse.ArgumentTypeError("width and height must be 16..8192")
    return width, height


def _camera(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 5:
        raise argparse.ArgumentTypeError(f"camera must be x,y,z,yaw,pitch, got {text!r}")
    return values


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or (argv[0] not in SUBCOMMANDS and not argv[0].startswith("-")):
        argv.insert(0, "open")
    args = build_parser().parse_args(argv)
    if args.command == "bench":
        from voxedit import bench

        flags = [f"--{name.replace('_', '-')}" for name in ("quick", "json", "no_render") if getattr(args, name)]
        return bench.main(flags)
    if args.command == "render":
        return _render(args)
    problem = display_problem()
    if problem:
        print(f"voxedit: {problem}", file=sys.stderr)
        return 1
    from voxedit.ui.app import run_editor

    return run_editor(args.path)


def display_problem() -> str | None:
    """Why the window cannot open here, in one sentence; None when it can (or cannot be told)."""
    if not sys.platform.startswith("linux"):
        return None
    if os.environ.get("QT_QPA_PLATFORM") or os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return (
        "there is no display to open the window on (DISPLAY and WAYLAND_DISPLAY are unset). "
        "Start one (for example `Xvfb :1` and DISPLAY=:1), set QT_QPA_PLATFORM=offscreen, "
        "or use `voxedit render --out shot.png` for a picture without a window."
    )


def _render(args) -> int:
    from PIL import Image

    from voxedit.camera import Camera
    from voxedit.render.gpu import NoAdapterError
    from voxedit.render.offscreen import OffscreenRenderer
    from voxedit.session import EditorSession
    from voxedit.terrain import TerrainGenerator
    from voxedit.world import World

    if args.world is not None:
        from voxedit.storage import WorldFileError

        try:
            session = EditorSession.open(args.world)
        except WorldFileError as error:
            print(f"voxedit render: {error}", file=sys.stderr)
            return 1
    else:
        session = EditorSession(World(generator=TerrainGenerator(seed=args.seed)))
    camera = session.view.camera
    if args.camera:
        camera = Camera(**{**vars(camera), **dict(zip(("x", "y", "z", "yaw", "pitch"), args.camera))})
    r = args.radius * 32
    world = session.world
    world.columns.ensure((int(camera.x) - r, 0, int(camera.z) - r), (int(camera.x) + r, 1, int(camera.z) + r))
    session.view.render = replace(
        session.view.render,
        ao=not args.no_ao,
        overlay=args.overlay,
        wireframe=args.wireframe,
        chunk_borders=args.chunk_borders,
        frustum_culling=not args.no_culling,
        occlusion_culling=not args.no_occlusion,
    )
    try:
        offscreen = OffscreenRenderer()
    except NoAdapterError as error:
        print(f"voxedit render: {error}", file=sys.stderr)
        return 1
    session.feed.set_mesher(args.mesher)
    session.feed.attach(offscreen.renderer)
    session.feed.gpu_queue.run()  # every chunk waiting for the GPU mesher, before the one frame
    image, stats = offscreen.render(camera, args.size, session.view.render, memory=world.memory_stats(), time=args.time)
    Image.fromarray(image[:, :, :3]).save(args.out)
    if args.stats:
        print(json.dumps(stats.as_dict()))
    return 0
