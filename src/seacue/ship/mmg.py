"""The MMG standard method: hull, propeller and rudder forces of a manoeuvring ship.

Forces follow Yasukawa & Yoshimura (2015), in midship-fixed axes (origin ``O`` at midship on
the still waterline, x forward, y starboard, z down), with sway velocity ``v`` taken at
midship:

.. math::
    U &= \\sqrt{u^2 + v^2}, \\quad \\beta = \\tan^{-1}(-v/u), \\quad
    v' = v/U, \\quad r' = r L / U \\\\
    X_H &= \\tfrac12 \\rho L d U^2 (-R'_0 + X'_{vv} v'^2 + X'_{vr} v' r' + X'_{rr} r'^2
           + X'_{vvvv} v'^4) \\\\
    Y_H &= \\tfrac12 \\rho L d U^2 (Y'_v v' + Y'_r r' + Y'_{vvv} v'^3 + Y'_{vvr} v'^2 r'
           + Y'_{vrr} v' r'^2 + Y'_{rrr} r'^3) \\\\
    N_H &= \\tfrac12 \\rho L^2 d U^2 (N'_v v' + \\dots + N'_{rrr} r'^3) \\\\
    X_P &= (1 - t_P) \\rho n_P^2 D_P^4 K_T(J_P), \\quad K_T = k_0 + k_1 J + k_2 J^2,
    \\quad J_P = u (1 - w_P) / (n_P D_P) \\\\
    1 - w_P &= (1 - w_{P0}) [1 + (1 - e^{-C_1 |\\beta_P|})(C_2 - 1)],
    \\quad \\beta_P = \\beta - x'_P r' \\\\
    X_R &= -(1 - t_R) F_N \\sin\\delta, \\quad Y_R = -(1 + a_H) F_N \\cos\\delta, \\quad
    N_R = -(x_R + a_H x_H) F_N \\cos\\delta \\\\
    F_N &= \\tfrac12 \\rho A_R U_R^2 f_\\alpha \\sin\\alpha_R, \\quad
    \\alpha_R = \\delta - \\tan^{-1}(v_R / u_R) \\\\
    u_R &= \\varepsilon u (1 - w_P) \\sqrt{\\eta \\{1 + \\kappa(\\sqrt{1 + 8 K_T/(\\pi J_P^2)}
           - 1)\\}^2 + 1 - \\eta}, \\quad v_R = U \\gamma_R \\beta_R,
    \\quad \\beta_R = \\beta - l'_R r'

``delta > 0`` (trailing edge to starboard) gives ``F_N > 0``, ``Y_R < 0``, ``N_R > 0``: the
ship turns to starboard.

Forms used here that are equal to the paper's but regular where its forms divide by zero:
``K_T n_P^2 D_P^4`` is expanded as ``k0 n^2 D^4 + k1 n D^3 u_P + k2 D^2 u_P^2`` with
``u_P = u (1 - w_P)``, so thrust and ``u_R`` stay finite at ``n_P = 0`` or ``u = 0``;
``F_N`` is written as ``1/2 rho A_R f_alpha U_R (u_R sin delta - v_R cos delta)`` (the same as
``U_R^2 sin alpha_R``) and ``U`` is regularised by a speed floor ``u_floor`` (1e-4 sqrt(g L))
inside the non-dimensional velocities only (a relative change below 1e-6 at Fn >= 0.1), so
the hull forces vanish smoothly at rest.

Every formula here is written once against an ``ops`` namespace (``math`` for plain Python
floats, CasADi for symbolic expressions), so the compiled model and the plain-Python reference
evaluate the same equations.

References
----------
H. Yasukawa, Y. Yoshimura, "Introduction of MMG standard method for ship maneuvering
predictions", *J. Mar. Sci. Technol.* 20 (2015) 37-52, doi:10.1007/s00773-014-0293-y
(equations 1-41; KVLCC2 coefficients of its Tables 1-4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from seacue.compiled.ops import MATH_OPS
from seacue.errors import SeacueError
from seacue.frames import G

__all__ = [
    "HullCoefficients",
    "PropellerParams",
    "RudderParams",
    "mmg_forces",
    "propeller_wake_factor",
    "self_propulsion_rps",
]


def _finite(obj: Any, names: tuple[str, ...] | None = None) -> None:
    for f in fields(obj):
        if names is not None and f.name not in names:
            continue
        v = getattr(obj, f.name)
        if isinstance(v, float | int) and not math.isfinite(float(v)):
            raise SeacueError(f"{type(obj).__name__}.{f.name} must be finite, got {v}")


def _positive(obj: Any, *names: str) -> None:
    for n in names:
        v = float(getattr(obj, n))
        if not (math.isfinite(v) and v > 0.0):
            raise SeacueError(f"{type(obj).__name__}.{n} must be finite and > 0, got {v}")


@dataclass(frozen=True)
class HullCoefficients:
    """Non-dimensional hull coefficients of the MMG method.

    Forces are made non-dimensional by ``1/2 rho L d U^2``, the yaw moment by
    ``1/2 rho L^2 d U^2``, the added masses ``m_x, m_y`` by ``1/2 rho L^2 d`` and the added yaw
    inertia ``J_z`` by ``1/2 rho L^4 d`` (Yasukawa & Yoshimura 2015, section 2).

    Parameters
    ----------
    m_x, m_y, J_z : float
        Added masses in surge and sway and added yaw inertia [-].
    R_0 : float
        Straight-ahead resistance coefficient [-] (> 0).
    X_vv, X_vr, X_rr, X_vvvv : float
        Surge derivatives [-].
    Y_v, Y_r, Y_vvv, Y_vvr, Y_vrr, Y_rrr : float
        Sway derivatives [-].
    N_v, N_r, N_vvv, N_vvr, N_vrr, N_rrr : float
        Yaw derivatives [-].
    """

    m_x: float
    m_y: float
    J_z: float
    R_0: float
    X_vv: float
    X_vr: float
    X_rr: float
    X_vvvv: float
    Y_v: float
    Y_r: float
    Y_vvv: float
    Y_vvr: float
    Y_vrr: float
    Y_rrr: float
    N_v: float
    N_r: float
    N_vvv: float
    N_vvr: float
    N_vrr: float
    N_rrr: float

    def __post_init__(self) -> None:
        _finite(self)
        _positive(self, "R_0")
        for n in ("m_x", "m_y", "J_z"):
            if getattr(self, n) < 0.0:
                raise SeacueError(f"HullCoefficients.{n} must be >= 0, got {getattr(self, n)}")


@dataclass(frozen=True)
class PropellerParams:
    """Propeller and wake of the MMG method.

    Parameters
    ----------
    D_P : float
        Propeller diameter [m].
    t_P : float
        Thrust deduction factor [-], in [0, 1).
    w_P0 : float
        Wake fraction at the propeller in straight motion [-], in [0, 1).
    k0, k1, k2 : float
        Open-water thrust coefficient ``K_T = k0 + k1 J + k2 J^2`` [-].
    C1 : float
        Wake change coefficient in manoeuvring [-].
    C2_plus, C2_minus : float
        Wake change coefficient for ``beta_P > 0`` and ``beta_P < 0`` [-].
    x_P : float
        Effective longitudinal position of the propeller ``x_P / L`` [-] (in ``beta_P``).
    """

    D_P: float
    t_P: float
    w_P0: float
    k0: float
    k1: float
    k2: float
    C1: float
    C2_plus: float
    C2_minus: float
    x_P: float

    def __post_init__(self) -> None:
        _finite(self)
        _positive(self, "D_P", "k0")
        for n in ("t_P", "w_P0"):
            v = getattr(self, n)
            if not 0.0 <= v < 1.0:
                raise SeacueError(f"PropellerParams.{n} must be in [0, 1), got {v}")


@dataclass(frozen=True)
class RudderParams:
    """Rudder of the MMG method and its steering gear.

    Parameters
    ----------
    A_R : float
        Movable rudder area [m^2].
    H_R : float
        Rudder span [m]; ``eta = D_P / H_R``.
    t_R : float
        Steering resistance deduction factor [-].
    a_H : float
        Rudder force increase factor [-].
    x_H : float
        Acting point of the additional lateral force ``x_H / L`` [-].
    x_R : float
        Rudder position ``x_R / L`` [-] (-0.5: at the aft perpendicular).
    gamma_R_minus, gamma_R_plus : float
        Flow straightening coefficient for ``beta_R < 0`` and ``beta_R > 0`` [-].
    l_R : float
        Effective longitudinal rudder position in ``beta_R``, ``l_R / L`` [-].
    epsilon : float
        Wake ratio ``(1 - w_R) / (1 - w_P)`` [-].
    kappa : float
        Propeller-race constant in ``u_R`` [-].
    f_alpha : float
        Rudder lift gradient coefficient [-].
    rate : float
        Steering-gear rate limit [rad/s].
    max_angle : float
        Largest rudder angle [rad].
    """

    A_R: float
    H_R: float
    t_R: float
    a_H: float
    x_H: float
    x_R: float
    gamma_R_minus: float
    gamma_R_plus: float
    l_R: float
    epsilon: float
    kappa: float
    f_alpha: float
    rate: float
    max_angle: float

    def __post_init__(self) -> None:
        _finite(self)
        _positive(self, "A_R", "H_R", "epsilon", "f_alpha", "rate", "max_angle")
        if not 0.0 <= self.kappa <= 1.0:
            raise SeacueError(f"RudderParams.kappa must be in [0, 1], got {self.kappa}")


def propeller_wake_factor(beta_p: Any, prop: Any, ops: Any = MATH_OPS) -> Any:
    """``1 - w_P = (1 - w_P0) [1 + (1 - exp(-C1 |beta_P|)) (C2 - 1)]`` (eq. 16) [-].

    ``C2`` is ``C2_plus`` for ``beta_P > 0`` and ``C2_minus`` otherwise.
    """
    c2 = ops.if_else(beta_p > 0.0, prop.C2_plus, prop.C2_minus)
    return (1.0 - prop.w_P0) * (1.0 + (1.0 - ops.exp(-prop.C1 * ops.fabs(beta_p))) * (c2 - 1.0))


def mmg_forces(
    u: Any,
    v: Any,
    r: Any,
    delta: Any,
    n_p: Any,
    *,
    length: Any,
    draught: Any,
    rho: Any,
    hull: Any,
    prop: Any,
    rudder: Any,
    ops: Any = MATH_OPS,
    sin_delta: Any = None,
    cos_delta: Any = None,
) -> tuple[Any, Any, Any, Any]:
    """Hull, propeller and rudder forces of the MMG standard method.

    Parameters
    ----------
    u, v, r : float or casadi.SX
        Surge [m/s], sway at midship [m/s] (both relative to the water) and yaw rate [rad/s].
    delta : float or casadi.SX
        Rudder angle [rad].
    n_p : float or casadi.SX
        Propeller revolutions [1/s], >= 0.
    length, draught, rho : float or casadi.SX
        ``L_pp`` [m], draught ``d`` [m], water density [kg/m^3].
    hull, prop, rudder : HullCoefficients, PropellerParams, RudderParams
        The coefficient sets (or objects with their attributes as CasADi symbols: the
        compiled model takes the ship as a run-time input).
    ops : namespace
        :data:`MATH_OPS` or :data:`CASADI_OPS`.
    sin_delta, cos_delta : float or casadi.SX, optional
        ``sin(delta)`` and ``cos(delta)`` if the caller has them already.

    Returns
    -------
    tuple
        ``(X, Y, N, Y_R)``: surge force [N], sway force [N], yaw moment about midship [N m],
        and the rudder's share of the sway force [N] (for the roll moment).

    Notes
    -----
    The drift angle is evaluated with ``atan2(-v, u)``, which equals ``atan(-v/u)`` for
    ``u > 0`` and stays defined when the ship moves astern.
    """
    L, d = length, draught
    h, p, ru = hull, prop, rudder
    u_floor = 1e-4 * ops.sqrt(G * L)
    U2 = u * u + v * v
    U = ops.sqrt(U2 + u_floor * u_floor)
    vd = v / U
    rd = r * L / U
    beta = ops.atan2(-v, u)
    q = 0.5 * rho * L * d * U2
    X_H = q * (-h.R_0 + h.X_vv * vd * vd + h.X_vr * vd * rd + h.X_rr * rd * rd + h.X_vvvv * vd**4)
    Y_H = q * (
        h.Y_v * vd
        + h.Y_r * rd
        + h.Y_vvv * vd**3
        + h.Y_vvr * vd * vd * rd
        + h.Y_vrr * vd * rd * rd
        + h.Y_rrr * rd**3
    )
    N_H = (
        q
        * L
        * (
            h.N_v * vd
            + h.N_r * rd
            + h.N_vvv * vd**3
            + h.N_vvr * vd * vd * rd
            + h.N_vrr * vd * rd * rd
            + h.N_rrr * rd**3
        )
    )
    # Propeller: wake in manoeuvring (eq. 16) and thrust without dividing by n_P.
    one_w = propeller_wake_factor(beta - p.x_P * rd, p, ops)
    u_p = u * one_w
    D = p.D_P
    nd = n_p * D
    kt_n2d2 = p.k0 * nd * nd + p.k1 * nd * u_p + p.k2 * u_p * u_p  # K_T (n D)^2 [m^2/s^2]
    X_P = (1.0 - p.t_P) * rho * D * D * kt_n2d2
    # Rudder inflow (eq. 35) in the regular form (1 - kappa) u_P + kappa sqrt(u_P^2 + 8 ...).
    eta = D / ru.H_R
    race = ops.sqrt(ops.fmax(u_p * u_p + 8.0 * kt_n2d2 / math.pi, 0.0))
    u_race = (1.0 - ru.kappa) * u_p + ru.kappa * race
    u_R = ru.epsilon * ops.sqrt(eta * u_race * u_race + (1.0 - eta) * u_p * u_p)
    beta_r = beta - ru.l_R * rd
    gamma = ops.if_else(beta_r < 0.0, ru.gamma_R_minus, ru.gamma_R_plus)
    v_R = U * gamma * beta_r
    U_R = ops.sqrt(u_R * u_R + v_R * v_R)
    sd = ops.sin(delta) if sin_delta is None else sin_delta
    cd = ops.cos(delta) if cos_delta is None else cos_delta
    F_N = 0.5 * rho * ru.A_R * ru.f_alpha * U_R * (u_R * sd - v_R * cd)
    X_R = -(1.0 - ru.t_R) * F_N * sd
    Y_R = -(1.0 + ru.a_H) * F_N * cd
    N_R = -(ru.x_R + ru.a_H * ru.x_H) * L * F_N * cd
    return X_H + X_P + X_R, Y_H + Y_R, N_H + N_R, Y_R


def self_propulsion_rps(
    speed: float,
    *,
    length: float,
    draught: float,
    rho: float,
    hull: HullCoefficients,
    prop: PropellerParams,
    rudder: RudderParams,
    external_x: float = 0.0,
) -> float:
    """Propeller revolutions [1/s] that balance the resistance at ``speed`` [m/s].

    Solves ``X_H + X_P + X_R + external_x = 0`` at ``u = speed``, ``v = r = delta = 0`` by
    bisection on ``n_P`` in ``[0, 1000 speed / D_P]`` (thrust grows with ``n_P`` there).

    Raises
    ------
    SeacueError
        If ``speed`` is not positive or no balancing ``n_P`` exists in the bracket.
    """
    if not (math.isfinite(speed) and speed > 0.0):
        raise SeacueError(f"speed must be finite and > 0 m/s, got {speed}")

    def net(n: float) -> float:
        x, _, _, _ = mmg_forces(
            speed,
            0.0,
            0.0,
            0.0,
            n,
            length=length,
            draught=draught,
            rho=rho,
            hull=hull,
            prop=prop,
            rudder=rudder,
        )
        return x + external_x

    lo, hi = 0.0, 1000.0 * speed / prop.D_P
    if net(lo) > 0.0 or net(hi) < 0.0:
        raise SeacueError(f"no propeller rate balances the resistance at {speed} m/s")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if net(mid) > 0.0:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-12 * hi:
            break
    return 0.5 * (lo + hi)
