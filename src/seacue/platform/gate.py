"""The last gate: every motion frame, as the rig reads it, against the frame sent before it.

The service limits the pose, the actuator lengths and their rates before it encodes anything
(:mod:`seacue.platform.workspace`); the gate is the independent check at the very end, on the
values the rig will actually read from the wire (after float32 rounding or the integer
quantisation of a template frame):

- every length finite and inside the band ``[l_lo, l_hi]`` (the stroke less the service's
  margin, narrowed to what the codec can carry);
- each actuator's step from the previous frame sent, over the nominal frame period ``dt``,
  within ``max_velocity``; the change of that rate within ``max_acceleration``;
- for protocols that carry a pose (Moog DOF mode), each DOF's rate within its limit.

A frame that fails is not sent. :meth:`MotionGate.limited` gives the frame to send instead:
one step of an :class:`~seacue.platform.workspace.ActuatorRateLimiter` that starts from the
state of the frames actually sent (their lengths and rate), so the rig is ramped toward the
refused target within its limits instead of jumping to it later. The limiter chain upstream
restarts from the same state (:attr:`MotionGate.lengths`, :attr:`MotionGate.velocity`).

Rates are judged at the nominal frame period: a rig reads one frame per period, and the
upstream limiter steps once per period, so a skipped tick (a deadline miss) shows as a
smaller step, never as a false alarm. The wire's resolution ``q`` [m] (float32 spacing, or
one template count) widens the velocity bound by ``q / dt`` and the acceleration bound by
``2 q / dt^2``: two rounded values can differ from the exact ones by up to ``q`` between them.

:class:`FollowingMonitor` compares the rig's measured lengths with the commanded ones passed
through the rig's expected lag (a first-order lag of time constant ``lag_s``, the servo lag
plus the feedback delay): a following error beyond ``bound_m`` for ``hold_s`` means the rig is
not doing what it is told (a frozen controller answering with stale feedback, a rig slower
than the service's limits) and the session latches a fault.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.workspace import ActuatorRateLimiter

__all__ = ["FollowingMonitor", "MotionGate"]


class MotionGate:
    """Checks motion frames as the rig reads them (see the module docstring).

    Parameters
    ----------
    geometry : StewartGeometry
        The rig (its stroke and default limits).
    dt : float
        Nominal frame period [s].
    band : (float, float), optional
        Allowed lengths [m]; default the stroke.
    max_velocity, max_acceleration : float, optional
        Actuator limits [m/s, m/s^2]; default the geometry's.
    resolution : float
        Wire resolution of a length [m] (0 for exact values).
    dof_rate_max : array_like (6,), optional
        Largest rate of each pose component ``[x, y, z, roll, pitch, yaw]`` [m/s, rad/s],
        for protocols that carry a pose; None: not checked.

    Attributes
    ----------
    lengths, velocity : ndarray (6,)
        The last frame sent [m] and its rate [m/s].
    pose : ndarray (6,) or None
        The last pose sent, where the protocol carries one.
    """

    def __init__(
        self,
        geometry: StewartGeometry,
        dt: float,
        band: tuple[float, float] | None = None,
        max_velocity: float | None = None,
        max_acceleration: float | None = None,
        resolution: float = 0.0,
        dof_rate_max: ArrayLike | None = None,
    ) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise KinematicsError(f"dt must be > 0 s, got {dt}")
        lo, hi = geometry.stroke if band is None else (float(band[0]), float(band[1]))
        if not (geometry.stroke[0] <= lo < hi <= geometry.stroke[1]):
            raise KinematicsError(f"gate band {(lo, hi)} must lie in the stroke {geometry.stroke}")
        self.geometry = geometry
        self.dt = float(dt)
        self.lo, self.hi = lo, hi
        self.max_velocity = float(geometry.max_velocity if max_velocity is None else max_velocity)
        self.max_acceleration = float(
            geometry.max_acceleration if max_acceleration is None else max_acceleration
        )
        q = float(resolution)
        if not (math.isfinite(q) and q >= 0.0):
            raise KinematicsError(f"resolution must be >= 0 m, got {resolution}")
        self.resolution = q
        # Bounds with the wire's resolution and a relative 1e-9 for round-off of the checks.
        self._v_bound = self.max_velocity * (1 + 1e-9) + q / self.dt
        self._a_bound = self.max_acceleration * (1 + 1e-9) + 2.0 * q / self.dt**2
        self.dof_rate_max = None
        if dof_rate_max is not None:
            r = np.asarray(dof_rate_max, dtype=np.float64).reshape(6)
            # float32 DOF values: a spacing of at most 1.2e-7 below 1 m or 1 rad.
            self.dof_rate_max = r * (1 + 1e-9) + 2.4e-7 / self.dt
        # The braking / ramping limiter works inside the band, from the frames sent.
        banded = dataclasses.replace(geometry, stroke=(lo, hi))
        self._limiter = ActuatorRateLimiter(
            banded, self.dt, self.max_velocity, self.max_acceleration, margin=0.0
        )
        self.lengths = np.array(geometry.home_lengths, dtype=np.float64)
        self.velocity = np.zeros(6)
        self.pose: FloatArray | None = None
        self.frames = 0

    def reset(self, lengths: ArrayLike, pose: ArrayLike | None = None) -> None:
        """The rig is at rest at ``lengths`` [m] (after engaging, or parked)."""
        self.lengths = np.array(lengths, dtype=np.float64).reshape(6)
        self.velocity = np.zeros(6)
        self.pose = None if pose is None else np.array(pose, dtype=np.float64).reshape(6)

    def check(self, lengths: ArrayLike, pose: ArrayLike | None = None) -> str | None:
        """Why the frame with ``lengths`` (and ``pose``) may not follow the last one sent:
        ``nonfinite``, ``out_of_stroke``, ``velocity``, ``acceleration`` or ``dof_rate``;
        None if it may.

        Written with scalars: it runs on every frame, on six values, where numpy's per-call
        overhead would cost several times the arithmetic."""
        a = np.asarray(lengths, dtype=np.float64)
        if a.shape != (6,):
            return "nonfinite"
        new = a.tolist()
        if not all(math.isfinite(x) for x in new):
            return "nonfinite"
        lo, hi = self.lo, self.hi
        if not all(lo <= x <= hi for x in new):
            return "out_of_stroke"
        inv = 1.0 / self.dt
        vb, ab = self._v_bound, self._a_bound * self.dt
        cur, vel = self.lengths.tolist(), self.velocity.tolist()
        accel = False
        for x, c, w in zip(new, cur, vel, strict=True):
            v = (x - c) * inv
            if not -vb <= v <= vb:
                return "velocity"
            if not -ab <= v - w <= ab:
                accel = True
        if accel:
            return "acceleration"
        if self.dof_rate_max is not None and pose is not None and self.pose is not None:
            p = np.asarray(pose, dtype=np.float64)
            if not np.all(np.isfinite(p)):
                return "nonfinite"
            if np.any(np.abs(p - self.pose) / self.dt > self.dof_rate_max):
                return "dof_rate"
        return None

    def commit(self, lengths: ArrayLike, pose: ArrayLike | None = None) -> None:
        """Record the frame just sent."""
        a = np.array(lengths, dtype=np.float64).reshape(6)
        self.velocity = (a - self.lengths) / self.dt
        self.lengths = a
        if pose is not None:
            self.pose = np.array(pose, dtype=np.float64).reshape(6)
        self.frames += 1

    def limited(self, target: ArrayLike | None = None) -> FloatArray:
        """One step from the frames sent toward ``target`` [m] within the limits (default:
        come to rest), without changing the gate's state (:meth:`commit` the frame that is
        sent)."""
        lim = self._limiter
        lim.lengths = self.lengths.copy()
        lim.velocity = self.velocity.copy()
        t = self.lengths if target is None else np.asarray(target, dtype=np.float64)
        if not np.all(np.isfinite(t)):
            t = self.lengths
        return lim.step(t)


class FollowingMonitor:
    """Following error of a rig: measured lengths against the commanded ones through the
    rig's expected lag (see the module docstring).

    Parameters
    ----------
    bound_m : float
        Largest following error tolerated [m].
    hold_s : float
        How long the error may stay beyond ``bound_m`` before :meth:`measured` reports it [s].
    lag_s : float
        Expected lag of the rig and its feedback [s] (time constant of the first-order model).
    dt : float
        Period of :meth:`commanded` calls [s].
    """

    def __init__(self, bound_m: float, hold_s: float, lag_s: float, dt: float) -> None:
        for name, v in (("bound_m", bound_m), ("hold_s", hold_s), ("dt", dt)):
            if not (math.isfinite(v) and v > 0.0):
                raise KinematicsError(f"{name} must be > 0, got {v}")
        if not (math.isfinite(lag_s) and lag_s >= 0.0):
            raise KinematicsError(f"lag_s must be >= 0 s, got {lag_s}")
        self.bound_m = float(bound_m)
        self.hold_s = float(hold_s)
        self.lag_s = float(lag_s)
        # Exact discretisation of x' = (u - x) / lag for a piecewise-constant u.
        self._alpha = 1.0 if lag_s == 0.0 else 1.0 - math.exp(-dt / lag_s)
        self.expected = np.zeros(6)
        self.active = False
        self.largest_m = 0.0
        self._since: float | None = None

    def reset(self, lengths: ArrayLike) -> None:
        """Start tracking at rest at ``lengths`` [m]."""
        self.expected = np.array(lengths, dtype=np.float64).reshape(6)
        self.active = True
        self._since = None

    def stop(self) -> None:
        """Stop checking (parking, faulted)."""
        self.active = False
        self._since = None

    def commanded(self, lengths: ArrayLike) -> None:
        """One commanded frame [m]."""
        if self.active:
            a = self._alpha
            cmd = np.asarray(lengths, dtype=np.float64).tolist()
            self.expected = np.array(
                [e + a * (c - e) for e, c in zip(self.expected.tolist(), cmd, strict=True)]
            )

    def measured(self, lengths: ArrayLike, now: float) -> str | None:
        """A measurement at ``now`` [s]; a message once the error has stayed beyond the bound
        for ``hold_s``, else None (scalar code: it runs on every status)."""
        if not self.active:
            return None
        m = np.asarray(lengths, dtype=np.float64).tolist()
        e, worst = 0.0, 0
        for i, (x, y) in enumerate(zip(m, self.expected.tolist(), strict=True)):
            d = abs(x - y)
            if not d <= e:  # (a NaN measurement counts as an infinite error)
                e, worst = (d if d == d else math.inf), i
        if e > self.largest_m and math.isfinite(e):
            self.largest_m = e
        if e <= self.bound_m:
            self._since = None
            return None
        if self._since is None:
            self._since = now
            return None
        if now - self._since >= self.hold_s:
            return (
                f"following error {e:.3f} m on actuator {worst + 1} (bound {self.bound_m} m) "
                f"for {now - self._since:.2f} s: the rig does not follow its commands"
            )
        return None
