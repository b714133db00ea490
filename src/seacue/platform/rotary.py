"""Rotary-servo Stewart platforms (horn and rod), the kind hobby and DIY rigs use.

Each actuator is a servo whose horn, of length ``a``, turns about a horizontal shaft at the
base joint ``b_i``; a rod of fixed length ``s`` joins the horn's end to the platform joint
``p_i``. The horn turns in the vertical plane at angle ``beta_i`` from the x axis (toward
starboard); at servo angle ``alpha`` (positive raises the horn's end, i.e. toward -z) its end
is, in the FRD base frame,

.. math::
    h_i(\\alpha) = b_i + a\\,(\\cos\\alpha \\cos\\beta_i,\\ \\cos\\alpha \\sin\\beta_i,
    \\ -\\sin\\alpha).

With :math:`l_i = t + R p_i - b_i` (as for the linear rig), the rod constraint
:math:`\\|l_i - a u(\\alpha)\\| = s` becomes :math:`N \\cos\\alpha + M \\sin\\alpha = L` with

.. math::
    L = \\frac{\\|l_i\\|^2 + a^2 - s^2}{2a}, \\quad
    M = -l_{i,z}, \\quad N = l_{i,x}\\cos\\beta_i + l_{i,y}\\sin\\beta_i,

so that :math:`\\alpha = \\arcsin\\left(L / \\sqrt{M^2 + N^2}\\right) - \\operatorname{atan2}(N, M)`
(the principal branch: the horn near horizontal, not folded back). A pose is unreachable for a
servo where :math:`|L| > \\sqrt{M^2 + N^2}` (the rod cannot reach the platform joint) or where
the angle falls outside the servo's range. This is the formulation of the Wokingham U3A
derivation (there in a z-up frame, with L, M, N scaled by 2a), also used in R. Eisele's
write-up.

The neutral height follows from horizontal horns at neutral:
:math:`h_0 = p_z - b_z + \\sqrt{s^2 - (p_x - b_x - a\\cos\\beta)^2 - (p_y - b_y - a\\sin\\beta)^2}`.

References
----------
Wokingham U3A Maths Group, "Mathematics of the Stewart Platform" (rotary-servo inverse
kinematics, the L, M, N form and the neutral height).
R. Eisele, "Inverse Kinematics of a Stewart Platform", xarg.org (2016).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError
from seacue.frames import euler_to_matrix
from seacue.platform.geometry import _joints, joint_circle
from seacue.platform.kinematics import _poses

__all__ = ["RotaryGeometry", "ServoSolution", "servo_angles"]


@dataclass(frozen=True, eq=False)
class RotaryGeometry:
    """Geometry of a six-servo rotary Stewart platform.

    Parameters
    ----------
    base_joints : array_like, shape (6, 3)
        Servo shaft centres (horn pivots) in the base frame (FRD) [m].
    platform_joints : array_like, shape (6, 3)
        Rod ends on the platform, platform frame (FRD) [m].
    horn_length : float
        Horn length ``a`` [m], > 0.
    rod_length : float
        Rod length ``s`` [m], > horn_length.
    beta : array_like, shape (6,)
        Direction of each horn's plane from the x axis toward starboard [rad].
    home_height : float, optional
        Platform frame above the base frame at neutral [m]; default: horizontal horns at
        neutral (needs the six legs to agree, as on a symmetric rig).
    angle_limits : (float, float)
        Servo range ``(min, max)`` [rad]; default a 180 deg servo, (-pi/2, pi/2).

    Raises
    ------
    KinematicsError
        On wrong shapes, a rod that cannot reach, legs that disagree on the neutral height,
        or a neutral pose outside the servo range.
    """

    base_joints: FloatArray
    platform_joints: FloatArray
    horn_length: float
    rod_length: float
    beta: FloatArray
    home_height: float | None = None
    angle_limits: tuple[float, float] = (-math.pi / 2, math.pi / 2)
    _cos_beta: FloatArray = field(init=False, repr=False)
    _sin_beta: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "base_joints", _joints("base_joints", self.base_joints))
        object.__setattr__(
            self, "platform_joints", _joints("platform_joints", self.platform_joints)
        )
        a, s = float(self.horn_length), float(self.rod_length)
        if not (math.isfinite(a) and math.isfinite(s) and 0.0 < a < s):
            raise KinematicsError(f"need 0 < horn_length < rod_length, got {a}, {s}")
        object.__setattr__(self, "horn_length", a)
        object.__setattr__(self, "rod_length", s)
        beta = np.array(self.beta, dtype=np.float64)
        if beta.shape != (6,) or not np.all(np.isfinite(beta)):
            raise KinematicsError(f"beta must be six finite angles [rad], got {beta.shape}")
        beta.setflags(write=False)
        object.__setattr__(self, "beta", beta)
        object.__setattr__(self, "_cos_beta", np.cos(beta))
        object.__setattr__(self, "_sin_beta", np.sin(beta))
        lo, hi = (float(v) for v in self.angle_limits)
        if not (-math.pi <= lo < hi <= math.pi):
            raise KinematicsError(f"angle_limits must satisfy -pi <= min < max <= pi, got {lo, hi}")
        object.__setattr__(self, "angle_limits", (lo, hi))
        if self.home_height is None:
            d = self.platform_joints - self.base_joints
            dx = d[:, 0] - a * self._cos_beta
            dy = d[:, 1] - a * self._sin_beta
            r2 = s * s - dx * dx - dy * dy
            if np.any(r2 <= 0.0):
                raise KinematicsError("the rods cannot reach the platform with horizontal horns")
            h = d[:, 2] + np.sqrt(r2)
            if np.ptp(h) > 1e-9:
                raise KinematicsError(
                    f"the legs give different neutral heights {np.round(h, 6).tolist()} m; "
                    "give home_height"
                )
            h0 = float(h.mean())
        else:
            h0 = float(self.home_height)
        if not (math.isfinite(h0) and h0 > 0.0):
            raise KinematicsError(f"home_height must be > 0 m, got {h0}")
        object.__setattr__(self, "home_height", h0)
        sol = self.solve(np.zeros(6))
        if not sol.reachable:
            raise KinematicsError(
                f"neutral pose is not reachable: servos {sol.unreachable_servos} out of range"
            )

    @classmethod
    def default(cls) -> RotaryGeometry:
        """seacue's documented hobby rig: base servo shafts on a 0.10 m radius in pairs
        20 deg apart (at 0, 120, 240 deg), platform joints on a 0.08 m radius in pairs 24 deg
        apart (at 60, 180, 300 deg), 0.02 m horns, 0.13 m rods, horns tangential and pointing
        toward their platform joint (``beta_i = theta_i +- 90 deg``), 180 deg servos, horns
        horizontal at neutral."""
        hb, hp = 10.0, 12.0
        b_ang = np.array([hb, 120 - hb, 120 + hb, 240 - hb, 240 + hb, 360 - hb])
        p_ang = [60 - hp, 60 + hp, 180 - hp, 180 + hp, 300 - hp, 300 + hp]
        beta = np.radians(b_ang + np.array([90.0, -90.0] * 3))
        return cls(joint_circle(0.10, b_ang), joint_circle(0.08, p_ang), 0.02, 0.13, beta)

    def solve(self, pose: ArrayLike) -> ServoSolution:
        """Servo angles for poses (6,) or (n, 6); see :class:`ServoSolution`."""
        q, single = _poses(pose)
        v = euler_to_matrix(q[:, 3:6]) @ self.platform_joints.T  # (n, 3, 6)
        t = q[:, 0:3].copy()
        t[:, 2] -= cast(float, self.home_height)  # always set by __post_init__
        v += t[:, :, None]
        v -= self.base_joints.T
        a, s = self.horn_length, self.rod_length
        big_l = (np.einsum("nij,nij->nj", v, v) + a * a - s * s) / (2.0 * a)
        m = -v[:, 2, :]
        n = v[:, 0, :] * self._cos_beta + v[:, 1, :] * self._sin_beta
        r = np.hypot(m, n)
        ratio = np.divide(big_l, r, out=np.full_like(r, np.inf), where=r > 0.0)
        reach = np.abs(ratio) <= 1.0
        alpha = np.arcsin(np.clip(ratio, -1.0, 1.0)) - np.arctan2(n, m)
        alpha = (alpha + math.pi) % (2.0 * math.pi) - math.pi
        lo, hi = self.angle_limits
        ok = reach & (alpha >= lo) & (alpha <= hi)
        alpha = np.where(ok, alpha, np.nan)
        if single:
            return ServoSolution(alpha[0], ok[0])
        return ServoSolution(alpha, ok)


@dataclass(frozen=True)
class ServoSolution:
    """Servo angles for one pose (shape (6,)) or many ((n, 6)).

    Attributes
    ----------
    angles : ndarray
        Servo angles [rad]; NaN where a servo cannot reach.
    ok : ndarray of bool
        Per servo: reachable and inside the servo's range.
    """

    angles: FloatArray
    ok: NDArray[np.bool_]

    @property
    def reachable(self) -> bool | NDArray[np.bool_]:
        """All six servos fine: a bool for one pose, (n,) for many."""
        return bool(np.all(self.ok)) if self.ok.ndim == 1 else np.all(self.ok, axis=1)

    @property
    def unreachable_servos(self) -> list[int]:
        """1-based numbers of the servos that cannot reach (one pose)."""
        ok = self.ok if self.ok.ndim == 1 else np.all(self.ok, axis=0)
        return [int(i) + 1 for i in np.flatnonzero(~ok)]


def servo_angles(geometry: RotaryGeometry, pose: ArrayLike) -> FloatArray:
    """Servo angles [rad] for one pose (6,) or many (n, 6); raises if any is unreachable.

    Raises
    ------
    KinematicsError
        Naming the servos (and, for a batch, the first pose) that cannot reach; use
        :meth:`RotaryGeometry.solve` to get NaN and a flag instead.
    """
    sol = geometry.solve(pose)
    if sol.ok.ndim == 1:
        if not sol.reachable:
            raise KinematicsError(
                f"pose unreachable: servo(s) {sol.unreachable_servos} cannot reach or are "
                f"out of range {geometry.angle_limits} rad"
            )
        return sol.angles
    bad = np.flatnonzero(~sol.reachable)
    if bad.size:
        servos = [int(i) + 1 for i in np.flatnonzero(~sol.ok[bad[0]])]
        raise KinematicsError(
            f"{bad.size} of {sol.ok.shape[0]} poses unreachable; first at index {bad[0]} "
            f"(servo(s) {servos})"
        )
    return sol.angles
