"""``fuzzyarm flc export``: write a controller as C99 (double or fixed point) with a driver."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_controller_file, load_controller

COMMAND = ("flc", "export")
HELP = "export a controller as standalone C99 (NAME.h, NAME.c, NAME_main.c), double or fixed point"


def register(parser: argparse.ArgumentParser) -> None:
    add_controller_file(parser)
    parser.add_argument("--target", required=True, choices=("c99", "c99-fixed"),
                        help="c99: double arithmetic; c99-fixed: integer Q-formats only, with a "
                             "proven error bound")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder for the files (created; existing files of the same names "
                             "are replaced)")
    parser.add_argument("--name", default=None, metavar="NAME",
                        help="C prefix and file stem (default: the controller's name)")
    parser.add_argument("--bits", type=int, default=None, choices=(8, 16, 32),
                        help="c99-fixed word length (default 16; 8 fits few controllers)")
    parser.add_argument("--resolution", type=int, default=201, metavar="N",
                        help="lookup points per input for a controller that is not an exact "
                             "table (default 201; the exact path ignores it)")
    parser.add_argument("--verify", type=int, default=0, metavar="N",
                        help="compile with cc and compare with the engine on N random points, "
                             "every breakpoint and the range edges (exit 1 if it disagrees)")
    parser.add_argument("--json", action="store_true",
                        help="print {files, strategy, max_error_bound, ...} as JSON")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.deploy import export_controller, verify
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json

    if args.bits is not None and args.target != "c99-fixed":
        raise InputError("--bits applies to --target c99-fixed only")
    if args.resolution < 2:
        raise InputError(f"--resolution must be at least 2, got {args.resolution}")
    if args.verify < 0:
        raise InputError(f"--verify needs a number of points >= 0, got {args.verify}")
    ctl = load_controller(args.file, args)
    export = export_controller(ctl, args.target, name=args.name, bits=args.bits or 16,
                               resolution=args.resolution)
    paths = export.write(args.out)
    checked = verify(export, args.verify) if args.verify else None
    info = export.summary(paths)
    if checked is not None:
        info["verification"] = checked.as_dict()
    if args.json:
        print(dumps_json(info))
    else:
        _print_text(export, paths, checked)
    return 0 if checked is None or checked.ok else 1


def _print_text(export, paths, checked) -> None:
    table = export.table
    kind = "exact" if table.exact else f"lookup, {table.resolution} points per input"
    form = (f"fixed point, {export.fixed.bits}-bit" if export.fixed else "double")
    print(f"controller   {table.controller.name} -> {export.name} ({export.target}: {form})")
    print(f"strategy     table ({kind})")
    for path in paths:
        print(f"wrote        {path}")
    for name, bound in export.max_error_bound.items():
        line = f"bound        {name}: {bound:.3g}"
        if checked is not None:
            verdict = "ok" if checked.passed[name] else "FAILED"
            line += f"   measured {checked.error[name]:.3g} on {checked.points} points: {verdict}"
        print(line)
