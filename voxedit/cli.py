"""The `voxedit` command line: one entry point, a subcommand per job."""

from __future__ import annotations

import argparse

from voxedit import __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="voxedit", description="A voxel editor.")
    parser.add_argument("--version", action="version", version=f"voxedit {__version__}")
    sub = parser.add_subparsers(dest="command")
    bench = sub.add_parser("bench", help="benchmark the hot paths and print medians beside their targets")
    bench.add_argument("--quick", action="store_true", help="few repetitions, for a smoke test")
    bench.add_argument("--json", action="store_true", help="print rows as JSON")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "bench":
        from voxedit import bench

        return bench.main((["--quick"] if args.quick else []) + (["--json"] if args.json else []))
    build_parser().print_help()
    return 0
