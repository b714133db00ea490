"""PX4 ULog files through the optional package pyulog (``pip install 'seacue[ulog]'``).

Topics: ``sensor_combined`` (``timestamp`` [us], ``gyro_rad[0..2]`` [rad/s],
``accelerometer_m_s2[0..2]`` [m/s^2], ``accelerometer_timestamp_relative`` [us]) gives the
samples; ``vehicle_attitude`` (``timestamp``, ``q[0..3]`` = w, x, y, z, body FRD to NED) is
interpolated onto them when present. PX4's body frame is FRD, so ``attitude_frame`` is NED.

References
----------
PX4 Autopilot, *ULog file format* and the ``sensor_combined`` / ``vehicle_attitude`` message
definitions; PX4, *pyulog* (the ``ULog(...).get_dataset(name).data`` API).
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

import numpy as np

from seacue.errors import MotionDataError
from seacue.imu.log import ImuLog, MissingDependencyError, euler_from_quat

__all__ = ["read_ulog"]

#: ``accelerometer_timestamp_relative`` value PX4 writes when the accelerometer sample is
#: invalid (``sensor_combined_s::RELATIVE_TIMESTAMP_INVALID``).
RELATIVE_TIMESTAMP_INVALID = 0x7FFFFFFF


def _pyulog() -> Any:
    try:
        return importlib.import_module("pyulog")
    except ImportError:
        raise MissingDependencyError(
            "reading PX4 ULog files needs the optional package pyulog, which is not "
            "installed: pip install 'seacue[ulog]' (or pip install pyulog)"
        ) from None


def _dataset(ulog: Any, name: str, instance: int) -> dict[str, np.ndarray] | None:
    try:
        return ulog.get_dataset(name, instance).data
    except (IndexError, KeyError, ValueError, StopIteration):
        return None


def read_ulog(path: str | Path, instance: int = 0) -> ImuLog:
    """Read ``sensor_combined`` (and ``vehicle_attitude`` if logged) from a PX4 ULog file.

    Parameters
    ----------
    path : str or Path
        The ``.ulg`` file.
    instance : int
        Multi-instance index of the topics (0 for the first).

    Returns
    -------
    ImuLog
        ``t`` from ``sensor_combined.timestamp`` relative to its first sample [s]; ``acc``
        NaN where ``accelerometer_timestamp_relative`` marks the sample invalid; ``euler``
        from ``vehicle_attitude.q`` interpolated (component-wise, sign-aligned, normalised)
        onto ``t`` and NaN outside the attitude topic's time span.

    Raises
    ------
    MissingDependencyError
        If pyulog is not installed.
    MotionDataError
        If the file cannot be parsed or has no ``sensor_combined`` topic.
    """
    mod = _pyulog()
    p = Path(path)
    try:
        ulog = mod.ULog(str(p), ["sensor_combined", "vehicle_attitude"])
    except Exception as exc:  # pyulog raises plain exceptions on corrupt files
        raise MotionDataError(f"{p}: not a readable ULog file: {exc}") from None
    sc = _dataset(ulog, "sensor_combined", instance)
    if sc is None:
        raise MotionDataError(f"{p}: no sensor_combined topic (instance {instance})")
    try:
        ts = np.asarray(sc["timestamp"], dtype=np.float64)
        gyro = np.column_stack([sc[f"gyro_rad[{i}]"] for i in range(3)]).astype(np.float64)
        acc = np.column_stack([sc[f"accelerometer_m_s2[{i}]"] for i in range(3)])
    except KeyError as exc:
        raise MotionDataError(f"{p}: sensor_combined has no field {exc}") from None
    acc = acc.astype(np.float64)
    rel = sc.get("accelerometer_timestamp_relative")
    invalid = 0
    if rel is not None:
        bad = np.asarray(rel) == RELATIVE_TIMESTAMP_INVALID
        acc[bad] = np.nan
        invalid = int(bad.sum())
    t = (ts - ts[0]) * 1e-6
    euler = np.full((t.size, 3), np.nan)
    att = _dataset(ulog, "vehicle_attitude", instance)
    if att is not None:
        ta = (np.asarray(att["timestamp"], dtype=np.float64) - ts[0]) * 1e-6
        q = np.column_stack([att[f"q[{i}]"] for i in range(4)]).astype(np.float64)
        # Make consecutive quaternions the same hemisphere before interpolating.
        flip = np.cumprod(np.where(np.sum(q[1:] * q[:-1], axis=1) < 0.0, -1.0, 1.0))
        q[1:] *= flip[:, None]
        qi = np.column_stack(
            [np.interp(t, ta, q[:, k], left=np.nan, right=np.nan) for k in range(4)]
        )
        euler = euler_from_quat(qi)
    return ImuLog(
        t,
        acc,
        gyro,
        euler,
        "ulog",
        str(p),
        attitude_frame="NED",
        stats={
            "rows": int(t.size),
            "invalid_acc_samples": invalid,
            "attitude": att is not None,
            "time_source": "sensor_combined.timestamp",
        },
    )
