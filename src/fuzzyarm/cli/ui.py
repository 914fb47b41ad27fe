"""``fuzzyarm ui``: the browser workbench (simulate, fuzzy controllers, teleoperation)."""

from __future__ import annotations

import argparse

COMMAND = ("ui",)
HELP = "serve the browser workbench: simulate and play back runs, edit fuzzy controllers, teleop"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to listen on (default 127.0.0.1; another address lets "
                             "anyone on that network drive the page)")
    parser.add_argument("--port", type=int, default=8080,
                        help="port (default 8080; 0: any free port)")
    parser.add_argument("--workdir", default=".", metavar="DIR",
                        help="the only folder the page saves into and lists runs from "
                             "(default: the current folder)")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.ui.app import serve

    serve(args.host, args.port, args.workdir)
    return 0
