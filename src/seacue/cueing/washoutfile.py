"""Where a ``[washout]`` table comes from outside a service run: a TOML file holding one (a
parameter file or the service config itself), or a preset name."""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

from seacue.config import load_toml
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.errors import ConfigError

__all__ = ["WashoutTable", "washout_table"]


class WashoutTable(NamedTuple):
    """A ``[washout]`` table (for :func:`~seacue.cueing.presets.washout_from_table`), where it
    came from (the prefix of its errors) and a name for titles."""

    table: dict[str, Any]
    where: str
    name: str


def washout_table(
    path: str | Path | None = None, preset: str | None = None, preset_from: str = "preset"
) -> WashoutTable:
    """The ``[washout]`` table of the TOML file ``path``, or else of the preset ``preset``
    (default ``"ship"``); ``preset_from`` names where the preset was given (the prefix of
    its errors, e.g. a command-line option).

    Raises
    ------
    ConfigError
        The file has no ``[washout]`` table, or the preset is unknown (listing the valid ones).
    """
    if path:
        doc = load_toml(path)
        table = doc.get("washout")
        if not isinstance(table, dict):
            raise ConfigError(f"{path}: no [washout] table")
        name = table.get("preset", "ship")
        return WashoutTable(table, f"{path}: washout", f"{path} (preset {name})")
    name = preset or "ship"
    if name not in CLASSICAL_PRESETS:
        raise ConfigError(
            f"{preset_from}: unknown preset {name!r}; valid: {', '.join(CLASSICAL_PRESETS)}"
        )
    return WashoutTable({"preset": name}, preset_from, f"preset {name}")
