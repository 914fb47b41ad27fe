"""Small helpers shared by the command modules: argument groups that several commands take
(same flags, defaults and meanings everywhere), value parsing, results folders."""

from __future__ import annotations

import math
from contextlib import contextmanager

from fuzzyarm.infra.errors import InputError


def parse_vector(text: str, name: str = "value") -> list[float]:
    """Parse ``"1.5,-2,3"`` into floats; a clear error names the option on failure."""
    try:
        values = [float(part) for part in text.replace(" ", "").split(",") if part != ""]
    except ValueError:
        raise InputError(f"--{name}: expected comma-separated numbers, got {text!r}") from None
    if not values:
        raise InputError(f"--{name}: expected at least one number, got {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"--{name}: values must be finite, got {text!r}")
    return values


def add_executor_options(parser, default: str = "local") -> None:
    """--executor serial|local|dask, --workers N and --scheduler ADDRESS."""
    parser.add_argument("--executor", choices=("serial", "local", "dask"), default=default,
                        help=f"where tasks run: this process, local worker processes or Dask "
                             f"(default {default}); the results do not depend on it")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="local processes or LocalCluster workers (default: one per CPU)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="--executor dask: a running Dask scheduler (default: start a "
                             "LocalCluster here)")


def executor_from(args):
    """The :class:`fuzzyarm.infra.executor.Executor` of the options of ``add_executor_options``."""
    from fuzzyarm.infra.executor import make_executor

    return make_executor(args.executor, args.workers, args.scheduler)


def out_folder(path: str):
    """An output folder that exists and is writable (one-line error otherwise)."""
    from pathlib import Path

    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".fuzzyarm-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"--out {path}: cannot write there ({exc.strerror})") from None
    return folder


def add_controller_file(parser, name: str = "file", metavar: str = "FILE") -> None:
    """The positional controller file (a file or a shipped controller's name) and how to read
    it: --semantics for a .fis file, --encoding."""
    parser.add_argument(name, metavar=metavar,
                        help="controller file (.fcl, .fis or .fll), or a shipped controller's "
                             "name (fuzzyarm flc examples)")
    parser.add_argument("--semantics", choices=("matlab", "fuzzylite"), default=None,
                        help="how a .fis file evaluates: as MATLAB's evalfis (the default: 101 "
                             "output samples, warnings) or as fuzzylite reads it")
    parser.add_argument("--encoding", default=None, metavar="NAME",
                        help="the file's text encoding (default: UTF-8, else Windows-1252)")


def load_controller(path: str, args):
    """The controller file ``path`` read with the --semantics and --encoding of ``args``."""
    from fuzzyarm.fuzzy import load
    from fuzzyarm.infra.shipped import controller_file

    return load(controller_file(path), semantics=args.semantics, encoding=args.encoding)


def add_params(parser, where: str) -> None:
    """--params NAME|FILE: a FIKM parameter set ``where`` (e.g. "for every FIKM run")."""
    parser.add_argument("--params", default=None, metavar="NAME|FILE",
                        help=f"FIKM parameter set {where}: spec (default: the SPEC "
                             f"reconstruction), report-fit, or a parameter-set file")


def add_solver_options(parser, example: str) -> None:
    """--option KEY=VALUE (repeatable; ``example`` shows one) and --params of an IK solver."""
    parser.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                        help=f"solver option, repeatable (e.g. --option {example})")
    add_params(parser, "under the options")


def add_out(parser, default: str, replaced: bool = False) -> None:
    """--out DIR (default ``default``); ``replaced``: a run replaces the folder's content
    when it completes."""
    how = ", replaced by this run's results when it completes" if replaced else ""
    parser.add_argument("--out", default=default, metavar="DIR",
                        help=f"output folder{how} (default: {default})")


def add_no_progress(parser) -> None:
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def add_cached(parser, what: str, scope: str = "") -> None:
    """--cached: report the committed ``what`` instead of computing it (``scope``: to whom
    the flag applies, e.g. "recovery: ")."""
    parser.add_argument("--cached", action="store_true",
                        help=f"{scope}do not recompute: report the committed {what}")


def add_sweep_options(parser, out: str) -> None:
    """Where a sweep's tasks run (:func:`add_executor_options`), --out DIR, --resume and
    --no-progress."""
    add_executor_options(parser)
    add_out(parser, out)
    parser.add_argument("--resume", action="store_true",
                        help="continue from the rows already saved in --out")
    add_no_progress(parser)


@contextmanager
def results_folder(out: str):
    """``whole_folder(out)``: the folder holds this run's results only; a write failure, at
    the start or later, is a one-line ``--out`` error."""
    from fuzzyarm.infra.files import whole_folder

    try:
        with whole_folder(out) as target:
            yield target
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write {exc.filename or out} "
                         f"({exc.strerror})") from None


def print_claims(claims) -> None:
    """One block per claim: ``[yes]``/``[NO ]``, the claim, then what this run measured."""
    for claim in claims:
        mark = "yes" if claim.reproduced else "NO "
        print(f"[{mark}] {claim.text}\n       {claim.measured}")
