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

from collections.abc import Callable, Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np

from seacue.compiled.ops import MATH_OPS
from seacue.frames import euler_rotation

__all__ = [
    "NUMPY_OPS",
    "leg_lengths",
    "leg_lengths_batch",
    "leg_vector",
    "leg_vectors",
    "rate_limit_step",
    "stroke_use",
]

#: The operations these formulas use, on numpy arrays element by element (NaN propagates, as
#: with ``max`` on floats).
NUMPY_OPS = SimpleNamespace(
    sqrt=np.sqrt, sin=np.sin, cos=np.cos, fmax=np.maximum, fmin=np.minimum, fabs=np.abs
)


def _dot3(row: Sequence[Any], joint: Sequence[Any]) -> Any:
    return row[0] * joint[0] + row[1] * joint[1] + row[2] * joint[2]


def leg_vector(
    x: Any,
    y: Any,
    z: Any,
    rot: Any,
    joint_b: Sequence[Any],
    joint_p: Any,
    dot: Callable[[Any, Any], Any] = _dot3,
) -> tuple[Any, Any, Any]:
    """One leg vector ``v = [x, y, z] + R p - b`` [m] over any arithmetic: ``x, y, z`` the
    translation with the home height taken off, ``rot`` the rows of ``R``
    (:func:`~seacue.frames.euler_rotation`), ``joint_b`` and ``joint_p`` the two joints'
    ``(x, y, z)``, ``dot(row, p)`` a row of ``R`` times ``p``.

    The one definition of the inverse kinematics. Its operands are floats or CasADi
    expressions for one leg, or numpy arrays for all legs of n poses at once
    (:func:`leg_lengths_batch`: a row of ``R`` over n poses times the joints (3, 6) is one
    matrix product).
    """
    r0, r1, r2 = rot
    return (
        x + dot(r0, joint_p) - joint_b[0],
        y + dot(r1, joint_p) - joint_b[1],
        z + dot(r2, joint_p) - joint_b[2],
    )


def leg_vectors(
    pose: Sequence[Any], base: Any, plat: Any, home_height: Any, ops: Any = MATH_OPS
) -> list[tuple[Any, Any, Any]]:
    """The leg vectors ``v_i = [x, y, z - h] + R(roll, pitch, yaw) p_i - b_i`` over ``ops``
    (:func:`leg_vector` for each leg): ``pose`` is six values (floats or CasADi
    expressions), ``base`` and ``plat`` the joints as six ``(x, y, z)`` rows [m] (numbers, or
    CasADi entries), ``home_height`` [m].
    """
    rot = euler_rotation(pose[3], pose[4], pose[5], ops)
    x, y, z = pose[0], pose[1], pose[2] - home_height
    return [leg_vector(x, y, z, rot, b, p) for b, p in zip(base, plat, strict=True)]


def _dot_rows(row: Sequence[Any], joints: Any) -> Any:
    return np.column_stack(row) @ joints  # (n, 3) @ (3, 6)


def leg_lengths_batch(
    poses: Any, base_joints: Any, platform_joints: Any, home_height: float
) -> Any:
    """The lengths (n, 6) [m] of poses (n, 6): :func:`leg_vector` evaluated once with numpy,
    the poses as (n, 1) columns against the joints (6, 3) as rows."""
    q = np.asarray(poses, dtype=np.float64)
    rot = euler_rotation(q[:, 3], q[:, 4], q[:, 5], np)
    vx, vy, vz = leg_vector(
        q[:, 0:1],
        q[:, 1:2],
        q[:, 2:3] - home_height,
        rot,
        base_joints.T,
        platform_joints.T,
        _dot_rows,
    )
    return np.sqrt(vx * vx + vy * vy + vz * vz)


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
