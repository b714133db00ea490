"""Moved to :mod:`seacue.imu.readers` (this path re-exports it, with a DeprecationWarning)."""

from seacue._moved import warn_moved
from seacue.imu.readers import *  # noqa: F403  (the re-export is the point of this shim)
from seacue.imu.readers import __all__  # noqa: F401

warn_moved("seacue.tools.imulog", "seacue.imu.readers")
