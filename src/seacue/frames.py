"""Reference frames, rotations and geodetic conversions.

Conventions (kept by every module of seacue):

- World frame NED: x north, y east, z down. Body and platform frames FRD: x forward (bow),
  y right (starboard), z down. All right-handed.
- Attitude as Euler ZYX angles ``(roll, pitch, yaw)`` [rad] with
  ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` mapping body coordinates to world coordinates.
- Specific force ``f = R^T (a_world - g_world)`` with ``g_world = (0, 0, +G)``, so a body at
  rest and level feels ``f = (0, 0, -G)``.

Every numpy function is vectorised: leading axes broadcast, the last axis (or the last two for
matrices) holds the vector (or matrix). :func:`euler_rotation` and :func:`euler_rates` are the
formulas themselves, written once over an ``ops`` backend (:mod:`seacue.compiled.ops`): plain
floats, CasADi expressions for the compiled steps, or numpy arrays element by element (pass
``numpy`` itself as ``ops``); every other rotation in seacue is built from them.

References
----------
T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Wiley 2021,
ch. 2 (Euler ZYX, the Euler-rate matrix T(Theta) eq. 2.41, NED and ECEF frames).
National Imagery and Mapping Agency, *Department of Defense World Geodetic System 1984*,
TR8350.2, 3rd ed. (the WGS-84 ellipsoid constants).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.compiled.ops import MATH_OPS

__all__ = [
    "WGS84_A",
    "WGS84_F",
    "G",
    "body_rates",
    "body_rates_from_euler_rates",
    "cross",
    "ecef_to_geodetic",
    "enu_to_geodetic",
    "euler_from_matrix",
    "euler_rate_matrix",
    "euler_rates",
    "euler_rates_from_body_rates",
    "euler_rotation",
    "euler_to_matrix",
    "geodetic_to_ecef",
    "geodetic_to_enu",
    "geodetic_to_ned",
    "ned_to_geodetic",
    "rot_x",
    "rot_y",
    "rot_z",
    "skew",
    "specific_force",
    "wrap_angle",
]

#: Standard gravity [m/s^2] (CGPM 1901, also ISO 80000-3).
G = 9.80665
#: WGS-84 semi-major axis [m].
WGS84_A = 6378137.0
#: WGS-84 flattening [-].
WGS84_F = 1.0 / 298.257223563
_WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def _last_axis(x: ArrayLike, k: int, name: str) -> FloatArray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 0 or a.shape[-1] != k:
        raise ValueError(f"{name} must have shape (..., {k}), got {a.shape}")
    return a


def rot_x(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about x by ``angle`` [rad]; shape (..., 3, 3)."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([one, zero, zero], -1), np.stack([zero, c, -s], -1), np.stack([zero, s, c], -1)],
        -2,
    )


def rot_y(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about y by ``angle`` [rad]; shape (..., 3, 3)."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([c, zero, s], -1), np.stack([zero, one, zero], -1), np.stack([-s, zero, c], -1)],
        -2,
    )


def rot_z(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about z by ``angle`` [rad]; shape (..., 3, 3)."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([c, -s, zero], -1), np.stack([s, c, zero], -1), np.stack([zero, zero, one], -1)],
        -2,
    )


Rows = tuple[tuple[Any, Any, Any], tuple[Any, Any, Any], tuple[Any, Any, Any]]


def euler_rotation(roll: Any, pitch: Any, yaw: Any, ops: Any = MATH_OPS) -> Rows:
    """The body-to-world rotation ``R = Rz(yaw) Ry(pitch) Rx(roll)`` as three rows.

    The one definition of the Euler ZYX rotation: ``ops`` supplies ``cos`` and ``sin``
    (:data:`~seacue.compiled.ops.MATH_OPS` for floats, :data:`~seacue.compiled.ops.CASADI_OPS`
    for CasADi expressions, ``numpy`` for arrays of angles [rad], element by element).
    """
    cr, sr = ops.cos(roll), ops.sin(roll)
    cp, sp = ops.cos(pitch), ops.sin(pitch)
    cy, sy = ops.cos(yaw), ops.sin(yaw)
    return (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )


def euler_rates(roll: Any, pitch: Any, omega: Any, ops: Any = MATH_OPS) -> tuple[Any, Any, Any]:
    """``d(euler)/dt = T(roll, pitch) omega`` [rad/s] (Fossen eq. 2.41) over ``ops``, for the
    body rates ``omega = (p, q, r)``; see :func:`euler_rate_matrix`."""
    p, q, r = omega[0], omega[1], omega[2]
    cr, sr = ops.cos(roll), ops.sin(roll)
    cp, sp = ops.cos(pitch), ops.sin(pitch)
    a = sr * q + cr * r
    return (p + a * (sp / cp), cr * q - sr * r, a / cp)


def euler_to_matrix(euler: ArrayLike) -> FloatArray:
    """Body-to-world rotation ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Parameters
    ----------
    euler : array_like, shape (..., 3)
        ``(roll, pitch, yaw)`` [rad].

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Rotation matrices; ``v_world = R @ v_body``.
    """
    e = _last_axis(euler, 3, "euler")
    rows = euler_rotation(e[..., 0], e[..., 1], e[..., 2], np)
    r = np.empty((*e.shape[:-1], 3, 3))
    for i in range(3):
        for j in range(3):
            r[..., i, j] = rows[i][j]
    return r


def euler_from_matrix(r: ArrayLike) -> FloatArray:
    """Euler ZYX angles ``(roll, pitch, yaw)`` [rad] of a body-to-world rotation.

    Pitch is returned in [-pi/2, pi/2], roll and yaw in (-pi, pi]. At pitch = +-pi/2 (gimbal
    lock) the split between roll and yaw is not unique; roll is then returned as 0.
    """
    m = np.asarray(r, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (3, 3):
        raise ValueError(f"rotation must have shape (..., 3, 3), got {m.shape}")
    pitch = -np.arcsin(np.clip(m[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(m[..., 2, 1], m[..., 2, 2])
    yaw = np.arctan2(m[..., 1, 0], m[..., 0, 0])
    lock = np.hypot(m[..., 2, 1], m[..., 2, 2]) < 1e-12
    if np.any(lock):
        roll = np.where(lock, 0.0, roll)
        yaw = np.where(lock, np.arctan2(-m[..., 0, 1], m[..., 1, 1]), yaw)
    return np.stack([roll, pitch, yaw], -1)


def euler_rate_matrix(euler: ArrayLike) -> FloatArray:
    """Euler-rate matrix ``T`` with ``d(euler)/dt = T @ omega_body`` (Fossen eq. 2.41).

    .. math::
        T = \\begin{bmatrix} 1 & s_\\phi t_\\theta & c_\\phi t_\\theta \\\\
        0 & c_\\phi & -s_\\phi \\\\ 0 & s_\\phi / c_\\theta & c_\\phi / c_\\theta \\end{bmatrix}

    Singular at pitch = +-pi/2. Shape (..., 3, 3); ``euler`` shape (..., 3) (only roll and pitch
    are used).
    """
    e = _last_axis(euler, 3, "euler")
    cr, sr = np.cos(e[..., 0]), np.sin(e[..., 0])
    cp, tp = np.cos(e[..., 1]), np.tan(e[..., 1])
    t = np.zeros((*e.shape[:-1], 3, 3))
    t[..., 0, 0] = 1.0
    t[..., 0, 1] = sr * tp
    t[..., 0, 2] = cr * tp
    t[..., 1, 1] = cr
    t[..., 1, 2] = -sr
    t[..., 2, 1] = sr / cp
    t[..., 2, 2] = cr / cp
    return t


def euler_rates_from_body_rates(euler: ArrayLike, omega_body: ArrayLike) -> FloatArray:
    """``d(euler)/dt = T(euler) @ omega_body`` [rad/s]; shapes (..., 3)."""
    w = _last_axis(omega_body, 3, "omega_body")
    return np.einsum("...ij,...j->...i", euler_rate_matrix(euler), w)


def body_rates(roll: Any, pitch: Any, euler_dot: Any, ops: Any = MATH_OPS) -> tuple[Any, Any, Any]:
    """``omega = T^-1(roll, pitch) d(euler)/dt`` [rad/s] over ``ops`` (the inverse of
    :func:`euler_rates`; the one definition, used by the bridge motion's CasADi graph and by
    :func:`body_rates_from_euler_rates`).

    .. math::
        \\omega = \\begin{bmatrix} \\dot\\phi - \\dot\\psi s_\\theta \\\\
        \\dot\\theta c_\\phi + \\dot\\psi c_\\theta s_\\phi \\\\
        -\\dot\\theta s_\\phi + \\dot\\psi c_\\theta c_\\phi \\end{bmatrix}
    """
    cr, sr = ops.cos(roll), ops.sin(roll)
    cp, sp = ops.cos(pitch), ops.sin(pitch)
    d0, d1, d2 = euler_dot[0], euler_dot[1], euler_dot[2]
    return (d0 - d2 * sp, d1 * cr + d2 * cp * sr, -d1 * sr + d2 * cp * cr)


def body_rates_from_euler_rates(euler: ArrayLike, euler_dot: ArrayLike) -> FloatArray:
    """Body angular velocity ``omega = T^-1(euler) @ d(euler)/dt`` [rad/s]; shapes (..., 3)
    (:func:`body_rates` on arrays)."""
    e = _last_axis(euler, 3, "euler")
    d = _last_axis(euler_dot, 3, "euler_dot")
    return np.stack(body_rates(e[..., 0], e[..., 1], np.moveaxis(d, -1, 0), np), -1)


def cross(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Cross product over the last axis (shapes (..., 3), broadcast); a lean ``numpy.cross``."""
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    return np.stack(
        [
            x[..., 1] * y[..., 2] - x[..., 2] * y[..., 1],
            x[..., 2] * y[..., 0] - x[..., 0] * y[..., 2],
            x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0],
        ],
        -1,
    )


def skew(v: ArrayLike) -> FloatArray:
    """Cross-product matrix ``S(v)`` with ``S(v) @ w == cross(v, w)``; shape (..., 3, 3)."""
    a = _last_axis(v, 3, "v")
    s = np.zeros((*a.shape[:-1], 3, 3))
    s[..., 0, 1], s[..., 0, 2] = -a[..., 2], a[..., 1]
    s[..., 1, 0], s[..., 1, 2] = a[..., 2], -a[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -a[..., 1], a[..., 0]
    return s


def specific_force(a_world: ArrayLike, euler: ArrayLike, g: float = G) -> FloatArray:
    """Specific force in body axes ``f = R^T (a_world - (0, 0, g))`` [m/s^2].

    Parameters
    ----------
    a_world : array_like, shape (..., 3)
        Kinematic acceleration of the point in the NED world frame [m/s^2].
    euler : array_like, shape (..., 3)
        Attitude ``(roll, pitch, yaw)`` [rad].
    g : float
        Gravitational acceleration [m/s^2], positive (points down in NED).

    Returns
    -------
    ndarray, shape (..., 3)
        Specific force in body FRD axes; ``(0, 0, -g)`` at rest and level.
    """
    a = _last_axis(a_world, 3, "a_world")
    r = euler_to_matrix(euler)
    rel = a - np.array([0.0, 0.0, g])
    return np.einsum("...ji,...j->...i", r, rel)


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Wrap angles [rad] to (-pi, pi]."""
    a = np.asarray(angle, dtype=np.float64)
    w = np.remainder(a + np.pi, 2.0 * np.pi) - np.pi
    return np.where(w == -np.pi, np.pi, w)


# --- geodetic -------------------------------------------------------------------------------


def geodetic_to_ecef(lat: ArrayLike, lon: ArrayLike, alt: ArrayLike) -> FloatArray:
    """WGS-84 geodetic ``(lat, lon)`` [rad] and ellipsoidal height ``alt`` [m] to ECEF [m].

    Returns shape (..., 3).
    """
    la, lo, h = (np.asarray(v, dtype=np.float64) for v in (lat, lon, alt))
    sl, cl = np.sin(la), np.cos(la)
    n = WGS84_A / np.sqrt(1.0 - _WGS84_E2 * sl * sl)
    return np.stack(
        [(n + h) * cl * np.cos(lo), (n + h) * cl * np.sin(lo), (n * (1.0 - _WGS84_E2) + h) * sl],
        -1,
    )


def ecef_to_geodetic(xyz: ArrayLike) -> FloatArray:
    """ECEF [m] to WGS-84 ``(lat [rad], lon [rad], alt [m])``, shape (..., 3).

    Bowring's iteration, converged to far below a millimetre for points near the surface.
    """
    p = _last_axis(xyz, 3, "xyz")
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    lon = np.arctan2(y, x)
    rho = np.hypot(x, y)
    lat = np.arctan2(z, rho * (1.0 - _WGS84_E2))
    for _ in range(6):
        sl = np.sin(lat)
        n = WGS84_A / np.sqrt(1.0 - _WGS84_E2 * sl * sl)
        lat = np.arctan2(z + _WGS84_E2 * n * sl, rho)
    sl, cl = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - _WGS84_E2 * sl * sl)
    # Height formula valid at all latitudes (no division by cos(lat)).
    alt = rho * cl + z * sl - WGS84_A * np.sqrt(1.0 - _WGS84_E2 * sl * sl)
    return np.stack([lat, lon, alt], -1)


def _ecef_to_ned_matrix(lat0: float, lon0: float) -> FloatArray:
    sl, cl = np.sin(lat0), np.cos(lat0)
    so, co = np.sin(lon0), np.cos(lon0)
    return np.array(
        [[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]], dtype=np.float64
    )


def geodetic_to_ned(
    lat: ArrayLike,
    lon: ArrayLike,
    alt: ArrayLike,
    lat0: float,
    lon0: float,
    alt0: float = 0.0,
) -> FloatArray:
    """Geodetic points to local NED [m] about the reference ``(lat0, lon0, alt0)``.

    Angles in radians, heights in metres. Returns shape (..., 3) ``(north, east, down)``.
    """
    d = geodetic_to_ecef(lat, lon, alt) - geodetic_to_ecef(lat0, lon0, alt0)
    return np.einsum("ij,...j->...i", _ecef_to_ned_matrix(lat0, lon0), d)


def ned_to_geodetic(ned: ArrayLike, lat0: float, lon0: float, alt0: float = 0.0) -> FloatArray:
    """Local NED [m] about ``(lat0, lon0, alt0)`` to geodetic ``(lat, lon, alt)``, (..., 3)."""
    n = _last_axis(ned, 3, "ned")
    ecef = geodetic_to_ecef(lat0, lon0, alt0) + np.einsum(
        "ji,...j->...i", _ecef_to_ned_matrix(lat0, lon0), n
    )
    return ecef_to_geodetic(ecef)


def geodetic_to_enu(
    lat: ArrayLike,
    lon: ArrayLike,
    alt: ArrayLike,
    lat0: float,
    lon0: float,
    alt0: float = 0.0,
) -> FloatArray:
    """Geodetic points to local ENU [m] ``(east, north, up)``; see :func:`geodetic_to_ned`."""
    ned = geodetic_to_ned(lat, lon, alt, lat0, lon0, alt0)
    return np.stack([ned[..., 1], ned[..., 0], -ned[..., 2]], -1)


def enu_to_geodetic(enu: ArrayLike, lat0: float, lon0: float, alt0: float = 0.0) -> FloatArray:
    """Local ENU [m] about ``(lat0, lon0, alt0)`` to geodetic ``(lat, lon, alt)``, (..., 3)."""
    e = _last_axis(enu, 3, "enu")
    return ned_to_geodetic(np.stack([e[..., 1], e[..., 0], -e[..., 2]], -1), lat0, lon0, alt0)
