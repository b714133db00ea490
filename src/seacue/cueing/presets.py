"""Named washout parameter sets and their construction from a TOML table.

A ``[washout]`` table selects the algorithm and a preset, and may override any parameter::

    [washout]
    algorithm = "classical"     # the only one so far
    preset = "ship"             # "ship" (default), "ship-classical" or "flight"

    [washout.classical]
    force_scale = [0.08, 0.08, 0.12]
    tilt_rate_limit_deg = 2.5
"""

from __future__ import annotations

from typing import Any

from seacue.config import check_keys
from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.params import FLIGHT_CLASSICAL, SHIP_ATTITUDE, SHIP_CLASSICAL, ClassicalParams
from seacue.errors import ConfigError, SeacueError

__all__ = ["CLASSICAL_PRESETS", "classical_params_from_table", "washout_from_table"]

#: Classical washout presets by name.
CLASSICAL_PRESETS: dict[str, ClassicalParams] = {
    "ship": SHIP_ATTITUDE,
    "ship-classical": SHIP_CLASSICAL,
    "flight": FLIGHT_CLASSICAL,
}


def classical_params_from_table(table: dict[str, Any], where: str = "washout") -> ClassicalParams:
    """:class:`ClassicalParams` from a ``[washout]`` table (preset plus overrides)."""
    check_keys(table, ("algorithm", "preset", "classical"), where)
    algorithm = table.get("algorithm", "classical")
    if algorithm != "classical":
        raise ConfigError(f"{where}.algorithm: {algorithm!r} is not available; valid: classical")
    name = table.get("preset", "ship")
    if name not in CLASSICAL_PRESETS:
        raise ConfigError(
            f"{where}.preset: unknown preset {name!r}; valid: {', '.join(CLASSICAL_PRESETS)}"
        )
    overrides = table.get("classical", {})
    if not isinstance(overrides, dict):
        raise ConfigError(f"{where}.classical must be a table")
    try:
        return ClassicalParams.from_dict(overrides, base=CLASSICAL_PRESETS[name])
    except (SeacueError, TypeError) as exc:
        raise ConfigError(f"{where}.classical: {exc}") from None


def washout_from_table(
    table: dict[str, Any], dt: float, where: str = "washout"
) -> ClassicalWashout:
    """A washout built from a ``[washout]`` table at sample time ``dt`` [s]."""
    return ClassicalWashout(classical_params_from_table(table, where), dt)
