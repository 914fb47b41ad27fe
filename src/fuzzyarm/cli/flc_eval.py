"""``fuzzyarm flc eval``: evaluate an FCL/FIS controller for one input or a CSV batch."""

from __future__ import annotations

import argparse
import sys

from fuzzyarm.cli._util import add_controller_file, load_controller

COMMAND = ("flc", "eval")
HELP = "evaluate a controller file (.fcl/.fis) for given inputs or for every row of a CSV file"


def register(parser: argparse.ArgumentParser) -> None:
    add_controller_file(parser)
    parser.add_argument("--input", action="append", default=[], metavar="NAME=VALUE",
                        help="value of one input variable, in its unit (repeat for each input)")
    parser.add_argument("--json", action="store_true", help="print one JSON object {output: value}")
    parser.add_argument("--csv", metavar="IN.csv",
                        help="batch: a CSV file whose header names the inputs")
    parser.add_argument("--out", metavar="OUT.csv",
                        help="with --csv: write inputs + outputs here (default stdout)")


def _finite(text: str, where: str, what: str = "a number") -> float:
    """``text`` as a finite float; else an error naming ``where`` and ``text``."""
    import math

    from fuzzyarm.infra.errors import InputError

    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{where}: expected {what}, got {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: the value must be finite, got {text!r}")
    return value


def parse_inputs(pairs: list[str], names: tuple[str, ...]) -> dict[str, float]:
    """``["e=0.001", ...]`` → ``{"e": 0.001}``; every input exactly once, finite numbers."""

    from fuzzyarm.infra.errors import InputError

    values: dict[str, float] = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        name = name.strip()
        if not sep:
            raise InputError(f"--input {pair!r}: expected NAME=VALUE, e.g. {names[0]}=0.1")
        if name not in names:
            raise InputError(
                f"--input {pair!r}: unknown input {name!r} (inputs: {', '.join(names)})"
            )
        if name in values:
            raise InputError(f"--input {name!r} is given twice")
        values[name] = _finite(text, f"--input {pair!r}", "a number after '='")
    missing = [n for n in names if n not in values]
    if missing:
        raise InputError(
            f"missing --input for {', '.join(missing)} (give NAME=VALUE for every input)"
        )
    return values


def read_csv(path: str, names: tuple[str, ...]) -> dict:
    """Columns of ``path`` (header = input names, any order) as float arrays."""
    import csv

    import numpy as np

    from fuzzyarm.infra.errors import InputError

    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            rows = list(csv.reader(handle))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read ({exc})") from None
    if not rows:
        raise InputError(f"{path}: empty file (expected a header with {', '.join(names)})")
    header = [h.strip() for h in rows[0]]
    unknown = [h for h in header if h not in names]
    missing = [n for n in names if n not in header]
    if unknown or missing or len(set(header)) != len(header):
        raise InputError(
            f"{path}:1: header must name each input once ({', '.join(names)}); got "
            f"{', '.join(header) or 'nothing'}"
        )
    columns = {h: np.empty(len(rows) - 1) for h in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{line}: expected {len(header)} values, got {len(row)}")
        for h, text in zip(header, row, strict=True):
            columns[h][line - 2] = _finite(text, f"{path}:{line}: {h}")
    return columns


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import atomic_write, dumps_json

    if args.out and not args.csv:
        raise InputError("--out needs --csv (it names the batch output file)")
    if args.csv and (args.input or args.json):
        raise InputError("--csv evaluates a batch: use it without --input and --json")
    ctl = load_controller(args.file, args)
    if args.csv:
        columns = read_csv(args.csv, ctl.input_names)
        outputs = ctl.evaluate(columns) if len(next(iter(columns.values()))) else {}
        names = ctl.input_names + ctl.output_names
        data = {**columns, **outputs}
        lines = [",".join(names)]
        for i in range(len(columns[ctl.input_names[0]])):
            lines.append(",".join(repr(float(data[n][i])) for n in names))
        text = "\n".join(lines) + "\n"
        if args.out:
            atomic_write(args.out, text)
            print(f"wrote {args.out} ({len(lines) - 1} rows)", file=sys.stderr)
        else:
            sys.stdout.write(text)
        return 0
    if not args.input:
        example = " ".join(f"--input {n}=VALUE" for n in ctl.input_names)
        raise InputError(f"give the inputs ({example}) or a batch with --csv IN.csv")
    result = ctl.evaluate(parse_inputs(args.input, ctl.input_names))
    if args.json:
        print(dumps_json(result))
    else:
        for name, value in result.items():
            print(f"{name} = {value:.12g}")
    return 0
