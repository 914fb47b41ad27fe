"""``fuzzyarm flc examples``: the report's controllers shipped with fuzzyarm (list or copy)."""

from __future__ import annotations

import argparse

COMMAND = ("flc", "examples")
HELP = "list the report's shipped controllers (a line each) or copy them into a folder"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--copy", metavar="DIR",
                        help="copy every shipped controller (FCL) into DIR")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.infra import shipped

    if args.copy:
        for path in shipped.copy_controllers(args.copy):
            print(f"wrote {path}")
        return 0
    width = max(len(name) for name in shipped.CONTROLLERS)
    for name in shipped.CONTROLLERS:
        print(f"{name:<{width}}  {shipped.summary(name)}")
    print("\nUse a name wherever a controller file is expected, e.g. "
          "`fuzzyarm flc eval joint1_error_only --input e=0.001`.")
    return 0
