"""Built-in sea states for demos, evaluation and tuning.

Three named JONSWAP seas (gamma 3.3, cos-2s spreading s = 10), chosen to span what a bridge
simulator trains in: ``calm`` (Hs 1.0 m, Tp 7 s, Douglas sea state 3), ``moderate`` (Hs 3.0 m,
Tp 9.5 s, sea state 5) and ``rough`` (Hs 6.0 m, Tp 12 s, sea state 6-7). The Hs-Tp pairs sit
inside the 3.6 <= Tp / sqrt(Hs) <= 5 band of DNV-RP-C205 for which JONSWAP with gamma 3.3 is
the recommended form (calm sits just above it, at 7.0).
"""

from __future__ import annotations

from dataclasses import dataclass

from seacue.errors import SeacueError

__all__ = ["SEA_STATES", "SeaState", "sea_state"]


@dataclass(frozen=True)
class SeaState:
    """A named sea: significant height ``hs`` [m], peak period ``tp`` [s], ``gamma`` [-],
    cos-2s spreading exponent ``spreading_s`` [-] (``None`` for long-crested)."""

    name: str
    hs: float
    tp: float
    gamma: float = 3.3
    spreading_s: float | None = 10.0


SEA_STATES: dict[str, SeaState] = {
    s.name: s
    for s in (
        SeaState("calm", 1.0, 7.0),
        SeaState("moderate", 3.0, 9.5),
        SeaState("rough", 6.0, 12.0),
    )
}


def sea_state(name: str) -> SeaState:
    """The built-in sea state ``name``; raises naming the valid ones."""
    try:
        return SEA_STATES[name]
    except KeyError:
        raise SeacueError(
            f"unknown sea state {name!r}; built-in: {', '.join(SEA_STATES)}"
        ) from None
