"""Project exceptions: every error a user can cause is a ``FuzzyarmError``.

The CLI prints these as one clear line (no traceback) and exits with status 2.
"""

from __future__ import annotations


class FuzzyarmError(Exception):
    """Base class for errors caused by user input (files, options, values)."""


class DefinitionError(FuzzyarmError, ValueError):
    """An invalid controller, robot or trajectory definition (names what and where)."""


class InputError(FuzzyarmError, ValueError):
    """An invalid runtime input: NaN/inf, out of range with policy 'raise', wrong names."""


class ParseError(FuzzyarmError, ValueError):
    """A malformed file; carries the file name, 1-based line and column."""

    def __init__(self, message: str, file: str = "<string>", line: int = 0, column: int = 0):
        self.file, self.line, self.column, self.reason = file, line, column, message
        super().__init__(f"{file}:{line}:{column}: {message}")
