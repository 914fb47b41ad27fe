"""``fuzzyarm flc compile``: compile a controller file and report the evaluator it gets."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_controller_file, load_controller

COMMAND = ("flc", "compile")
HELP = "compile a controller to an interpolating evaluator; print its kind, max error, memory"


def register(parser: argparse.ArgumentParser) -> None:
    add_controller_file(parser)
    parser.add_argument("--resolution", type=int, default=201, metavar="N",
                        help="grid points per input for a lookup table (default 201; the exact "
                             "path ignores it)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json

    if args.resolution < 2:
        raise InputError(f"--resolution must be at least 2, got {args.resolution}")
    ctl = load_controller(args.file, args)
    compiled = ctl.compile(resolution=args.resolution)
    info = summary(ctl, compiled)
    if args.json:
        print(dumps_json(info))
        return 0
    grid = " x ".join(f"{n} {k}" for n, k in info["grid"].items())
    kind = "multilinear (exact)" if info["exact"] else f"lookup table ({compiled.reason})"
    print(
        f"controller   {ctl.name}: {_count(ctl.inputs, 'input')}, "
        f"{_count(ctl.outputs, 'output')}, {_count(ctl.rules, 'rule')}"
    )
    print(f"evaluator    {kind}")
    print(f"grid         {grid} points")
    print(f"max error    {compiled.max_error:.3g} (measured against the interpreter)")
    print(f"memory       {compiled.memory_bytes} bytes")
    return 0


def summary(ctl, compiled) -> dict:
    """The ``--json`` object of a compiled controller: kind, exact, the measured max_error
    (output units), memory_bytes, grid points per input and why the exact path did not
    apply (also shown by the browser workbench)."""
    return {
        "controller": ctl.name,
        "kind": compiled.kind,
        "exact": compiled.kind == "multilinear",
        "max_error": compiled.max_error,
        "memory_bytes": compiled.memory_bytes,
        "grid": {v.name: len(g) for v, g in zip(ctl.inputs, compiled.grids, strict=True)},
        "reason": compiled.reason,
    }


def _count(items, word: str) -> str:
    return f"{len(items)} {word}" + ("" if len(items) == 1 else "s")
