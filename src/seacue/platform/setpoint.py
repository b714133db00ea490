"""The setpoint: what the rig should do now, a pose and the actuator lengths that match it.

Made by the limit chain (:class:`seacue.platform.chain.LimitChain`) and carried by the rig
link (:mod:`seacue.link.codec`, which re-exports it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import ProtocolError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import inverse_kinematics

__all__ = ["Setpoint"]


@dataclass(frozen=True)
class Setpoint:
    """What the rig should do now.

    Parameters
    ----------
    pose : array_like, shape (6,)
        ``[x, y, z, roll, pitch, yaw]`` relative to neutral [m, rad], FRD, heave down.
    lengths : array_like, shape (6,)
        The matching joint-to-joint actuator lengths [m] (from inverse kinematics).
    """

    pose: FloatArray
    lengths: FloatArray

    def __post_init__(self) -> None:
        for name in ("pose", "lengths"):
            a = np.array(getattr(self, name), dtype=np.float64)
            if a.shape != (6,):
                raise ProtocolError(f"setpoint {name} must have shape (6,), got {a.shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @classmethod
    def from_pose(cls, geometry: StewartGeometry, pose: ArrayLike) -> Setpoint:
        """A setpoint with lengths by inverse kinematics."""
        q = np.asarray(pose, dtype=np.float64)
        return cls(q, inverse_kinematics(geometry, q))

    @classmethod
    def neutral(cls, geometry: StewartGeometry) -> Setpoint:
        """The neutral pose and home lengths."""
        return cls(np.zeros(6), geometry.home_lengths)

    @property
    def finite(self) -> bool:
        """True if every value is finite."""
        return bool(np.all(np.isfinite(self.pose)) and np.all(np.isfinite(self.lengths)))
