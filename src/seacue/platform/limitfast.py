"""Inverse kinematics and the actuator rate limiter compiled to C, for the real-time tick.

One call does what :func:`seacue.platform.kinematics.inverse_kinematics` and
:meth:`seacue.platform.workspace.ActuatorRateLimiter.step` do for one pose, with the same
formulas written once as a CasADi SX graph (lengths
``l_i = || [x, y, z - h] + R(q) p_i - b_i ||``; per actuator the braking-distance speed bound,
then the acceleration and velocity limits, then the band ``[lo, hi]``), plus what the service
reads from them (the lengths' extremes, the largest change the limiter made, the stroke use).
The rig's joints, home height and limits are inputs, so one library serves every geometry;
it is compiled and cached by :func:`seacue.compiled.cache.compile_casadi`.

It is a pure function of the pose and the limiter's state: the caller commits the new state.
The Python blocks stay the reference (the tests compare the two) and the path for everything
unusual: the service uses this one only for a finite pose whose lengths are inside the band,
while the rig runs (the pose limiter, resets and non-finite poses go through the Python code).
Without a C compiler it is not used.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.compiled.cache import lazy_compiled
from seacue.platform.forward import sx_lengths

__all__ = ["CompiledLimit", "compiled_limit"]


def _build() -> Any:
    import casadi as ca

    q = ca.SX.sym("pose", 6)
    cur = ca.SX.sym("cur", 6)
    vel = ca.SX.sym("vel", 6)
    base = ca.SX.sym("base", 3, 6)
    plat = ca.SX.sym("plat", 3, 6)
    # h, lo, hi, dt, a_max, v_max
    c = ca.SX.sym("consts", 6)
    home = ca.SX.sym("home", 6)
    h, lo, hi, dt, amax, vmax = (c[i] for i in range(6))

    raw = sx_lengths(q, base, plat, h)

    # ActuatorRateLimiter.step, element by element.
    adt, adt2 = amax * dt, amax * dt * dt
    err = ca.fmin(ca.fmax(raw, lo), hi) - cur
    d = ca.fabs(err)
    n = ca.floor((ca.sqrt(1.0 + 8.0 * d / adt2) - 1.0) / 2.0)
    n = ca.if_else(adt2 * n * (n + 1.0) / 2.0 > d, n - 1.0, n)
    n = ca.fmax(n, 0.0)
    vb = (d + adt2 * n * (n + 1.0) / 2.0) / ((n + 1.0) * dt)
    w = ca.fmin(ca.fmax(err / dt, -vb), vb)
    w = ca.fmin(ca.fmax(w, vel - adt), vel + adt)
    w = ca.fmin(ca.fmax(w, -vmax), vmax)
    new = ca.fmin(ca.fmax(cur + w * dt, lo), hi)
    new_vel = (new - cur) / dt
    use = ca.mmax(ca.fmax((new - home) / (hi - home), (home - new) / (home - lo)))
    info = ca.vertcat(
        ca.mmin(raw), ca.mmax(raw), ca.mmin(new), ca.mmax(new), ca.mmax(ca.fabs(new - raw)), use
    )
    return ca.Function(
        "seacue_limit_step",
        [q, cur, vel, base, plat, c, home],
        [ca.cse(raw), ca.cse(new), ca.cse(new_vel), ca.cse(info)],
        ["pose", "cur", "vel", "base", "plat", "consts", "home"],
        ["lengths", "limited", "velocity", "info"],
    )


class CompiledLimit:
    """The compiled step bound to one geometry and limiter, with preallocated buffers.

    After a call, ``lengths`` (the pose's IK lengths), ``limited`` and ``velocity`` (the rate
    limiter's next state) and ``info = [min(lengths), max(lengths), min(limited),
    max(limited), max |limited - lengths|, stroke use of limited]`` hold the results; they are
    overwritten by the next call.
    """

    def __init__(self, function: Any, geometry: Any, limiter: Any, lo: float, hi: float) -> None:
        self.pose = np.zeros(6)
        self.cur = np.zeros(6)
        self.vel = np.zeros(6)
        # CasADi matrices are column-major: a (3, 6) input is the C-ordered (6, 3) array.
        base = np.ascontiguousarray(geometry.base_joints, dtype=np.float64)
        plat = np.ascontiguousarray(geometry.platform_joints, dtype=np.float64)
        consts = np.array(
            [
                geometry.home_height,
                lo,
                hi,
                limiter.dt,
                limiter.max_acceleration,
                limiter.max_velocity,
            ]
        )
        home = np.ascontiguousarray(geometry.home_lengths, dtype=np.float64)
        self.lengths = np.zeros(6)
        self.limited = np.zeros(6)
        self.velocity = np.zeros(6)
        self.info = np.zeros(6)
        self._keep = (base, plat, consts, home)
        self._buf, self._eval = function.buffer()
        for i, a in enumerate((self.pose, self.cur, self.vel, base, plat, consts, home)):
            self._buf.set_arg(i, memoryview(a))
        for i, a in enumerate((self.lengths, self.limited, self.velocity, self.info)):
            self._buf.set_res(i, memoryview(a))

    def __call__(self, pose: FloatArray, cur: FloatArray, vel: FloatArray) -> None:
        """Evaluate for ``pose`` from the limiter state ``cur``, ``vel`` (results in place)."""
        self.pose[:] = pose
        self.cur[:] = cur
        self.vel[:] = vel
        self._eval()


def compiled_limit(geometry: Any, limiter: Any, lo: float, hi: float) -> CompiledLimit | None:
    """The compiled IK and rate-limiter step for ``geometry`` and ``limiter`` with the band
    ``[lo, hi]`` [m] (None where no compiler is available). The library is built on first use
    (a second or two, once per machine)."""
    fn = lazy_compiled("limit", _build, "the inverse kinematics and rate limiter")
    return None if fn is None else CompiledLimit(fn, geometry, limiter, lo, hi)
