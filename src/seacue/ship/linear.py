"""Linear wave-induced heave, roll and pitch of a ship, and the motion felt on its bridge.

Each of heave, roll and pitch is a linear single-degree-of-freedom oscillator driven by the
Froude-Krylov excitation of a box-shaped hull (length ``L``, beam ``B``, draught ``T``) in
long- or short-crested waves. For one wave component of amplitude ``a``, wave number ``k`` and
direction ``mu`` relative to the bow, with ``k_x = k cos mu`` and ``k_y = k sin mu``, the
quasi-static responses (what the hull would do if it followed the pressure field at once) are

.. math::
    z_s &= a\\, e^{-kT}\\, \\mathrm{sinc}(k_x L/2)\\, \\mathrm{sinc}(k_y B/2) \\\\
    \\theta_s &= i\\,a\\,k_x\\, e^{-kT}\\, g_3(k_x L/2)\\, \\mathrm{sinc}(k_y B/2) \\\\
    \\phi_s &= -i\\,a\\,k_y\\, e^{-kT}\\, \\mathrm{sinc}(k_x L/2)\\, g_3(k_y B/2)

with ``sinc(u) = sin(u)/u``, ``g_3(u) = 3 (sin u - u cos u) / u^3`` (both 1 at ``u = 0``) and
the phase taken relative to the elevation at the centre of gravity. ``e^{-kT}`` is the Smith
correction for the decay of the pressure with depth; the sinc and ``g_3`` factors are the exact
averages of the elevation and of its moment over a rectangular waterplane. In long waves the
ship rises with the surface and takes its slope (bow up when the crest is ahead, starboard up
when the crest is to starboard). The dynamic response at the encounter frequency
``omega_e = omega - k U cos mu`` is that of a damped oscillator,

.. math::
    H(\\omega_e) = \\frac{1}{1 - r^2 - 2 i \\zeta r}, \\qquad r = \\omega_e / \\omega_n

(time dependence ``exp(-i omega_e t)``), with natural frequency ``omega_n`` and damping ratio
``zeta`` per degree of freedom. Surge, sway and yaw from waves are not modelled here.

The motion felt at a point ``r`` (body FRD, from the centre of gravity) is

.. math::
    f = R^T(a_{CG} - g) + \\dot\\omega \\times r + \\omega \\times (\\omega \\times r)

with the angular velocity and acceleration computed exactly from the Euler angles and their
analytic derivatives.

References
----------
O. M. Faltinsen, *Sea Loads on Ships and Offshore Structures*, Cambridge 1990, ch. 2-3
(Froude-Krylov loads, the long-wave limit, single-DOF response).
J. J. Jensen, A. E. Mansour, A. S. Olsen, "Estimation of ship motions using closed-form
expressions", *Ocean Engineering* 31 (2004) 61-85 (the box-hull averaging and Smith factors).
IMO, *International Code on Intact Stability* (2008), Part A 2.3 (the roll period estimate used
by :meth:`LinearShipParams.from_hull`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import SeacueError
from seacue.frames import G, body_rates_from_euler_rates, euler_to_matrix
from seacue.motion import VehicleMotion
from seacue.ship.bridge import lever_arm_acceleration
from seacue.ship.waves.components import WaveComponents

__all__ = ["CARGO_160", "LinearSeakeeping", "LinearShipParams"]


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise SeacueError(f"{name} must be finite and > 0, got {value}")


@dataclass(frozen=True)
class LinearShipParams:
    """Parameters of the linear heave-roll-pitch response.

    Parameters
    ----------
    length : float
        Waterline length ``L`` [m].
    beam : float
        Beam ``B`` [m].
    draught : float
        Draught ``T`` [m].
    speed : float
        Forward speed ``U`` [m/s], >= 0.
    heading_deg : float
        Heading [deg] (0 = north, 90 = east).
    heave_period, roll_period, pitch_period : float
        Natural periods [s].
    heave_damping, roll_damping, pitch_damping : float
        Damping ratios [-], > 0.
    bridge : tuple of float
        Lever arm of the reference point (the bridge) from the centre of gravity, body FRD [m]
        (x forward, y starboard, z down: a bridge above the centre of gravity has z < 0).
    """

    length: float
    beam: float
    draught: float
    speed: float
    heading_deg: float
    heave_period: float
    roll_period: float
    pitch_period: float
    heave_damping: float = 0.25
    roll_damping: float = 0.06
    pitch_damping: float = 0.25
    bridge: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))

    def __post_init__(self) -> None:
        for name in (
            "length",
            "beam",
            "draught",
            "heave_period",
            "roll_period",
            "pitch_period",
            "heave_damping",
            "roll_damping",
            "pitch_damping",
        ):
            _positive(name, getattr(self, name))
        if not (math.isfinite(self.speed) and self.speed >= 0.0):
            raise SeacueError(f"speed must be finite and >= 0 m/s, got {self.speed}")
        if not math.isfinite(self.heading_deg):
            raise SeacueError(f"heading_deg must be finite, got {self.heading_deg}")
        b = tuple(float(v) for v in self.bridge)
        if len(b) != 3 or not all(math.isfinite(v) for v in b):
            raise SeacueError(f"bridge must be three finite numbers [m], got {self.bridge}")
        object.__setattr__(self, "bridge", b)

    @classmethod
    def from_hull(
        cls,
        length: float,
        beam: float,
        draught: float,
        block_coefficient: float,
        gm: float,
        speed: float = 0.0,
        heading_deg: float = 0.0,
        waterplane_coefficient: float | None = None,
        added_mass_ratio: float = 1.0,
        bridge: tuple[float, float, float] = (0.0, 0.0, 0.0),
        **damping: float,
    ) -> LinearShipParams:
        """Natural periods estimated from hull particulars.

        - roll: IMO 2008 IS Code, Part A 2.3.4, ``T = 2 C B / sqrt(GM)`` with
          ``C = 0.373 + 0.023 B/T - 0.043 L/100``;
        - heave: ``T = 2 pi sqrt((1 + a) C_b T / (C_wp g))`` (mass plus added mass ``a`` times
          the mass, over the waterplane stiffness ``rho g C_wp L B``);
        - pitch: the same mass ratio with a radius of gyration ``0.25 L`` over the
          longitudinal waterplane stiffness ``rho g C_wp^2 B L^3 / 12`` (a rectangular
          waterplane narrowed by ``C_wp`` at the ends).

        ``C_wp`` defaults to the estimate ``(1 + 2 C_b) / 3`` (Schneekluth & Bertram 1998).
        """
        _positive("gm", gm)
        _positive("block_coefficient", block_coefficient)
        cwp = (
            (1.0 + 2.0 * block_coefficient) / 3.0
            if waterplane_coefficient is None
            else (waterplane_coefficient)
        )
        c = 0.373 + 0.023 * beam / draught - 0.043 * length / 100.0
        roll_t = 2.0 * c * beam / math.sqrt(gm)
        heave_t = (
            2.0
            * math.pi
            * math.sqrt((1.0 + added_mass_ratio) * block_coefficient * draught / (cwp * G))
        )
        # I_yy = m (0.25 L)^2 (1 + a), m = rho Cb L B T; C55 = rho g Cwp^2 B L^3 / 12.
        pitch_t = (
            2.0
            * math.pi
            * math.sqrt(
                (1.0 + added_mass_ratio)
                * block_coefficient
                * draught
                * 0.0625
                * 12.0
                / (cwp**2 * G)
            )
        )
        return cls(
            length=length,
            beam=beam,
            draught=draught,
            speed=speed,
            heading_deg=heading_deg,
            heave_period=heave_t,
            roll_period=roll_t,
            pitch_period=pitch_t,
            bridge=bridge,
            **damping,
        )


#: A 160 m general cargo ship (B = 25 m, T = 9 m, C_b = 0.70, GM = 1.5 m) at 7.5 m/s
#: (14.6 kn), its bridge 55 m aft of and 18 m above the centre of gravity. Periods from
#: :meth:`LinearShipParams.from_hull`: roll 15.0 s, heave 8.0 s, pitch 7.7 s.
CARGO_160 = LinearShipParams.from_hull(
    length=160.0,
    beam=25.0,
    draught=9.0,
    block_coefficient=0.70,
    gm=1.5,
    speed=7.5,
    heading_deg=0.0,
    bridge=(-55.0, 0.0, -18.0),
)


def _sinc(u: FloatArray) -> FloatArray:
    return np.sinc(u / np.pi)


def _g3(u: FloatArray) -> FloatArray:
    u = np.asarray(u, dtype=np.float64)
    small = np.abs(u) < 1e-3
    us = np.where(small, 1.0, u)
    exact = 3.0 * (np.sin(us) - us * np.cos(us)) / us**3
    return np.where(small, 1.0 - u**2 / 10.0, exact)


class LinearSeakeeping:
    """Heave, roll and pitch of a ship in a sea, and the motion at its bridge.

    The response is a closed-form sum over wave components, so any time can be evaluated
    directly; :meth:`run` gives a whole series, :meth:`sample` one instant for the real-time
    loop.

    Parameters
    ----------
    params : LinearShipParams
        Hull and response parameters.
    waves : WaveComponents
        The sea.
    """

    def __init__(self, params: LinearShipParams, waves: WaveComponents) -> None:
        self.params = params
        self.waves = waves
        psi = math.radians(params.heading_deg)
        mu = waves.direction - psi
        k = waves.k
        kx, ky = k * np.cos(mu), k * np.sin(mu)
        smith = np.exp(-k * params.draught)
        ux, uy = kx * params.length / 2.0, ky * params.beam / 2.0
        self.omega_e = waves.omega - kx * params.speed
        a = waves.amplitude
        static = np.stack(
            [
                a * smith * _sinc(ux) * _sinc(uy),  # heave (up)
                -1j * a * ky * smith * _sinc(ux) * _g3(uy),  # roll
                1j * a * kx * smith * _g3(ux) * _sinc(uy),  # pitch
            ]
        )
        periods = np.array([params.heave_period, params.roll_period, params.pitch_period])
        zeta = np.array([params.heave_damping, params.roll_damping, params.pitch_damping])
        r = self.omega_e[None, :] / (2.0 * np.pi / periods[:, None])
        #: Complex amplitudes (3, m) of heave-up [m], roll [rad], pitch [rad] per component.
        self.amplitudes = static / (1.0 - r**2 - 2j * zeta[:, None] * r)
        we = self.omega_e
        # Values, first and second derivatives in one (m, 9) matrix: d/dt -> -i omega_e.
        self._stacked = np.concatenate(
            [self.amplitudes, self.amplitudes * (-1j * we), self.amplitudes * (-(we**2))]
        ).T
        self._psi = psi
        self._r = np.array(params.bridge)

    def dof(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Heave-up, roll, pitch and their first and second time derivatives.

        Returns three arrays of shape (n, 3): values, rates and accelerations of
        ``(heave_up [m], roll [rad], pitch [rad])``.
        """
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        e = np.exp(1j * (self.waves.phase[None, :] - self.omega_e[None, :] * tt[:, None]))
        out = (e @ self._stacked).real  # (n, 9)
        return out[:, 0:3], out[:, 3:6], out[:, 6:9]

    def run(self, t: ArrayLike) -> VehicleMotion:
        """The motion at the bridge for times ``t`` [s], shape (n,)."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        return VehicleMotion(tt, *self._motion(tt))

    def _motion(self, tt: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        x, xd, xdd = self.dof(tt)
        n = tt.size
        euler = np.column_stack([x[:, 1], x[:, 2], np.full(n, self._psi)])
        euler_dot = np.column_stack([xd[:, 1], xd[:, 2], np.zeros(n)])
        omega = body_rates_from_euler_rates(euler, euler_dot)
        # Exact derivative of omega = (phi', theta' cos phi, -theta' sin phi) (yaw rate 0).
        cr, sr = np.cos(x[:, 1]), np.sin(x[:, 1])
        pd, td = xd[:, 1], xd[:, 2]
        alpha = np.column_stack(
            [xdd[:, 1], xdd[:, 2] * cr - td * pd * sr, -xdd[:, 2] * sr - td * pd * cr]
        )
        a_cg = np.zeros((n, 3))
        a_cg[:, 2] = -xdd[:, 0]  # heave up -> NED down
        rot = euler_to_matrix(euler)
        f_cg = np.einsum("nji,nj->ni", rot, a_cg - np.array([0.0, 0.0, G]))
        r = self._r
        f = f_cg + lever_arm_acceleration(omega, alpha, r)
        return f, omega, euler

    def sample(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Specific force [m/s^2], angular velocity [rad/s] and attitude [rad] at time ``t``."""
        f, w, e = self._motion(np.array([float(t)]))
        return f[0], w[0], e[0]

    def bridge_position(self, t: ArrayLike) -> FloatArray:
        """World NED position of the bridge [m], shape (n, 3) (for checks and plots)."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        x, _, _ = self.dof(tt)
        n = tt.size
        euler = np.column_stack([x[:, 1], x[:, 2], np.full(n, self._psi)])
        p = np.column_stack(
            [
                self.params.speed * tt * math.cos(self._psi),
                self.params.speed * tt * math.sin(self._psi),
                -x[:, 0],
            ]
        )
        return p + euler_to_matrix(euler) @ self._r
