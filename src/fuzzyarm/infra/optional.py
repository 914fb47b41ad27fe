"""Optional dependencies: one way to import them, one message when they are missing."""

from __future__ import annotations

import importlib
from types import ModuleType

from fuzzyarm.infra.errors import InputError


def available(module: str) -> bool:
    """True when ``module`` (and what it imports) can be imported."""
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True


def require(module: str, extra: str, purpose: str) -> ModuleType:
    """Import optional ``module`` for ``purpose``, or raise an :class:`InputError` naming
    the extra that installs it: "<purpose> needs the optional dependency '<module>'
    (pip install 'fuzzyarm[<extra>]')"."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise InputError(f"{purpose} needs the optional dependency '{module.split('.')[0]}' "
                         f"(pip install 'fuzzyarm[{extra}]')") from None
