"""Small helpers shared by the command modules (argument parsing)."""

from __future__ import annotations

import math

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


def print_claims(claims) -> None:
    """One block per claim: ``[yes]``/``[NO ]``, the claim, then what this run measured."""
    for claim in claims:
        mark = "yes" if claim.reproduced else "NO "
        print(f"[{mark}] {claim.text}\n       {claim.measured}")
