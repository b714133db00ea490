"""The mechanism: Stewart geometry and kinematics, workspace limits, rotary rigs, and the limit
chain (pose limiter, inverse kinematics, rate limiter, last gate). The rig protocols and
transports are in :mod:`seacue.link`, the mock rigs in :mod:`seacue.rigsim`.

(Inside this package, use ``sys.platform`` rather than the standard-library ``platform``
module.)
"""

from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import (
    condition_number,
    forward_kinematics,
    inverse_kinematics,
    length_jacobian,
)
from seacue.platform.workspace import ActuatorRateLimiter, JointLimits, Workspace

__all__ = [
    "ActuatorRateLimiter",
    "JointLimits",
    "StewartGeometry",
    "Workspace",
    "condition_number",
    "forward_kinematics",
    "inverse_kinematics",
    "length_jacobian",
]
