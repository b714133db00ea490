"""Public names that moved: the old path keeps working for a while, with a warning.

:func:`moved_attribute` serves a module-level ``__getattr__`` at the old place; a shim module
at an old path calls :func:`warn_moved` once at import and re-exports the new module's names.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

__all__ = ["moved_attribute", "warn_moved"]


def warn_moved(old: str, new: str, stacklevel: int = 3) -> None:
    """Warn that ``old`` is now ``new`` (a :class:`DeprecationWarning`)."""
    warnings.warn(
        f"{old} moved to {new}; the old name will be removed in a later release",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


def moved_attribute(old_module: str, name: str, new_module: str) -> Any:
    """``name`` from ``new_module``, with a warning that ``old_module.name`` moved there."""
    warn_moved(f"{old_module}.{name}", f"{new_module}.{name}", stacklevel=4)
    return getattr(importlib.import_module(new_module), name)
