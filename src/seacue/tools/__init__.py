"""Offline jobs: evaluation of a washout on a motion, plots and reports (later tuning,
correlation, validation and drift).

The IMU readers moved to :mod:`seacue.imu`; ``seacue.tools.read_imu_log`` and the other IMU
names still resolve here, with a :class:`DeprecationWarning`.
"""

from __future__ import annotations

from typing import Any

from seacue._moved import moved_attribute

__all__: list[str] = []

_IMU_NAMES = ("FORMATS", "ImuLog", "Mounting", "imu_info", "read_imu_log", "to_vehicle_motion")


def __getattr__(name: str) -> Any:
    if name in _IMU_NAMES:
        return moved_attribute("seacue.tools", name, "seacue.imu")
    raise AttributeError(f"module 'seacue.tools' has no attribute {name!r}")
