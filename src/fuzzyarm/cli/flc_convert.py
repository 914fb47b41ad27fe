"""``fuzzyarm flc convert``: translate a controller among FCL, MATLAB .fis and fuzzylite FLL."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_controller_file, load_controller

COMMAND = ("flc", "convert")
HELP = "convert a controller file among FCL (.fcl), MATLAB (.fis) and fuzzylite (.fll)"


def register(parser: argparse.ArgumentParser) -> None:
    add_controller_file(parser, "source", "A")
    parser.add_argument("target", metavar="B", help="output controller file (.fcl, .fis or .fll)")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.fuzzy import save

    ctl = load_controller(args.source, args)
    path = save(ctl, args.target)
    print(
        f"wrote {path}: {ctl.name} ({len(ctl.inputs)} in, {len(ctl.outputs)} out, "
        f"{len(ctl.rules)} rules)"
    )
    return 0
