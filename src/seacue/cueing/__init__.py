"""Washout (motion cueing) algorithms: vehicle motion in, platform pose out.

- :class:`ClassicalWashout` with :class:`ClassicalParams` (Reid & Nahon structure, with an
  attitude channel for ship motion) and the named sets :data:`SHIP_ATTITUDE` (the default),
  :data:`SHIP_CLASSICAL` and :data:`FLIGHT_CLASSICAL`.
- :mod:`seacue.filters`: the discrete filter blocks they are built from.
- :mod:`seacue.tools.evaluate`: perceived error and workspace use of a washout on a motion.
"""

from seacue.cueing.classical import (
    FLIGHT_CLASSICAL,
    SHIP_ATTITUDE,
    SHIP_CLASSICAL,
    ClassicalParams,
    ClassicalWashout,
)
from seacue.filters import ContinuousFilter, FilterBank

__all__ = [
    "FLIGHT_CLASSICAL",
    "SHIP_ATTITUDE",
    "SHIP_CLASSICAL",
    "ClassicalParams",
    "ClassicalWashout",
    "ContinuousFilter",
    "FilterBank",
]
