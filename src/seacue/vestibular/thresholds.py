"""Perception thresholds: the smallest specific force and angular velocity a person notices.

Named sets (specific force x / y / z [m/s^2], angular velocity roll / pitch / yaw [deg/s]):

- :data:`REID_NAHON_1985`: 0.17 / 0.17 / 0.28 m/s^2, 3.0 / 3.6 / 2.6 deg/s (the values used in
  Reid & Nahon's washout work, UTIAS Report 296, 1985). The default.
- :data:`BENSON_1986_1989`: 0.063 / 0.057 / 0.154 m/s^2 and 2.04 / 2.07 / 1.5 deg/s, the
  whole-body linear (1986) and angular (1989) detection thresholds of A. J. Benson and
  co-workers, *Aviation, Space, and Environmental Medicine* 57 (1986) and 60 (1989).

:func:`dead_band` applies a threshold to a perceived signal: values inside the band become zero
and the rest is shifted toward zero by the threshold, so the result is continuous.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import SeacueError

__all__ = ["BENSON_1986_1989", "REID_NAHON_1985", "THRESHOLDS", "Thresholds", "dead_band"]


@dataclass(frozen=True)
class Thresholds:
    """Perception thresholds.

    Parameters
    ----------
    specific_force : (float, float, float)
        x, y, z [m/s^2].
    angular_velocity_deg : (float, float, float)
        roll, pitch, yaw [deg/s].
    """

    specific_force: tuple[float, float, float]
    angular_velocity_deg: tuple[float, float, float]

    def __post_init__(self) -> None:
        for name in ("specific_force", "angular_velocity_deg"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3 or not all(math.isfinite(x) and x >= 0.0 for x in v):
                raise SeacueError(f"thresholds {name} must be three values >= 0, got {v}")
            object.__setattr__(self, name, v)

    @property
    def angular_velocity(self) -> FloatArray:
        """Angular-velocity thresholds [rad/s]."""
        return np.radians(np.array(self.angular_velocity_deg))


REID_NAHON_1985 = Thresholds((0.17, 0.17, 0.28), (3.0, 3.6, 2.6))
BENSON_1986_1989 = Thresholds((0.063, 0.057, 0.154), (2.04, 2.07, 1.5))
#: The named sets by name.
THRESHOLDS = {"reid-nahon-1985": REID_NAHON_1985, "benson-1986-1989": BENSON_1986_1989}


def dead_band(x: ArrayLike, threshold: ArrayLike) -> FloatArray:
    """``sign(x) max(|x| - threshold, 0)``, broadcast over the last axis."""
    a = np.asarray(x, dtype=np.float64)
    th = np.asarray(threshold, dtype=np.float64)
    return np.sign(a) * np.maximum(np.abs(a) - th, 0.0)
