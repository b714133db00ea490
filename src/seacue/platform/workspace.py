"""Workspace of a Stewart platform: reachability, single-DOF excursions, and the limiters that
run before anything is sent to a rig.

- :class:`Workspace` decides whether poses are reachable: every actuator length inside the
  stroke (less an optional margin) and, optionally, every joint inside its cone angle
  (:class:`JointLimits`).
- :meth:`Workspace.excursions` finds the largest single-DOF excursions (positive and
  negative) by a coarse scan and bisection per DOF.
- :meth:`Workspace.limit` brings an unreachable pose back along the straight path to neutral:
  the returned pose is ``s * pose`` with ``s`` in [0, 1] the largest reachable fraction found
  by a K-ary search (bisection generalised: K scales a round, evaluated in one batch), so it is
  reachable by construction (neutral, ``s = 0``, always is).
- :class:`ActuatorRateLimiter` limits each actuator's velocity and acceleration at a fixed
  sample time and never leaves the stroke.

The search keeps, each round, the part of the segment before the first unreachable sample, so
it returns the end of the first reachable stretch from neutral: the farthest reachable point
where the workspace is star-shaped about neutral along that ray (ordinary rigs and poses),
and a reachable point short of a gap where it is not.

References
----------
J.-P. Merlet, *Parallel Robots*, 2nd ed., Springer 2006, ch. 6 (workspace: actuator stroke
and passive-joint limits as the constraints that bound it).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError
from seacue.frames import euler_to_matrix
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import _poses, inverse_kinematics
from seacue.platform.legs import NUMPY_OPS, rate_limit_step, stroke_use

log = logging.getLogger(__name__)

__all__ = [
    "DOF_NAMES",
    "ActuatorRateLimiter",
    "JointLimits",
    "Workspace",
    "is_reachable",
    "limit_pose",
]

BoolArray = NDArray[np.bool_]

#: Names of the pose components, in pose order.
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Search range of the excursion scan per DOF [m, m, m, rad, rad, rad].
_SCAN_RANGE = (2.0, 2.0, 2.0, math.pi / 2, math.pi / 2, math.pi / 2)


@dataclass(frozen=True)
class JointLimits:
    """Cone-angle limits of the passive joints.

    A joint's angle is the angle between the leg's direction and the joint's axis: a base axis
    is fixed in the base frame, a platform axis in the platform frame (it turns with the
    platform).

    Parameters
    ----------
    base_max_angle : float
        Largest angle at every base joint [rad], in (0, pi).
    platform_max_angle : float
        Largest angle at every platform joint [rad], in (0, pi).
    base_axes, platform_axes : array_like, shape (6, 3), optional
        Joint axes (need not be unit length). Default: the leg directions at neutral, i.e.
        joints mounted aligned with the neutral legs.
    """

    base_max_angle: float
    platform_max_angle: float
    base_axes: FloatArray | None = None
    platform_axes: FloatArray | None = None

    def __post_init__(self) -> None:
        for name in ("base_max_angle", "platform_max_angle"):
            v = float(getattr(self, name))
            if not (0.0 < v < math.pi):
                raise KinematicsError(f"{name} must be in (0, pi) rad, got {v}")
            object.__setattr__(self, name, v)
        for name in ("base_axes", "platform_axes"):
            a = getattr(self, name)
            if a is None:
                continue
            arr = np.array(a, dtype=np.float64)
            norms = np.linalg.norm(arr, axis=-1) if arr.ndim == 2 else None
            if arr.shape != (6, 3) or norms is None or not np.all(norms > 0):
                raise KinematicsError(f"{name} must be six non-zero [x, y, z] rows")
            arr = arr / norms[:, None]
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)


class Workspace:
    """Reachability tests, excursions and the pose limiter for one rig.

    Parameters
    ----------
    geometry : StewartGeometry
        The rig.
    joint_limits : JointLimits, optional
        Passive-joint cone limits; without them only the stroke counts.
    margin : float
        Lengths must lie inside ``[l_min + margin, l_max - margin]`` [m], >= 0.

    Raises
    ------
    KinematicsError
        If the margin is negative or leaves no stroke, or if neutral is not reachable under
        the joint limits.
    """

    def __init__(
        self,
        geometry: StewartGeometry,
        joint_limits: JointLimits | None = None,
        margin: float = 0.0,
    ) -> None:
        lo, hi = geometry.stroke
        margin = float(margin)
        if not (0.0 <= margin < (hi - lo) / 2):
            raise KinematicsError(f"margin must be in [0, {(hi - lo) / 2}) m, got {margin}")
        self.geometry = geometry
        self.joint_limits = joint_limits
        self.margin = margin
        self._lo = lo + margin
        self._hi = hi - margin
        v0 = geometry.platform_joints - geometry.base_joints
        v0[:, 2] -= geometry.home_height
        u0 = v0 / np.linalg.norm(v0, axis=1)[:, None]
        if joint_limits is not None:
            self._base_axes = u0 if joint_limits.base_axes is None else joint_limits.base_axes
            self._plat_axes = (
                u0 if joint_limits.platform_axes is None else joint_limits.platform_axes
            )
        if not bool(self.reachable(np.zeros(6))):
            raise KinematicsError("neutral pose is not reachable under these limits")

    # -- tests ----------------------------------------------------------------------------------

    def joint_angles(self, pose: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Base and platform joint angles [rad], each (6,) or (n, 6) like ``pose``.

        Without :class:`JointLimits` the axes are the neutral leg directions.
        """
        q, single = _poses(pose)
        g = self.geometry
        rot = euler_to_matrix(q[:, 3:6])
        rp = np.einsum("nij,kj->nki", rot, g.platform_joints)
        v = rp + q[:, None, 0:3] - g.base_joints
        v[:, :, 2] -= g.home_height
        u = v / np.linalg.norm(v, axis=2)[:, :, None]
        if self.joint_limits is None:
            v0 = g.platform_joints - g.base_joints
            v0[:, 2] -= g.home_height
            base_axes = plat_axes = v0 / np.linalg.norm(v0, axis=1)[:, None]
        else:
            base_axes, plat_axes = self._base_axes, self._plat_axes
        cos_b = np.einsum("nki,ki->nk", u, base_axes)
        cos_p = np.einsum("nki,nij,kj->nk", u, rot, plat_axes)
        ab = np.arccos(np.clip(cos_b, -1.0, 1.0))
        ap = np.arccos(np.clip(cos_p, -1.0, 1.0))
        return (ab[0], ap[0]) if single else (ab, ap)

    def reachable(self, pose: ArrayLike) -> bool | BoolArray:
        """Whether each pose is reachable: a bool for one pose (6,), a (n,) array for (n, 6).

        Non-finite poses are not reachable.
        """
        q, single = _poses(pose)
        finite = np.all(np.isfinite(q), axis=1)
        qq = np.where(finite[:, None], q, 0.0)
        lengths = inverse_kinematics(self.geometry, qq)
        ok = finite & np.all((lengths >= self._lo) & (lengths <= self._hi), axis=1)
        if self.joint_limits is not None:
            ab, ap = self.joint_angles(qq)
            jl = self.joint_limits
            ok &= np.all(ab <= jl.base_max_angle, axis=1)
            ok &= np.all(ap <= jl.platform_max_angle, axis=1)
        return bool(ok[0]) if single else ok

    @property
    def band(self) -> tuple[float, float]:
        """The lengths a reachable pose keeps every actuator in [m] (the stroke less the
        margin)."""
        return (self._lo, self._hi)

    def stroke_use(self, lengths: ArrayLike) -> float | FloatArray:
        """How much of the band lengths (6,) or (n, 6) [m] use: the largest excursion from
        the neutral lengths as a fraction of the travel in that direction (0 at neutral, 1 at
        an end of :attr:`band`, above 1 outside it); a float for (6,), (n,) for (n, 6).
        See :func:`seacue.platform.legs.stroke_use`."""
        ell = np.asarray(lengths, dtype=np.float64)
        home = self.geometry.home_lengths.tolist()
        if ell.shape == (6,):
            return float(stroke_use(ell.tolist(), home, self._lo, self._hi))
        if ell.ndim != 2 or ell.shape[1] != 6:
            raise KinematicsError(f"lengths must have shape (6,) or (n, 6), got {ell.shape}")
        use: FloatArray = stroke_use(list(ell.T), home, self._lo, self._hi, NUMPY_OPS)
        return use

    # -- excursions -----------------------------------------------------------------------------

    def excursions(self, tol: float = 1e-7, samples: int = 200) -> dict[str, tuple[float, float]]:
        """Largest single-DOF excursions from neutral.

        For each DOF and sign, poses along that DOF alone are scanned at ``samples`` points up
        to 2 m or pi/2 rad; the first unreachable sample and the reachable one before it are
        refined by bisection to ``tol``.

        Returns
        -------
        dict
            ``{name: (negative, positive)}`` for ``surge, sway, heave, roll, pitch, yaw``
            [m or rad]; the negative value is <= 0. A DOF still reachable at the end of the
            scan reports the scan range.
        """
        out: dict[str, tuple[float, float]] = {}
        for k, name in enumerate(DOF_NAMES):
            ends = []
            for sign in (-1.0, 1.0):
                ends.append(sign * self._excursion(k, sign, _SCAN_RANGE[k], tol, samples))
            out[name] = (ends[0], ends[1])
        return out

    def _excursion(self, k: int, sign: float, span: float, tol: float, samples: int) -> float:
        s = np.linspace(0.0, span, samples + 1)
        poses = np.zeros((s.size, 6))
        poses[:, k] = sign * s
        ok = self.reachable(poses)
        bad = np.flatnonzero(~ok)
        if bad.size == 0:
            return span
        lo, hi = float(s[bad[0] - 1]), float(s[bad[0]])
        pose = np.zeros(6)
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            pose[k] = sign * mid
            if self.reachable(pose):
                lo = mid
            else:
                hi = mid
        return lo

    # -- limiter --------------------------------------------------------------------------------

    def limit(self, pose: ArrayLike, tol: float = 1e-9) -> tuple[FloatArray, float | FloatArray]:
        """Bring unreachable poses back toward neutral.

        Parameters
        ----------
        pose : array_like, shape (6,) or (n, 6)
            Requested poses [m, rad]. Non-finite poses come back as neutral (scale 0).
        tol : float
            Resolution of the scale factor.

        Returns
        -------
        limited : ndarray, shape like ``pose``
            ``scale * pose``, reachable.
        scale : float or ndarray (n,)
            1 for a reachable pose, else the largest reachable fraction found, in [0, 1).
        """
        q, single = _poses(pose)
        finite = np.all(np.isfinite(q), axis=1)
        q = np.where(finite[:, None], q, 0.0)
        ok = self.reachable(q) & finite
        scale = np.where(ok, 1.0, 0.0)
        todo = np.flatnonzero(~ok & finite)
        if todo.size:
            scale[todo] = self._search(q[todo], tol)
        limited = q * scale[:, None]
        if single:
            return limited[0], float(scale[0])
        return limited, scale

    def _search(self, qt: FloatArray, tol: float) -> FloatArray:
        """Largest reachable fraction of each pose (all unreachable at 1): a K-ary search,
        K scales per pose and round evaluated in one batch (K = 2 is bisection)."""
        n = qt.shape[0]
        k = int(max(2, min(64, 4096 // n)))
        lo = np.zeros(n)
        width = 1.0
        steps = np.arange(1, k + 1) / k  # fractions of the interval, the last is hi
        while width > tol:
            s = lo[:, None] + width * steps[None, :]  # (n, k)
            good = np.asarray(self.reachable((qt[:, None, :] * s[:, :, None]).reshape(-1, 6)))
            good = good.reshape(n, k)
            # First unreachable scale along the ray (hi is unreachable, so there is one).
            first = np.argmin(good, axis=1)
            lo = lo + width * first / k
            width /= k
        return lo


def is_reachable(
    geometry: StewartGeometry,
    pose: ArrayLike,
    joint_limits: JointLimits | None = None,
    margin: float = 0.0,
) -> bool | BoolArray:
    """Shortcut for ``Workspace(geometry, joint_limits, margin).reachable(pose)``."""
    return Workspace(geometry, joint_limits, margin).reachable(pose)


def limit_pose(
    geometry: StewartGeometry, pose: ArrayLike, margin: float = 0.0
) -> tuple[FloatArray, float | FloatArray]:
    """Shortcut for ``Workspace(geometry, margin=margin).limit(pose)``."""
    return Workspace(geometry, margin=margin).limit(pose)


class ActuatorRateLimiter:
    r"""Per-actuator velocity and acceleration limiting at a fixed sample time.

    Each step moves every actuator toward its (stroke-clamped) target with a velocity that
    respects, in this order of priority: the stroke, the velocity limit, the acceleration
    limit, and a braking curve that lets it stop on the target without overshoot. The braking
    speed is exact in discrete time: moving at ``v`` this step and slowing by ``a dt`` each
    step after, an actuator covers

    .. math::
        D(v) = \Delta t \sum_{k \ge 0} \max(v - k a \Delta t, 0)
             = \Delta t \left[(n + 1) v - a \Delta t \frac{n (n + 1)}{2}\right],
        \quad n = \lfloor v / (a \Delta t) \rfloor,

    and the braking speed for a remaining distance ``e`` is the largest ``v`` with
    ``D(v) <= e``: with ``n`` the largest integer such that ``a dt^2 n (n + 1) / 2 <= e``,
    ``v_b = (e + a dt^2 n (n + 1) / 2) / ((n + 1) dt)``. Because ``D(v) = v dt + D(v - a dt)``,
    a trajectory that starts on the curve can always follow it at the acceleration limit: a
    held target is reached without overshoot, and since targets are clamped to the stroke,
    the stroke ends never force an acceleration above the limit (a target that jumps back
    toward a moving actuator is overshot by the distance needed to brake).

    Parameters
    ----------
    geometry : StewartGeometry
        Stroke and the default limits.
    dt : float
        Sample time [s], > 0.
    max_velocity, max_acceleration : float, optional
        Limits [m/s, m/s^2]; default the geometry's.
    margin : float
        Outputs stay inside ``[l_min + margin, l_max - margin]`` [m].

    Notes
    -----
    The final clamp to the stroke is a guard only (a state set by :meth:`reset` at speed zero
    is always on the braking curve); if it ever acts, the stroke wins over the acceleration
    limit.
    """

    def __init__(
        self,
        geometry: StewartGeometry,
        dt: float,
        max_velocity: float | None = None,
        max_acceleration: float | None = None,
        margin: float = 0.0,
    ) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise KinematicsError(f"dt must be > 0 s, got {dt}")
        self.geometry = geometry
        self.dt = float(dt)
        self.max_velocity = float(geometry.max_velocity if max_velocity is None else max_velocity)
        self.max_acceleration = float(
            geometry.max_acceleration if max_acceleration is None else max_acceleration
        )
        if not (self.max_velocity > 0.0 and self.max_acceleration > 0.0):
            raise KinematicsError("max_velocity and max_acceleration must be > 0")
        lo, hi = geometry.stroke
        if not (0.0 <= margin < (hi - lo) / 2):
            raise KinematicsError(f"margin must be in [0, {(hi - lo) / 2}) m, got {margin}")
        self._lo = lo + margin
        self._hi = hi - margin
        self.lengths = np.empty(6)
        self.velocity = np.zeros(6)
        self.clamped_resets = 0
        self.reset()

    def reset(self, lengths: ArrayLike | None = None) -> None:
        """Start at rest at ``lengths`` (default the neutral lengths) [m].

        Lengths outside ``[l_min + margin, l_max - margin]`` are clamped into it with a
        logged warning (counted in ``clamped_resets``), not refused: a caller that restarts
        the limiter from where the rig is (a parked rig below a wide margin, a pose limiter
        turned off) must still get a state it can step from, and every later output stays
        inside the band. The warning says that the first outputs then start from the band's
        edge, not from those lengths.

        Raises
        ------
        KinematicsError
            If ``lengths`` are not six finite values.
        """
        start = self.geometry.home_lengths if lengths is None else np.asarray(lengths, float)
        if start.shape != (6,) or not np.all(np.isfinite(start)):
            raise KinematicsError(f"lengths must be six finite values, got {start!r}")
        clamped = np.clip(start, self._lo, self._hi)
        if np.any(clamped != start):
            self.clamped_resets += 1
            n = self.clamped_resets
            if n & (n - 1) == 0:  # the 1st, 2nd, 4th, 8th ... time: no flood at the tick rate
                log.warning(
                    "rate limiter reset at lengths %s outside [%.4f, %.4f] m: clamped into "
                    "the band (%d time(s) so far)",
                    np.round(start, 6).tolist(),
                    self._lo,
                    self._hi,
                    n,
                )
        self.lengths = clamped
        self.velocity = np.zeros(6)

    def step(self, target: ArrayLike) -> FloatArray:
        """One sample: the limited lengths (6,) [m]. A target with any non-finite component
        holds all six actuators (their target becomes their present length): moving the
        others alone would make a pose nobody commanded.

        The formula is :func:`seacue.platform.legs.rate_limit_step`, on floats (it runs every
        tick; numpy's per-call overhead dominates on six values).
        """
        tgt = [float(x) for x in np.asarray(target, dtype=np.float64).reshape(6)]
        cur = self.lengths.tolist()
        vel = self.velocity.tolist()
        if not all(math.isfinite(x) for x in tgt):
            tgt = cur
        new, new_vel = rate_limit_step(
            tgt, cur, vel, self._lo, self._hi, self.dt, self.max_acceleration, self.max_velocity
        )
        out = np.array(new)
        self.velocity = np.array(new_vel)
        self.lengths = out
        return out.copy()

    def run(self, targets: ArrayLike) -> FloatArray:
        """A whole series (n, 6) of targets from the present state; returns (n, 6)."""
        tg = np.asarray(targets, dtype=np.float64)
        if tg.ndim != 2 or tg.shape[1] != 6:
            raise KinematicsError(f"targets must have shape (n, 6), got {tg.shape}")
        out = np.empty_like(tg)
        for i in range(tg.shape[0]):
            out[i] = self.step(tg[i])
        return out
