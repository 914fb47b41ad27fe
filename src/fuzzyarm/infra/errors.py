"""Project exceptions: every error a user can cause is a ``FuzzyarmError``.

A message names the Python parameters (arguments, fields) it is about in backquotes, the one
at fault first: ``"`port` must be 1 … 65535, got 0"``. A front end spells them its own way
with :meth:`FuzzyarmError.spelled`: the CLI prints such errors as one line naming its flags
(``--port must be 1 … 65535, got 0``), no traceback, and exits with status 2.
"""

from __future__ import annotations

import os
import re
import sys
import warnings
from collections.abc import Callable

_NAMED = re.compile(r"`([A-Za-z_][A-Za-z0-9_]*)`")


class FuzzyarmError(Exception):
    """Base class for errors caused by user input (files, options, values)."""

    @property
    def parameters(self) -> tuple[str, ...]:
        """The parameters the message names (in backquotes), in order, each once."""
        return tuple(dict.fromkeys(_NAMED.findall(str(self))))

    @property
    def parameter(self) -> str | None:
        """The parameter at fault (the first one named), if any."""
        return next(iter(self.parameters), None)

    def spelled(self, spell: Callable[[str], str | None]) -> str:
        """The message with each named parameter written ``spell(name)`` (None: unchanged)."""
        names = set(self.parameters)
        return _NAMED.sub(lambda m: (spell(m[1]) if m[1] in names else None) or m[0],
                          str(self))


class DefinitionError(FuzzyarmError, ValueError):
    """An invalid controller, robot or trajectory definition (names what and where)."""


class InputError(FuzzyarmError, ValueError):
    """An invalid runtime input: NaN/inf, out of range with policy 'raise', wrong names."""


class ParseError(FuzzyarmError, ValueError):
    """A malformed file; carries the file name, 1-based line and column. It names no
    parameter (backquotes in it quote the file)."""

    parameters = ()

    def __init__(self, message: str, file: str = "<string>", line: int = 0, column: int = 0):
        self.file, self.line, self.column, self.reason = file, line, column, message
        super().__init__(f"{file}:{line}:{column}: {message}")


class FuzzyarmWarning(UserWarning):
    """Base class of the project's warnings (something was done on the user's behalf)."""


class FileWarning(FuzzyarmWarning):
    """A file was read with a repair the format's own tools make too (a repeated term kept
    last, a duplicate name made unique …); the message names the file, line and column."""


class EvaluationWarning(FuzzyarmWarning):
    """An evaluation diagnostic (``Controller.diagnostics="warning"``, MATLAB's ``evalfis``
    messages): an input outside its range, or no rule fired for an output."""


_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # …/fuzzyarm


def warn(message: str, category: type[Warning]) -> None:
    """Issue warning ``message``, attributed to the first caller outside the package (the
    user's line, whatever path through the package led here)."""
    frame, level = sys._getframe(1), 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level + 1)
