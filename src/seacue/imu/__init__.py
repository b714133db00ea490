"""IMU and motion-sensor logs: readers and the conversion to vehicle motion.

:func:`read_imu_log` reads Witmotion (binary frames and text logs), phyphox, Xsens, PX4 ULog,
the real-vessel captures and seacue CSVs into an :class:`ImuLog` in the sensor's axes;
:func:`to_vehicle_motion` turns one into a :class:`seacue.motion.VehicleMotion`
(:class:`Mounting` says how the sensor sits). Importing this package loads numpy and scipy only
when these names are first used.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "FORMATS",
    "ImuLog",
    "Mounting",
    "imu_info",
    "read_imu_log",
    "to_vehicle_motion",
    "to_vehicle_motion_with_report",
]

_WHERE = {
    "FORMATS": "seacue.imu.readers",
    "ImuLog": "seacue.imu.readers",
    "imu_info": "seacue.imu.readers",
    "read_imu_log": "seacue.imu.readers",
    "Mounting": "seacue.imu.motion",
    "to_vehicle_motion": "seacue.imu.motion",
    "to_vehicle_motion_with_report": "seacue.imu.motion",
}


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module 'seacue.imu' has no attribute {name!r}")
