"""The samples of one IMU log (:class:`ImuLog`, in SI units and the sensor's own axes) and the
small helpers every reader shares.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError, SeacueError
from seacue.frames import euler_from_matrix

__all__ = [
    "AXIS_LETTERS_WORLD",
    "ImuLog",
    "MissingDependencyError",
    "check_rate",
    "euler_from_quat",
]


#: Frame names accepted for ``ImuLog.attitude_frame`` and ``sensor_axes``: three letters, the
#: world (N S E W U D) or vehicle (F B L R U D) directions of the x, y, z axes.
AXIS_LETTERS_WORLD = "NSEWUD"


class MissingDependencyError(SeacueError, ImportError):
    """An optional package needed for this input is not installed (the message names it)."""


@dataclass(frozen=True)
class ImuLog:
    """Samples of one IMU log, in SI units and in the sensor's own axes.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time [s], strictly increasing (relative to the log's first sample unless the format
        gives a time origin; ``start_time`` holds the wall-clock time of ``t = 0`` when known).
    acc : array_like, shape (n, 3)
        Accelerometer output [m/s^2] in sensor axes, as the sensor reports it: specific force,
        so a sensor at rest with an axis pointing up reads about +9.81 on that axis. NaN where
        the log has no value; all NaN when it has no accelerometer (``has_acc`` is False).
    gyro : array_like, shape (n, 3)
        Angular velocity [rad/s] in sensor axes. NaN where missing.
    euler : array_like, shape (n, 3)
        The sensor's attitude as ``(roll, pitch, yaw)`` [rad], Euler ZYX of the sensor axes
        relative to the world frame ``attitude_frame``. NaN where missing.
    format : str
        The format name (a key of :data:`seacue.imu.readers.FORMATS`).
    source : str
        The file it was read from.
    attitude_frame : str
        World frame of ``euler``, three letters for the directions of its x, y, z axes:
        ``"NWU"`` (z up, x toward the yaw reference; Witmotion), ``"NED"`` (PX4, the vessel
        captures, seacue), ``"ENU"`` (Xsens default). Used by ``to_vehicle_motion``.
    device : str or None
        The device the samples came from, when the log names it.
    start_time : datetime or None
        Wall-clock time of ``t = 0`` (naive, in the sensor's clock), when the log has one.
    extra : mapping of str to ndarray
        Further per-sample series with their leading axis of length n: ``"speed"`` (n,) [m/s]
        (speed over ground, vessel captures), ``"quat"`` (n, 4) ``(w, x, y, z)`` [-],
        ``"mag"`` (n, 3) [raw counts or the log's unit], ``"temperature"`` (n,) [degC].
    stats : mapping of str to int, float or str
        Reader counters: frames read and rejected, bytes skipped, rows read, how the
        timestamps were made (``"time_source"``), and so on;
        :func:`~seacue.imu.readers.imu_info` prints them.

    Raises
    ------
    MotionDataError
        On a wrong shape or a time vector that is not finite and strictly increasing.
    """

    t: FloatArray
    acc: FloatArray
    gyro: FloatArray
    euler: FloatArray
    format: str
    source: str = ""
    attitude_frame: str = "NWU"
    device: str | None = None
    start_time: datetime | None = None
    extra: Mapping[str, FloatArray] = field(default_factory=dict)
    stats: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64)
        where = f"{self.source}: " if self.source else ""
        if t.ndim != 1 or t.size == 0:
            raise MotionDataError(f"{where}t must have shape (n,) with n >= 1, got {t.shape}")
        if not np.all(np.isfinite(t)):
            i = int(np.flatnonzero(~np.isfinite(t))[0])
            raise MotionDataError(f"{where}t must be finite, got {t[i]} at sample {i}")
        d = np.diff(t)
        if np.any(d <= 0.0):
            i = int(np.flatnonzero(d <= 0.0)[0])
            raise MotionDataError(
                f"{where}time must strictly increase, got {float(t[i])!r} then "
                f"{float(t[i + 1])!r} s at sample {i + 1}"
            )
        n = t.size
        t.setflags(write=False)
        object.__setattr__(self, "t", t)
        for name in ("acc", "gyro", "euler"):
            a = np.array(getattr(self, name), dtype=np.float64)
            if a.shape != (n, 3):
                raise MotionDataError(f"{where}{name} must have shape ({n}, 3), got {a.shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        extra = {}
        for k, v in self.extra.items():
            a = np.array(v, dtype=np.float64)
            if a.ndim == 0 or a.shape[0] != n:
                raise MotionDataError(f"{where}extra[{k!r}] must have {n} rows, got {a.shape}")
            a.setflags(write=False)
            extra[k] = a
        object.__setattr__(self, "extra", extra)
        object.__setattr__(self, "stats", dict(self.stats))
        frame = self.attitude_frame.upper()
        if len(frame) != 3 or any(c not in AXIS_LETTERS_WORLD for c in frame):
            raise MotionDataError(
                f"{where}attitude_frame must be three of the letters {AXIS_LETTERS_WORLD}, "
                f"got {self.attitude_frame!r}"
            )
        object.__setattr__(self, "attitude_frame", frame)

    def __len__(self) -> int:
        return int(self.t.size)

    @property
    def has_acc(self) -> bool:
        """True if any accelerometer value is present (False for the vessel captures)."""
        return bool(np.isfinite(self.acc).any())

    @property
    def has_gyro(self) -> bool:
        """True if any angular-rate value is present."""
        return bool(np.isfinite(self.gyro).any())

    @property
    def has_euler(self) -> bool:
        """True if any attitude value is present."""
        return bool(np.isfinite(self.euler).any())

    @property
    def speed(self) -> FloatArray | None:
        """Speed [m/s] per sample if the log has one (``extra["speed"]``), else None."""
        return self.extra.get("speed")

    @property
    def duration(self) -> float:
        """``t[-1] - t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def rate_hz(self) -> float:
        """Median sample rate [Hz] (``nan`` for a single sample)."""
        return float(1.0 / np.median(np.diff(self.t))) if self.t.size > 1 else float("nan")


def euler_from_quat(q: FloatArray) -> FloatArray:
    """Euler ZYX ``(roll, pitch, yaw)`` [rad] of unit quaternions ``(w, x, y, z)``, (n, 4).

    Rows are normalised first; NaN rows give NaN.
    """
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = (q[..., i] for i in range(4))
    r = np.empty((*q.shape[:-1], 3, 3))
    r[..., 0, 0] = 1 - 2 * (y * y + z * z)
    r[..., 0, 1] = 2 * (x * y - w * z)
    r[..., 0, 2] = 2 * (x * z + w * y)
    r[..., 1, 0] = 2 * (x * y + w * z)
    r[..., 1, 1] = 1 - 2 * (x * x + z * z)
    r[..., 1, 2] = 2 * (y * z - w * x)
    r[..., 2, 0] = 2 * (x * z - w * y)
    r[..., 2, 1] = 2 * (y * z + w * x)
    r[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return euler_from_matrix(r)


def check_rate(rate: float, path: str | Path) -> float:
    """``rate`` [Hz] as a float; raises :class:`MotionDataError` unless finite and > 0."""
    if not (isinstance(rate, int | float) and math.isfinite(rate) and rate > 0.0):
        raise MotionDataError(f"{path}: rate_hz must be a positive number, got {rate!r}")
    return float(rate)
