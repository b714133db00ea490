"""Inverse kinematics, the actuator rate limiter and the stroke use compiled to C, for the
real-time tick.

One call does what :func:`seacue.platform.kinematics.inverse_kinematics`,
:meth:`seacue.platform.workspace.ActuatorRateLimiter.step` and
:meth:`seacue.platform.workspace.Workspace.stroke_use` do for one pose: the C is generated
from the same functions (:func:`~seacue.platform.legs.leg_lengths`,
:func:`~seacue.platform.legs.rate_limit_step`, :func:`~seacue.platform.legs.stroke_use`)
evaluated over CasADi's ``ops`` backend, plus the lengths' extremes and the largest change the
limiter made. The rig's joints, home height, band, limits and sample time are run-time inputs,
so one library serves every geometry and rate; it is compiled once per machine and cached by
:func:`seacue.compiled.cache.compile_casadi`.

It is a pure function of the pose and the limiter's state: the caller commits the new state
(:class:`seacue.platform.chain.LimitChain` does, for a finite pose whose lengths are inside
the band, while the rig runs). Without a C compiler it is not used.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.compiled.buffers import view
from seacue.compiled.cache import lazy_compiled
from seacue.compiled.ops import CASADI_OPS
from seacue.platform.legs import leg_lengths, rate_limit_step, stroke_use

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

    def rows(j: Any) -> list[list[Any]]:
        return [[j[k, i] for k in range(3)] for i in range(6)]

    def col(v: Any) -> list[Any]:
        return [v[i] for i in range(6)]

    raw = leg_lengths(col(q), rows(base), rows(plat), h, CASADI_OPS)
    new, new_vel = rate_limit_step(raw, col(cur), col(vel), lo, hi, dt, amax, vmax, CASADI_OPS)
    use = stroke_use(new, col(home), lo, hi, CASADI_OPS)
    raw_v, new_v = ca.vertcat(*raw), ca.vertcat(*new)
    info = ca.vertcat(
        ca.mmin(raw_v),
        ca.mmax(raw_v),
        ca.mmin(new_v),
        ca.mmax(new_v),
        ca.mmax(ca.fabs(new_v - raw_v)),
        use,
    )
    return ca.Function(
        "seacue_limit_step",
        [q, cur, vel, base, plat, c, home],
        [ca.cse(raw_v), ca.cse(new_v), ca.cse(ca.vertcat(*new_vel)), ca.cse(info)],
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
            self._buf.set_arg(i, view(a))
        for i, a in enumerate((self.lengths, self.limited, self.velocity, self.info)):
            self._buf.set_res(i, view(a))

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
