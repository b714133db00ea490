"""Named classical washout parameter sets and the classical part of a ``[washout]`` table.

A ``[washout]`` table selects the algorithm and a preset, and may override any parameter::

    [washout]
    algorithm = "classical"     # "classical" (default), "optimal" or "mpc"
    preset = "ship"             # "ship" (default), "ship-classical" or "flight"

    [washout.classical]
    force_scale = [0.08, 0.08, 0.12]
    tilt_rate_limit_deg = 2.5

The whole table, with ``[washout.optimal]`` and ``[washout.mpc]``, and the washout it
selects: :mod:`seacue.cueing.choice`. This module holds only what the classical set needs
(the model-predictive washout reads :data:`CLASSICAL_PRESETS` for its fallback).
"""

from __future__ import annotations

from typing import Any

from seacue.config import check_keys
from seacue.cueing.params import FLIGHT_CLASSICAL, SHIP_ATTITUDE, SHIP_CLASSICAL, ClassicalParams
from seacue.errors import ConfigError, SeacueError

__all__ = ["ALGORITHMS", "CLASSICAL_PRESETS", "TABLE_KEYS", "classical_params_from_table"]

#: Classical washout presets by name.
CLASSICAL_PRESETS: dict[str, ClassicalParams] = {
    "ship": SHIP_ATTITUDE,
    "ship-classical": SHIP_CLASSICAL,
    "flight": FLIGHT_CLASSICAL,
}

#: The washout algorithms ``[washout] algorithm`` selects.
ALGORITHMS = ("classical", "optimal", "mpc")

#: The keys of a ``[washout]`` table.
TABLE_KEYS = ("algorithm", "preset", *ALGORITHMS)


def check_algorithm(algorithm: Any, where: str = "washout") -> str:
    """``algorithm`` if it is one of :data:`ALGORITHMS`; else a ConfigError naming
    ``WHERE.algorithm`` and the valid ones."""
    if not isinstance(algorithm, str) or algorithm not in ALGORITHMS:
        raise ConfigError(f"{where}.algorithm: {algorithm!r} is not one of {', '.join(ALGORITHMS)}")
    return algorithm


def preset_name(table: dict[str, Any], where: str = "washout") -> str:
    """The table's classical ``preset`` (default ``"ship"``), checked."""
    name = table.get("preset", "ship")
    if not isinstance(name, str) or name not in CLASSICAL_PRESETS:
        raise ConfigError(
            f"{where}.preset: unknown preset {name!r}; valid: {', '.join(CLASSICAL_PRESETS)}"
        )
    return name


def classical_params_from_table(table: dict[str, Any], where: str = "washout") -> ClassicalParams:
    """:class:`ClassicalParams` from a ``[washout]`` table (preset plus ``[washout.classical]``),
    whatever algorithm it selects (the classical set is also the model-predictive washout's
    fallback). The keys of the table and its ``algorithm`` and ``preset`` are checked; the
    other algorithms' sub-tables are read by
    :func:`seacue.cueing.choice.washout_choice_from_table`."""
    if not isinstance(table, dict):
        raise ConfigError(f"{where} must be a table")
    check_keys(table, TABLE_KEYS, where)
    check_algorithm(table.get("algorithm", "classical"), where)
    name = preset_name(table, where)
    overrides = table.get("classical", {})
    if not isinstance(overrides, dict):
        raise ConfigError(f"{where}.classical must be a table")
    try:
        return ClassicalParams.from_dict(overrides, base=CLASSICAL_PRESETS[name])
    except (SeacueError, TypeError) as exc:
        raise ConfigError(f"{where}.classical: {exc}") from None
