"""``fuzzyarm teleop plot``: draw a session log in the layout of the report's Figures 50-53."""

from __future__ import annotations

import argparse

COMMAND = ("teleop", "plot")
HELP = "plot a teleoperation log: position vs target per axis, joints, error, compute times"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", metavar="LOG", help="session log (.csv or .npz) written by "
                                                   "`fuzzyarm teleop --log`")
    parser.add_argument("-o", "--out", metavar="OUT.png",
                        help="figure (.png/.svg/.pdf; default: LOG with .png)")
    parser.add_argument("--title", default=None, help="figure title")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.report.teleop_figures import session_figure
    from fuzzyarm.teleop import SessionLog

    log = SessionLog.load(args.log)
    if log.cycles == 0:
        raise InputError(f"{args.log}: the log has no cycles to plot")
    out = Path(args.out) if args.out else Path(args.log).with_suffix(".png")
    try:
        print(f"wrote {session_figure(log, out, args.title)}")
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write ({exc.strerror})") from None
    return 0
