"""``fuzzyarm flc convert``: translate a controller among FCL, MATLAB .fis and fuzzylite FLL."""

from __future__ import annotations

import argparse

COMMAND = ("flc", "convert")
HELP = "convert a controller file among FCL (.fcl), MATLAB (.fis) and fuzzylite (.fll)"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", metavar="A",
                        help="input controller file (.fcl, .fis or .fll) or a shipped name")
    parser.add_argument("target", metavar="B", help="output controller file (.fcl, .fis or .fll)")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.fuzzy import load, save
    from fuzzyarm.infra.shipped import controller_file

    ctl = load(controller_file(args.source))
    path = save(ctl, args.target)
    print(
        f"wrote {path}: {ctl.name} ({len(ctl.inputs)} in, {len(ctl.outputs)} out, "
        f"{len(ctl.rules)} rules)"
    )
    return 0
