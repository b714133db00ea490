"""How an IMU sits in the vehicle: named axis maps (``"FLU"``), world frames named by their
axes (``"NWU"``, ``"ENU"``), and :class:`Mounting` (an axis map and a residual misalignment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import euler_to_matrix

__all__ = ["Mounting", "axis_matrix", "mounting_matrix", "world_matrix"]


_VEHICLE = {
    "F": (1.0, 0.0, 0.0),
    "B": (-1.0, 0.0, 0.0),
    "R": (0.0, 1.0, 0.0),
    "L": (0.0, -1.0, 0.0),
    "D": (0.0, 0.0, 1.0),
    "U": (0.0, 0.0, -1.0),
}
_WORLD = {
    "N": (1.0, 0.0, 0.0),
    "S": (-1.0, 0.0, 0.0),
    "E": (0.0, 1.0, 0.0),
    "W": (0.0, -1.0, 0.0),
    "D": (0.0, 0.0, 1.0),
    "U": (0.0, 0.0, -1.0),
}


def _letters_matrix(axes: str, table: dict[str, tuple[float, float, float]], what: str):
    a = axes.upper()
    if len(a) != 3 or any(c not in table for c in a):
        raise MotionDataError(
            f"{what} must be three of the letters {''.join(table)} (directions of the x, y, z "
            f"axes), got {axes!r}"
        )
    m = np.array([table[c] for c in a], dtype=np.float64).T
    det = float(np.linalg.det(m))
    if abs(det - 1.0) > 1e-9:
        why = "repeats an axis" if abs(det) < 0.5 else "is left-handed"
        raise MotionDataError(f"{what} {axes!r} {why}; a right-handed triad is needed")
    return m


def axis_matrix(axes: str) -> FloatArray:
    """Rotation ``A`` with ``v_body = A @ v_sensor`` for a named axis map.

    ``axes`` gives the vehicle directions of the sensor's x, y, z axes, one letter each of
    F(orward), B(ack), L(eft), R(ight), U(p), D(own): ``"FRD"`` is aligned with the body,
    ``"FLU"`` is a z-up sensor with x forward (Witmotion, and ROS's body convention),
    ``"RFU"`` a phone lying screen up with its top toward the bow. Raises
    :class:`MotionDataError` for a repeated axis or a left-handed set.
    """
    return _letters_matrix(axes, _VEHICLE, "mounting axes")


def world_matrix(frame: str) -> FloatArray:
    """Rotation ``C`` with ``v_NED = C @ v_world`` for a world frame named by the directions
    of its x, y, z axes, letters of N, S, E, W, U, D (``"NWU"``, ``"ENU"``, ``"NED"``)."""
    return _letters_matrix(frame, _WORLD, "attitude frame")


@dataclass(frozen=True)
class Mounting:
    """How the sensor sits in the vehicle.

    Parameters
    ----------
    axes : str
        Named axis map (see :func:`axis_matrix`), e.g. ``"FLU"`` or ``"FRD"``.
    euler : tuple of float
        A further rotation ``(roll, pitch, yaw)`` [rad], Euler ZYX, of the sensor's nominal
        frame (after the axis map) relative to the body frame: the residual misalignment of a
        sensor mounted a little off the hull's axes (``(0, 0, 0)`` when aligned).

    The sensor-to-body rotation is ``M = R(euler) @ A(axes)``: ``v_body = M @ v_sensor``.
    """

    axes: str = "FRD"
    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        axis_matrix(self.axes)
        e = tuple(float(v) for v in self.euler)
        if len(e) != 3 or not all(math.isfinite(v) for v in e):
            raise MotionDataError(f"mounting euler must be 3 finite angles [rad], got {e}")
        object.__setattr__(self, "euler", e)

    @property
    def matrix(self) -> FloatArray:
        """``M`` with ``v_body = M @ v_sensor``."""
        return euler_to_matrix(np.array(self.euler)) @ axis_matrix(self.axes)


def mounting_matrix(mounting: Any) -> FloatArray:
    """``M`` with ``v_body = M @ v_sensor`` for a :class:`Mounting`, an axis map (``"FLU"``),
    Euler angles ``(roll, pitch, yaw)`` [rad] or a 3x3 rotation; raises
    :class:`MotionDataError` for anything else."""
    if isinstance(mounting, Mounting):
        return mounting.matrix
    if isinstance(mounting, str):
        return axis_matrix(mounting)
    m = np.asarray(mounting, dtype=np.float64)
    if m.shape == (3,):
        return Mounting("FRD", tuple(m.tolist())).matrix
    if m.shape == (3, 3):
        if not np.allclose(m @ m.T, np.eye(3), atol=1e-6) or np.linalg.det(m) < 0.0:
            raise MotionDataError("a mounting matrix must be a rotation (orthonormal, det +1)")
        return m
    raise MotionDataError(
        "mounting must be an axis map such as 'FLU', a Mounting, Euler angles (roll, pitch, "
        f"yaw) [rad] or a 3x3 rotation, got {mounting!r}"
    )
