"""Export a controller as C99 (``c99``: double; ``c99-fixed``: integer Q-formats).

``export_controller(ctl, "c99-fixed", bits=16)`` gives an :class:`Export` — the text of
``NAME.h``, ``NAME.c`` and ``NAME_main.c``, the strategy and, per output, the bound on the
difference from the engine (output units; 0 where the floating form is exact) — and
``Export.write(folder)`` writes the files.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from fuzzyarm.deploy.c_code import fixed_source, float_source
from fuzzyarm.deploy.driver import driver_source
from fuzzyarm.deploy.fixed import FixedTable, fixed_table
from fuzzyarm.deploy.table import ExportTable, check_name, default_name, export_table
from fuzzyarm.infra.errors import InputError

TARGETS = ("c99", "c99-fixed")


@dataclass(frozen=True, eq=False)
class Export:
    """Generated C of one controller: ``files`` (file name → text), ``name``, ``target``,
    ``table`` (and ``fixed`` for c99-fixed), ``max_error_bound`` per output [output units]."""

    name: str
    target: str
    table: ExportTable
    fixed: FixedTable | None
    files: dict[str, str] = field(default_factory=dict)

    @property
    def strategy(self) -> str:
        """Always ``"table"`` (exact multilinear or lookup; see the header comment)."""
        return "table"

    @property
    def max_error_bound(self) -> dict[str, float]:
        """Per output: the stated bound on |C − engine| (fixed: proven + any lookup error)."""
        return dict(self.fixed.bound) if self.fixed else self.table.table_error

    def write(self, folder: str | Path) -> list[Path]:
        """Write the files into ``folder`` (created); InputError if it cannot be written."""
        from fuzzyarm.infra.files import atomic_write

        folder = Path(folder)
        paths = []
        try:
            folder.mkdir(parents=True, exist_ok=True)
            for file, text in self.files.items():
                paths.append(atomic_write(folder / file, text))
        except OSError as exc:
            raise InputError(f"`out` {folder}: cannot write there "
                             f"({exc.strerror or exc})") from None
        return paths

    def summary(self, paths: list[Path] | None = None) -> dict:
        """The ``--json`` object: files, strategy, max_error_bound (and details)."""
        return {"files": [str(p) for p in (paths or self.files)], "strategy": self.strategy,
                "max_error_bound": self.max_error_bound, "exact": self.table.exact,
                "target": self.target, "bits": self.fixed.bits if self.fixed else None}


def export_controller(controller, target: str = "c99", name: str | None = None,
                      bits: int = 16, resolution: int = 201, lookup: bool = False) -> Export:
    """Generate the C files of ``controller`` for ``target`` (``TARGETS``).

    ``name``: C prefix and file stem (default: the controller's name as an identifier);
    ``bits``: word length of c99-fixed (8, 16 or 32); ``resolution``: lookup points per input
    for a controller the engine cannot compile exactly (or, with ``lookup``, for any: see
    :func:`~fuzzyarm.deploy.table.export_table`).
    """
    if target not in TARGETS:
        raise InputError(f"`target` {target!r}: valid targets are {', '.join(TARGETS)}")
    name = check_name(name) if name is not None else default_name(controller.name)
    table = export_table(controller, resolution, lookup)
    return from_table(table, target, name, bits)


def from_table(table: ExportTable, target: str, name: str, bits: int = 16) -> Export:
    """The Export of an already compiled table (see :func:`export_controller`)."""
    if target == "c99":
        header, source = float_source(table, name)
        fixed = None
    else:
        fixed = fixed_table(table, bits)
        header, source = fixed_source(fixed, name)
    files = {f"{name}.h": header, f"{name}.c": source,
             f"{name}_main.c": driver_source(table, name, fixed.bits if fixed else None)}
    return Export(name, target, table, fixed, files)
