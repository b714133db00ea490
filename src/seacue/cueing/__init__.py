"""Washout (motion cueing) algorithms: vehicle motion in, platform pose out.

- :class:`ClassicalWashout` with :class:`ClassicalParams` (Reid & Nahon structure, with an
  attitude channel for ship motion) and the named sets :data:`SHIP_ATTITUDE` (the default),
  :data:`SHIP_CLASSICAL` and :data:`FLIGHT_CLASSICAL`.
- :class:`OptimalWashout` with :class:`OptimalParams`: the LQ optimal washout (Sivan,
  Ish-Shalom & Huang 1982; Reid & Nahon 1985), linear filters per channel pair designed from
  the vestibular models.
- :class:`MPCWashout` with :class:`MPCParams`: the model-predictive washout (a QP per sample
  over the vestibular models and the platform's kinematics, with workspace and actuator-length
  constraints, wave preview, and a classical fallback).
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
from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.cueing.optimal import OptimalParams, OptimalWashout
from seacue.filters import ContinuousFilter, FilterBank

__all__ = [
    "FLIGHT_CLASSICAL",
    "SHIP_ATTITUDE",
    "SHIP_CLASSICAL",
    "ClassicalParams",
    "ClassicalWashout",
    "ContinuousFilter",
    "FilterBank",
    "MPCParams",
    "MPCWashout",
    "OptimalParams",
    "OptimalWashout",
]
