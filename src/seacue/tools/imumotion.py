"""Moved to :mod:`seacue.imu.motion` (this path re-exports it, with a DeprecationWarning)."""

from seacue._moved import warn_moved
from seacue.imu.motion import *  # noqa: F403  (the re-export is the point of this shim)
from seacue.imu.motion import __all__  # noqa: F401

warn_moved("seacue.tools.imumotion", "seacue.imu.motion")
