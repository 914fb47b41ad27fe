"""The ``fuzzyarm`` command.

Each sub-command lives in its own module of this package and declares::

    COMMAND = ("ik", "simulate")          # path of words after `fuzzyarm`
    HELP = "one-line description"
    def register(parser: argparse.ArgumentParser) -> None: ...   # add its options
    def run(args: argparse.Namespace) -> int | None: ...          # do the work

Modules are discovered at start-up; they must import only the standard library at module
level (heavy imports go inside ``run``) so that ``fuzzyarm --help`` starts fast.
A ``FuzzyarmError`` raised by ``run`` is printed as one line, exit status 2; the Python
parameters it names are printed as the command's flags (:func:`flag_of`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import signal
import sys
import threading
import warnings
from collections.abc import Sequence

from fuzzyarm import __version__
from fuzzyarm.infra.errors import FuzzyarmError, FuzzyarmWarning


def _command_modules():
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            module = importlib.import_module(f"{__name__}.{info.name}")
            if hasattr(module, "COMMAND"):
                yield module


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr (exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the full argument parser from the discovered command modules."""
    parser = _Parser(
        prog="fuzzyarm",
        description="Fuzzy-logic control of robot manipulators (SM² report, made software).",
    )
    parser.add_argument("--version", action="version", version=f"fuzzyarm {__version__}")
    groups: dict[tuple[str, ...], argparse._SubParsersAction] = {
        (): parser.add_subparsers(dest="command", metavar="COMMAND")
    }
    parsers: dict[tuple[str, ...], argparse.ArgumentParser] = {(): parser}
    for module in _command_modules():
        path = tuple(module.COMMAND)
        for depth in range(1, len(path)):
            prefix = path[:depth]
            if prefix not in parsers:
                sub = groups[prefix[:-1]].add_parser(prefix[-1], help=f"{prefix[-1]} commands")
                parsers[prefix] = sub
            if prefix not in groups:
                groups[prefix] = parsers[prefix].add_subparsers(
                    dest="_".join(prefix) + "_command", metavar="COMMAND"
                )
        leaf = groups[path[:-1]].add_parser(
            path[-1], help=module.HELP, description=module.HELP
        )
        module.register(leaf)
        flags = frozenset(s for action in leaf._actions for s in action.option_strings)
        leaf.set_defaults(_run=module.run, _flags=flags)
        parsers[path] = leaf
    return parser


FLAGS = {"kind": ("--executor",), "controllers": ("--controller",),
         "params": ("--params", "--param"), "folder": ("--copy",),
         "priority": ("--rt-priority",)}
"""Python parameters whose flag is not ``--`` + the name with dashes, with the flags to try."""


def flag_of(name: str, flags: frozenset[str]) -> str | None:
    """The flag among the command's ``flags`` that sets the Python parameter ``name``."""
    candidates = (f"--{name.replace('_', '-')}", *FLAGS.get(name, ()))
    return next((flag for flag in candidates if flag in flags), None)


_NEGATIVE_VALUE = re.compile(r"^-\.?\d[\d.eE+\-]*(,[\d.eE+\-]*)*$")


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """Let vector options take negative values in both forms: ``--q0 -2,2.2`` = ``--q0=-2,2.2``.

    argparse would read ``-2,2.2`` as an unknown option; a token that looks like a negative
    number (or comma list) right after a ``--long`` option without ``=`` is joined to it.
    """
    out: list[str] = []
    for token in argv:
        previous = out[-1] if out else ""
        if (
            _NEGATIVE_VALUE.match(token)
            and previous.startswith("--")
            and "=" not in previous
            and len(previous) > 2
        ):
            out[-1] = f"{previous}={token}"
        else:
            out.append(token)
    return out


def _terminated(signum, frame) -> None:
    from fuzzyarm.infra.files import stop

    stop()  # should the KeyboardInterrupt be swallowed on the way, nothing completes
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``fuzzyarm`` console script."""
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else argv))
    run = getattr(args, "_run", None)
    if run is None:
        parser.print_help()
        return 0 if args.command is None else 2
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminated) if main_thread else None
    try:  # a kill unwinds like Ctrl-C, so whole result folders are restored
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning(warnings.showwarning)
            code = int(run(args) or 0)
        from fuzzyarm.infra.files import stopping

        if stopping():
            raise KeyboardInterrupt  # a kill whose KeyboardInterrupt was swallowed
        return code
    except FuzzyarmError as exc:
        message = exc.spelled(lambda name: flag_of(name, args._flags))
        print(f"fuzzyarm: error: {_one_line(message)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("fuzzyarm: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `fuzzyarm ... | head`: the reader left; not an error
        sys.stdout = open(os.devnull, "w")  # keep the final flush at exit quiet
        return 0
    except OSError as exc:  # a file or folder the command was pointed at: name it, no traceback
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"fuzzyarm: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


def _show_warning(show):
    """The project's warnings as one line ``fuzzyarm: warning: …`` (others as ``show`` does)."""

    def shown(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, FuzzyarmWarning):
            print(f"fuzzyarm: warning: {_one_line(str(message))}", file=sys.stderr)
        else:
            show(message, category, filename, lineno, file, line)

    return shown


def _one_line(message: str) -> str:
    """``message`` on one line (a file's text quoted in it may hold line breaks)."""
    return " ".join(message.splitlines())


if __name__ == "__main__":
    sys.exit(main())
