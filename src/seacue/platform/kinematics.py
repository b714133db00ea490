"""Inverse and forward kinematics of the Stewart platform.

Inverse kinematics (closed form, vectorised over poses):

.. math::
    l_i = \\left\\| t + R(\\phi, \\theta, \\psi)\\, p_i - b_i \\right\\|, \\qquad
    t = [x, y, z - h]

with ``h`` the home height and ``R = Rz(yaw) Ry(pitch) Rx(roll)``. Forward kinematics solves
the six equations ``l_i(q) = L_i`` for the pose ``q`` by Newton's method with the analytic
Jacobian. With the unit leg vector :math:`u_i = v_i / l_i` and the rotated platform joint
:math:`a_i = R p_i`,

.. math::
    \\frac{\\partial l_i}{\\partial [x, y, z]} = u_i^T, \\qquad
    \\frac{\\partial l_i}{\\partial \\theta_k} = u_i \\cdot (\\omega_k \\times a_i)
    = \\omega_k \\cdot (a_i \\times u_i),

where :math:`\\omega_k` is the world-frame axis of the k-th Euler rotation:
:math:`\\omega_{roll} = R_z R_y e_x = (c_\\psi c_\\theta, s_\\psi c_\\theta, -s_\\theta)`,
:math:`\\omega_{pitch} = R_z e_y = (-s_\\psi, c_\\psi, 0)`, :math:`\\omega_{yaw} = e_z`
(the columns of the Euler-rate matrix's inverse, Fossen 2021 eq. 2.41).

References
----------
B. Dasgupta, T. S. Mruthyunjaya, "The Stewart platform manipulator: a review",
*Mechanism and Machine Theory* 35 (2000) 15-40 (closed-form IK, Newton FK).
T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Wiley 2021,
sec. 2.2 (Euler ZYX angles and their rate matrix).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import lapack

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.legs import leg_lengths, leg_lengths_batch, leg_vectors

#: Newton steps of one compiled call (seacue.platform.forward.STEPS).
_FAST_STEPS = 3

__all__ = [
    "condition_number",
    "forward_kinematics",
    "inverse_kinematics",
    "leg_lengths",
    "leg_vectors",
    "length_jacobian",
]


def _poses(pose: ArrayLike) -> tuple[FloatArray, bool]:
    q = np.asarray(pose, dtype=np.float64)
    if q.shape == (6,):
        return q[None, :], True
    if q.ndim == 2 and q.shape[1] == 6:
        return q, False
    raise KinematicsError(f"pose must have shape (6,) or (n, 6), got {q.shape}")


def _joints(geometry: StewartGeometry) -> tuple[list[list[float]], list[list[float]]]:
    """The joints as nested lists (cached on the geometry: it is frozen)."""
    cached = getattr(geometry, "_joint_lists", None)
    if cached is None:
        cached = (geometry.base_joints.tolist(), geometry.platform_joints.tolist())
        object.__setattr__(geometry, "_joint_lists", cached)
    return cached


def _legs_one(geometry: StewartGeometry, q: Sequence[float]) -> tuple[FloatArray, FloatArray]:
    """Rotated platform joints ``a = R p`` and leg vectors ``v``, both (3, 6), for one pose."""
    base, plat = _joints(geometry)
    v = np.array(leg_vectors(q, base, plat, geometry.home_height)).T
    a = v + geometry.base_joints.T
    a[0] -= q[0]
    a[1] -= q[1]
    a[2] -= q[2] - geometry.home_height
    return a, v


def inverse_kinematics(geometry: StewartGeometry, pose: ArrayLike) -> FloatArray:
    """Actuator lengths for platform poses.

    Parameters
    ----------
    geometry : StewartGeometry
        The rig.
    pose : array_like, shape (6,) or (n, 6)
        ``[x, y, z, roll, pitch, yaw]`` relative to neutral [m, rad] (z down).

    Returns
    -------
    ndarray, shape (6,) or (n, 6)
        Joint-to-joint lengths [m]. Not checked against the stroke (see
        :meth:`StewartGeometry.within_stroke` and :mod:`seacue.platform.workspace`).

    Notes
    -----
    :func:`~seacue.platform.legs.leg_vector` is the formula: a single pose runs it on floats
    (:func:`~seacue.platform.legs.leg_lengths`), a batch once over all poses and legs with
    numpy broadcasting (:func:`~seacue.platform.legs.leg_lengths_batch`).
    """
    q, single = _poses(pose)
    base, plat = _joints(geometry)
    if single:
        return np.array(leg_lengths(q[0].tolist(), base, plat, geometry.home_height))
    return np.asarray(
        leg_lengths_batch(q, geometry.base_joints, geometry.platform_joints, geometry.home_height)
    )


def _jacobian(a: FloatArray, v: FloatArray, lengths: FloatArray, euler: FloatArray) -> FloatArray:
    """Length Jacobian (6, 6) from ``a = R p`` and leg vectors ``v`` (both (3, 6))."""
    u = v / lengths
    c = np.cross(a, u, axis=0)  # a_i x u_i, (3, 6)
    cp, sp = math.cos(euler[1]), math.sin(euler[1])
    cy, sy = math.cos(euler[2]), math.sin(euler[2])
    axes = np.array(((cy * cp, -sy, 0.0), (sy * cp, cy, 0.0), (-sp, 0.0, 1.0)))
    jac = np.empty((6, 6))
    jac[:, 0:3] = u.T
    jac[:, 3:6] = c.T @ axes
    return jac


def length_jacobian(geometry: StewartGeometry, pose: ArrayLike) -> FloatArray:
    """Analytic Jacobian ``d l / d pose`` at one pose; shape (6, 6), rows are actuators.

    Raises
    ------
    KinematicsError
        If ``pose`` is not one pose of shape (6,).
    """
    q = np.asarray(pose, dtype=np.float64)
    if q.shape != (6,):
        raise KinematicsError(f"length_jacobian takes one pose of shape (6,), got {q.shape}")
    a, v = _legs_one(geometry, q.tolist())
    return _jacobian(a, v, np.sqrt(np.einsum("ij,ij->j", v, v)), q[3:6])


def condition_number(geometry: StewartGeometry, pose: ArrayLike) -> float:
    """2-norm condition number of the length Jacobian at ``pose`` (``inf`` if singular).

    The Jacobian mixes metres and radians, so the number depends on units; compare it across
    poses of one rig (it grows without bound as the rig nears a singular configuration, where
    small length errors give large pose errors).
    """
    return float(np.linalg.cond(length_jacobian(geometry, pose)))


def forward_kinematics(
    geometry: StewartGeometry,
    lengths: ArrayLike,
    guess: ArrayLike | None = None,
    tol: float = 1e-12,
    max_iter: int = 50,
    compiled: bool = True,
) -> FloatArray:
    """The pose that gives ``lengths``, by Newton's method from ``guess`` (default: neutral).

    Parameters
    ----------
    geometry : StewartGeometry
        The rig.
    lengths : array_like, shape (6,)
        Actuator lengths [m].
    guess : array_like, shape (6,), optional
        Start pose; a recent pose (warm start) converges in two or three iterations.
    tol : float
        Stop when the largest length residual is below ``tol`` [m].
    max_iter : int
        Iteration limit.
    compiled : bool
        First try the compiled Newton steps of :mod:`seacue.platform.forward` (the same
        iteration in C; accepted only when its residual is below ``tol``, otherwise the Python
        iteration goes on from its result).

    Returns
    -------
    ndarray, shape (6,)
        The pose ``[x, y, z, roll, pitch, yaw]`` [m, rad].

    Raises
    ------
    KinematicsError
        If the lengths or the guess are not six finite values, the Jacobian is singular, or
        Newton's method does not converge within ``max_iter`` iterations.

    Notes
    -----
    The loop works on scalars and (3, 6) arrays and solves each Newton step with LAPACK
    ``dgesv`` directly, which keeps one warm-started solve at a few tens of microseconds; the
    compiled steps take a few microseconds.
    """
    target = np.asarray(lengths, dtype=np.float64)
    # A sum is finite only if every term is (NaN and inf propagate): one cheap check.
    if target.shape != (6,) or not math.isfinite(target.sum()):
        raise KinematicsError(f"lengths must be six finite values, got {target!r}")
    if guess is None:
        x = y = z = r = p = w = 0.0
    else:
        g = np.asarray(guess, dtype=np.float64)
        if g.shape != (6,) or not math.isfinite(g.sum()):
            raise KinematicsError(f"guess must be six finite values, got {g!r}")
        x, y, z, r, p, w = g.tolist()
    if compiled and max_iter >= _FAST_STEPS:
        from seacue.platform.forward import compiled_fk

        fast = compiled_fk(geometry)
        if fast is not None:
            q, res = fast(target, np.array((x, y, z, r, p, w)))
            if res < tol:
                return q
            if math.isfinite(res) and res < 1e-3:  # close: go on from there
                x, y, z, r, p, w = q.tolist()
    # The transposed Jacobian, C-ordered: its .T is the Jacobian in Fortran order, which
    # LAPACK takes without a copy.
    jt = np.empty((6, 6))
    dgesv = lapack.dgesv
    einsum, sqrt = np.einsum, np.sqrt
    step_tol = 0.1 * math.sqrt(tol)
    residual = math.inf
    for _ in range(max_iter):
        cp, sp = math.cos(p), math.sin(p)
        cy, sy = math.cos(w), math.sin(w)
        a, v = _legs_one(geometry, (x, y, z, r, p, w))
        ell = sqrt(einsum("ij,ij->j", v, v))
        err = ell - target
        residual = float(np.abs(err).max())
        if residual < tol:
            return np.array((x, y, z, r, p, w))
        if not residual < 1e300:  # NaN or inf: diverged
            break
        u = v / ell
        a0, a1, a2 = a
        u0, u1, u2 = u
        c0 = a1 * u2 - a2 * u1
        c1 = a2 * u0 - a0 * u2
        c2 = a0 * u1 - a1 * u0
        jt[0:3] = u
        jt[3] = (cy * cp) * c0 + (sy * cp) * c1 - sp * c2
        jt[4] = cy * c1 - sy * c0
        jt[5] = c2
        _, _, dq, info = dgesv(jt.T, err)
        if info != 0:
            raise KinematicsError(
                f"forward kinematics hit a singular Jacobian at pose {[x, y, z, r, p, w]}"
            )
        d = dq.tolist()
        x -= d[0]
        y -= d[1]
        z -= d[2]
        r -= d[3]
        p -= d[4]
        w -= d[5]
        # Newton converges quadratically: after a step of size s the residual is about
        # C s^2 with C of order 1/l (the lengths' second derivatives), so a step below
        # step_tol = 0.1 sqrt(tol) leaves a residual far below tol and the check that would
        # cost one more evaluation of the lengths can be skipped.
        if max(abs(e) for e in d) < step_tol:
            return np.array((x, y, z, r, p, w))
    raise KinematicsError(
        f"forward kinematics did not converge in {max_iter} iterations "
        f"(largest length residual {residual:.3g} m) for lengths {target.tolist()}"
    )
