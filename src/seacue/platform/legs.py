"""The actuator formulas, each written once over an ``ops`` backend.

- :func:`leg_vectors` and :func:`leg_lengths`: the inverse kinematics of the Stewart platform,

  .. math:: l_i = \\left\\| [x, y, z - h] + R(\\phi, \\theta, \\psi)\\, p_i - b_i \\right\\|

  with ``R = Rz Ry Rx`` (:func:`seacue.frames.euler_rotation`);
- :func:`rate_limit_step`: one sample of the actuator rate limiter
  (:class:`~seacue.platform.workspace.ActuatorRateLimiter` has the derivation);
- :func:`stroke_use`: how much of the travel a set of lengths uses.

With :data:`~seacue.compiled.ops.MATH_OPS` they run on floats (the reference, and the path
without a C compiler), with :data:`~seacue.compiled.ops.CASADI_OPS` they build the graph the
compiled limit step is generated from (:mod:`seacue.platform.compiled`), and the elementwise
ones run on numpy arrays (batches of poses) with :data:`NUMPY_OPS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np

from seacue.compiled.ops import MATH_OPS
from seacue.frames import euler_rotation

__all__ = ["NUMPY_OPS", "leg_lengths", "leg_vectors", "rate_limit_step", "stroke_use"]

#: The operations these formulas use, on numpy arrays element by element (NaN propagates, as
#: with ``max`` on floats).
NUMPY_OPS = SimpleNamespace(
    sqrt=np.sqrt, sin=np.sin, cos=np.cos, fmax=np.maximum, fmin=np.minimum, fabs=np.abs
)


def leg_vectors(
    pose: Sequence[Any], base: Any, plat: Any, home_height: Any, ops: Any = MATH_OPS
) -> list[tuple[Any, Any, Any]]:
    """The leg vectors ``v_i = [x, y, z - h] + R(roll, pitch, yaw) p_i - b_i`` over ``ops``.

    The one definition of the inverse kinematics: ``pose`` is six values (floats, CasADi
    expressions, or (n,) arrays with ``ops = numpy``), ``base`` and ``plat`` the joints as
    six ``(x, y, z)`` rows [m] (numbers, or CasADi entries), ``home_height`` [m].
    """
    x, y, z = pose[0], pose[1], pose[2] - home_height
    r0, r1, r2 = euler_rotation(pose[3], pose[4], pose[5], ops)
    out = []
    for (bx, by, bz), (px, py, pz) in zip(base, plat, strict=True):
        out.append(
            (
                x + (r0[0] * px + r0[1] * py + r0[2] * pz) - bx,
                y + (r1[0] * px + r1[1] * py + r1[2] * pz) - by,
                z + (r2[0] * px + r2[1] * py + r2[2] * pz) - bz,
            )
        )
    return out


def leg_lengths(
    pose: Sequence[Any], base: Any, plat: Any, home_height: Any, ops: Any = MATH_OPS
) -> list[Any]:
    """The six actuator lengths ``|v_i|`` [m] of :func:`leg_vectors`, over ``ops``."""
    return [
        ops.sqrt(vx * vx + vy * vy + vz * vz)
        for vx, vy, vz in leg_vectors(pose, base, plat, home_height, ops)
    ]


def stroke_use(
    lengths: Sequence[Any], home: Sequence[Any], lo: Any, hi: Any, ops: Any = MATH_OPS
) -> Any:
    """The largest actuator excursion from its neutral length as a fraction of the travel in
    that direction, ``max_i max((l_i - h_i) / (hi - h_i), (h_i - l_i) / (h_i - lo))``: 0 at
    neutral, 1 at an end of ``[lo, hi]`` [m], above 1 outside it.

    ``lengths`` and ``home`` are six values each (floats, CasADi expressions, or (n,) arrays
    with :data:`NUMPY_OPS`, which gives the (n,) uses).
    """
    use = None
    for ell, h in zip(lengths, home, strict=True):
        u = ops.fmax((ell - h) / (hi - h), (h - ell) / (h - lo))
        use = u if use is None else ops.fmax(use, u)
    return use


def rate_limit_step(
    target: Sequence[Any],
    cur: Sequence[Any],
    vel: Sequence[Any],
    lo: Any,
    hi: Any,
    dt: Any,
    a_max: Any,
    v_max: Any,
    ops: Any = MATH_OPS,
) -> tuple[list[Any], list[Any]]:
    """One sample of the actuator rate limiter, per actuator: the target clamped to
    ``[lo, hi]`` [m], the braking-curve speed bound, the acceleration limit ``a_max``
    [m/s^2] about the present velocity, the velocity limit ``v_max`` [m/s], and the band
    again. Returns the new lengths [m] and velocities [m/s].

    ``target`` must be finite (:meth:`ActuatorRateLimiter.step` holds a non-finite one).
    """
    fmin, fmax = ops.fmin, ops.fmax
    adt, adt2 = a_max * dt, a_max * dt * dt
    new, new_vel = [], []
    for tgt, c, v0 in zip(target, cur, vel, strict=True):
        err = fmin(fmax(tgt, lo), hi) - c
        d = ops.fabs(err)
        n = ops.floor((ops.sqrt(1.0 + 8.0 * d / adt2) - 1.0) / 2.0)
        n = ops.if_else(adt2 * n * (n + 1.0) / 2.0 > d, n - 1.0, n)  # round-off guard
        n = fmax(n, 0.0)
        vb = (d + adt2 * n * (n + 1.0) / 2.0) / ((n + 1.0) * dt)
        v = fmin(fmax(err / dt, -vb), vb)
        v = fmin(fmax(v, v0 - adt), v0 + adt)
        v = fmin(fmax(v, -v_max), v_max)
        out = fmin(fmax(c + v * dt, lo), hi)
        new.append(out)
        new_vel.append((out - c) / dt)
    return new, new_vel
