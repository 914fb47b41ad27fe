"""``fuzzyarm flc plot``: membership functions and control surface of a controller file."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_controller_file, load_controller

COMMAND = ("flc", "plot")
HELP = "plot the membership functions (OUT) and the control surface (OUT_surface) of a controller"


def register(parser: argparse.ArgumentParser) -> None:
    add_controller_file(parser)
    parser.add_argument("-o", "--out", required=True, metavar="OUT.png",
                        help="membership figure (.png/.svg/.pdf); the surface goes to "
                             "OUT_surface.<ext>")
    parser.add_argument("--output", default=None,
                        help="output variable of the surface (default: the first)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from fuzzyarm.fuzzy.plot import plot_memberships, plot_surface

    ctl = load_controller(args.file, args)
    out = Path(args.out)
    surface = out.with_name(f"{out.stem}_surface{out.suffix}")
    plot_surface(ctl, surface, output=args.output)  # validates --output before writing
    print(f"wrote {plot_memberships(ctl, out)}")
    print(f"wrote {surface}")
    return 0
