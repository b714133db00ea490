"""The LQ optimal washout (Sivan, Ish-Shalom & Huang 1982; Reid & Nahon 1985).

The washout is designed offline, per channel pair, as a linear-quadratic problem in which the
rider's vestibular models sit inside the plant; the optimal feedback, closed around the
platform, is a linear time-invariant filter from the vehicle's motion to the platform's pose,
discretised by Tustin's method and run sample by sample.

Channel pairs
-------------
surge-pitch (``f_x``, ``q`` -> ``x``, ``theta``), sway-roll (``f_y``, ``p`` -> ``y``,
``phi``), heave (``f_z``, -> ``z``) and yaw (``r`` -> ``psi``). Small angles: a platform rate
is its Euler rate, and a tilt gives the rider gravity to first order (FRD, as
:func:`seacue.cueing.classical.gravity_specific_force`)

.. math::
    f_{p,x} = a_x + g\\,\\theta_p, \\qquad f_{p,y} = a_y - g\\,\\phi_p, \\qquad
    f_{p,z} + g = a_z .

State equations (one pair; the heave and yaw problems are the same with one sensor)
-----------------------------------------------------------------------------------
The control is the platform's translational acceleration and angular rate,
``u = (a, omega_p)``. The states are

- the platform's ``(integral of x, x, v, theta)``: ``d/dt (int x) = x``, ``x' = v``,
  ``v' = a``, ``theta' = omega_p`` (the integral of the displacement is in the state so that
  a sustained acceleration ends with the platform back at neutral: with it the closed loop's
  equilibrium has ``x = 0``; the cited reports' exact platform states could not be read here,
  so this choice is seacue's; rotation is not integrated in pitch and roll, where a
  sustained tilt is the cue of a sustained specific force; yaw carries the integral of
  ``psi`` as well);
- the vestibular error states ``x_e``: the otolith model ``K (tau_a s + 1) / ((tau_L s + 1)
  (tau_S s + 1))`` and the canal model ``tau_a tau_L s^2 / ((tau_a s + 1)(tau_L s + 1)
  (tau_S s + 1))`` of :mod:`seacue.vestibular.models` (its default parameters, Reid & Nahon
  1985), each in controllable canonical form, driven by the *difference* of what the rider
  feels on the platform and in the vehicle: ``f_p - f_v`` and ``omega_p - omega_v`` (the
  models being linear, the difference of the two perceived signals is the model driven by
  the difference); the output ``e`` is the perceived error in stimulus units (the otolith's
  divided by ``K``);
- the vehicle input ``w = (f_v, omega_v)`` as first-order coloured noise,
  ``w' = -omega_b w + n`` with white ``n`` (the input's spectrum is part of the design
  in Sivan et al. 1982; ``omega_b`` is a parameter). Its states are not
  controllable but are stable, and they are measured (they are the input).

Together ``x = (x_s, w)`` with ``x_s = (x_e, x_p)``, ``x' = A x + B u + G n``.

Cost and Riccati equation
-------------------------

.. math::
    J = E\\left[e^T Q_e e + x_p^T R_d x_p + u^T R u\\right], \\qquad
    e = C_e x, \\quad Q = C_e^T Q_e C_e + \\mathrm{diag}(0, R_d, 0)

with diagonal weights (:class:`OptimalParams`). The stationary optimum is ``u = -K x``,
``K = R^{-1} B^T P``, with ``P`` the stabilising solution of the continuous algebraic
Riccati equation

.. math:: A^T P + P A - P B R^{-1} B^T P + Q = 0

(solved by :func:`control.care`). Because the noise ``n`` enters only the uncontrollable
input states, the gain is that of the deterministic problem (certainty equivalence), and,
``w`` being measured, no estimator is needed.

The filter
----------
Partitioning ``K = (K_s, K_w)``, ``A = [[A_ss, A_sw], [0, -omega_b]]``, ``B = (B_s, 0)``, the
closed loop with the measured input in place of the noise states is

.. math::
    x_s' = (A_{ss} - B_s K_s)\\,x_s + (A_{sw} - B_s K_w)\\,w, \\qquad
    \\mathrm{pose} = C_p x_s

a strictly proper filter from the vehicle input to the platform pose (Reid & Nahon 1985,
UTIAS Report 296, the "optimal algorithm", gives the washout as such a filter
``W(s) = C_p (sI - A_cl)^{-1} B_cl``). It is discretised by Tustin's method (the
discretisation of the classical washout's filters) and stepped as a state space in numpy.

Vehicle input and attitude
--------------------------
The input is the deviation of the vehicle's specific force from rest, ``f - (0, 0, -g)``,
*including* the gravity its own tilt gives: the otoliths sense the total specific force, and
the optimal problem, with the tilt's gravity in the platform's model, decides itself how much
of a sustained ``f_x``/``f_y`` to render by tilt. The attitude ``euler`` is therefore not
needed by this formulation; :meth:`OptimalWashout.step` accepts it for the common washout
contract and ignores it.

Limits
------
The formulation is linear: it knows no workspace, rate or actuator constraint, so that the
weights must be tuned conservatively for the largest expected input (the measurements quoted
in :class:`OptimalParams`); the yaw and small-angle couplings between pairs are neglected.
Keeping the rig inside its workspace by constraint is the model-predictive washout's job.

References
----------
R. Sivan, J. Ish-Shalom, J.-K. Huang, "An optimal control approach to the design of moving
flight simulators", *IEEE Trans. Systems, Man, and Cybernetics* SMC-12(6) (1982).
L. D. Reid, M. A. Nahon, *Flight simulation motion-base drive algorithms: Part 1*, UTIAS
Report 296 (1985) (the optimal algorithm).
R. J. Telban, F. M. Cardullo, *Motion cueing algorithm development: human-centered linear and
nonlinear approaches*, NASA CR-2005-213747 (2005), chapter on the optimal algorithm.
H. Asadi, S. Mohamed, K. Nelson, S. Nahavandi, "A linear quadratic optimal motion cueing
algorithm based on human perception" (2014) (the same cost: sensation error, platform
position and velocity, inputs; the algebraic Riccati equation).
The section numbers of these reports could not be confirmed from a source readable here;
the derivation above is written out in full so that it stands on its own.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, spec
from seacue.cueing.params import _axes, replace_params, sample_arrays, series_arrays
from seacue.errors import SeacueError
from seacue.frames import G
from seacue.vestibular.models import CanalModel, OtolithModel

__all__ = ["ChannelDesign", "OptimalParams", "OptimalWashout", "channel_plant"]

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class OptimalParams:
    """Weights of the LQ optimal washout. Triples are ``(x, y, z)`` or ``(roll, pitch, yaw)``.

    Parameters
    ----------
    force_error_weight : (float, float, float)
        ``Q_e`` on the perceived specific-force error [(m/s^2)^-2].
    rate_error_weight : (float, float, float)
        ``Q_e`` on the perceived angular-velocity error [(rad/s)^-2].
    position_weight : (float, float, float)
        ``R_d`` on the platform displacement [m^-2].
    velocity_weight : (float, float, float)
        ``R_d`` on the platform velocity [(m/s)^-2].
    position_integral_weight : (float, float, float)
        ``R_d`` on the integral of the displacement [(m s)^-2] (the washout to neutral).
    angle_weight : (float, float, float)
        ``R_d`` on the platform roll, pitch, yaw [rad^-2].
    yaw_integral_weight : float
        ``R_d`` on the integral of the platform yaw [(rad s)^-2].
    accel_weight : (float, float, float)
        ``R`` on the platform acceleration [(m/s^2)^-2].
    rate_weight : (float, float, float)
        ``R`` on the platform angular rate [(rad/s)^-2].
    force_break : (float, float, float)
        Break frequency of the specific-force input's noise model [rad/s].
    rate_break : (float, float, float)
        Break frequency of the angular-velocity input's noise model [rad/s].

    Notes
    -----
    Defaults (no published weight set for this plant could be confirmed here, so they are
    seacue's own). The perceived errors: ``Q_force = 1`` on the otolith error [m/s^2] and
    ``Q_rate = 10`` on the canal error [rad/s]: the inverse-square ratio of the perception
    thresholds of :data:`seacue.vestibular.thresholds.REID_NAHON_1985` (0.17 m/s^2 and
    3.0-3.6 deg/s = 0.052-0.063 rad/s, ``(0.17 / 0.055)^2 = 9.6``), so that an error at
    threshold costs the same in either sense. Displacement ``4 m^-2``, velocity ``1 (m/s)^-2`` and
    integral ``0.5 (m s)^-2`` weights against the acceleration weight ``0.1 (m/s^2)^-2`` give
    the translational washout; the angle weight ``1 rad^-2`` against the rate weight
    ``1 (rad/s)^-2`` lets a sustained specific force be rendered by tilt. Input break
    frequencies 1 rad/s (wave-band and manoeuvre motion). Measured at 100 Hz on the default
    rig (``StewartGeometry.default()``), peak stroke use (0 neutral, 1 an actuator end): a
    0.5 m/s^2 surge step, 0.125 (peak surge 0.033 m, pitch 2.96 deg peak and 2.34 deg held,
    the surge back at neutral); a 5 deg roll held 10 s (1 s ramps), 0.245 (platform roll
    4.9 deg peak, peak sway 0.051 m).
    """

    force_error_weight: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("(m/s^2)^-2", 0, 1e6))
    rate_error_weight: Vec3 = field(
        default=(10.0, 10.0, 10.0), metadata=_axes("(rad/s)^-2", 0, 1e6)
    )
    position_weight: Vec3 = field(default=(4.0, 4.0, 4.0), metadata=_axes("m^-2", 1e-9, 1e6))
    velocity_weight: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("(m/s)^-2", 0, 1e6))
    position_integral_weight: Vec3 = field(
        default=(0.5, 0.5, 0.5), metadata=_axes("(m s)^-2", 1e-9, 1e6)
    )
    angle_weight: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("rad^-2", 1e-9, 1e6))
    yaw_integral_weight: float = field(default=0.1, metadata=spec("(rad s)^-2", 1e-9, 1e6))
    accel_weight: Vec3 = field(default=(0.1, 0.1, 0.1), metadata=_axes("(m/s^2)^-2", 1e-9, 1e6))
    rate_weight: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("(rad/s)^-2", 1e-9, 1e6))
    force_break: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("rad/s", 1e-4, 1e3))
    rate_break: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("rad/s", 1e-4, 1e3))

    def __post_init__(self) -> None:
        check_fields(self)

    @classmethod
    def from_dict(
        cls, values: Mapping[str, Any], base: OptimalParams | None = None
    ) -> OptimalParams:
        """Build from a mapping (a TOML table) on top of ``base`` (default: the defaults).

        Unknown keys raise, naming the valid ones.
        """
        return replace_params(cls() if base is None else base, values, "optimal")


def _ccf(num: FloatArray, den: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Controllable canonical form of a strictly proper SISO ``num/den`` (den monic after
    scaling): ``(A, b, c)``."""
    den = np.asarray(den, dtype=np.float64)
    num = np.asarray(num, dtype=np.float64) / den[0]
    den = den / den[0]
    n = den.size - 1
    num = np.concatenate([np.zeros(n + 1 - num.size), num])
    if abs(num[0]) > 1e-12 * max(1.0, float(np.max(np.abs(num)))):
        raise SeacueError("the vestibular model must be strictly proper")
    a = np.zeros((n, n))
    a[0, :] = -den[1:]
    a[1:, :-1] = np.eye(n - 1)
    b = np.zeros(n)
    b[0] = 1.0
    return a, b, num[1:].copy()


def _sensor(filt: Any, scale: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    zeros = np.array(filt.zeros, dtype=complex)
    poles = np.array(filt.poles, dtype=complex)
    num = np.real(filt.gain * np.poly(zeros)) / scale
    den = np.real(np.poly(poles))
    return _ccf(np.atleast_1d(num), den)


@dataclass(frozen=True)
class ChannelDesign:
    """The LQ problem of one channel and its solution.

    ``a, b`` the augmented plant (states ``x_s`` then the input states ``w``), ``q, r`` the
    cost, ``p`` the Riccati solution, ``k`` the gain; ``n_s`` the number of states ``x_s``;
    ``c_pose`` (n_out, n_s) picks the pose components; ``a_cl, b_cl`` the filter of the module
    notes; ``c_err`` (n_err, n_s + n_w) the perceived-error outputs.
    """

    a: FloatArray
    b: FloatArray
    q: FloatArray
    r: FloatArray
    p: FloatArray
    k: FloatArray
    n_s: int
    c_pose: FloatArray
    c_err: FloatArray
    a_cl: FloatArray
    b_cl: FloatArray


def channel_plant(
    params: OptimalParams, channel: str
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, int]:
    """The augmented plant of one channel: ``(A, B, Q, R, C_pose, C_err, n_s)``.

    ``channel`` is ``"surge-pitch"``, ``"sway-roll"``, ``"heave"`` or ``"yaw"``; states are
    ``[otolith states, canal states, (int x, x, v) or (int psi), angle, w]`` as applicable.
    """
    p = params
    oto = OtolithModel()
    can = CanalModel()
    if channel not in ("surge-pitch", "sway-roll", "heave", "yaw"):
        raise SeacueError(f"unknown channel {channel!r}")
    i_t = {"surge-pitch": 0, "sway-roll": 1, "heave": 2}.get(channel)  # translation axis
    i_r = {"surge-pitch": 1, "sway-roll": 0, "yaw": 2}.get(channel)  # rotation axis
    tilt = {"surge-pitch": G, "sway-roll": -G}.get(channel, 0.0)
    blocks: list[tuple[FloatArray, FloatArray, FloatArray]] = []
    if i_t is not None:
        blocks.append(_sensor(oto.filters[i_t], float(oto.scale[i_t])))
    if i_r is not None:
        blocks.append(_sensor(can.filters[i_r], 1.0))
    n_e = sum(blk[0].shape[0] for blk in blocks)
    n_p = (3 if i_t is not None else 0) + (1 if i_r is not None else 0)
    n_p += 1 if channel == "yaw" else 0
    n_u = len(blocks)
    n_s = n_e + n_p
    n = n_s + n_u
    a = np.zeros((n, n))
    b = np.zeros((n, n_u))
    c_err = np.zeros((n_u, n))
    qd = np.zeros(n)
    c_pose = np.zeros((n_u, n_s))
    # platform states
    k0 = n_e
    iw = n_s  # first input state
    off = 0
    ju = 0
    i_angle = None
    if i_t is not None:
        ix, iv = k0 + 1, k0 + 2
        a[k0, ix] = 1.0  # d/dt int x = x
        a[ix, iv] = 1.0
        b[iv, ju] = 1.0
        qd[k0] = p.position_integral_weight[i_t]
        qd[ix] = p.position_weight[i_t]
        qd[iv] = p.velocity_weight[i_t]
        c_pose[0, ix] = 1.0
        k0 += 3
        ju += 1
    if i_r is not None:
        if channel == "yaw":
            a[k0, k0 + 1] = 1.0  # d/dt int psi = psi
            qd[k0] = p.yaw_integral_weight
            k0 += 1
        i_angle = k0
        b[i_angle, ju] = 1.0
        qd[i_angle] = p.angle_weight[i_r]
        c_pose[n_u - 1, i_angle] = 1.0
    # Per control j (the translational one first): error weight, control weight, input break.
    weights: list[tuple[float, float, float]] = []
    if i_t is not None:
        weights.append((p.force_error_weight[i_t], p.accel_weight[i_t], p.force_break[i_t]))
    if i_r is not None:
        weights.append((p.rate_error_weight[i_r], p.rate_weight[i_r], p.rate_break[i_r]))
    # Vestibular error states: the otolith driven by a + tilt * angle - f_v, the canal by
    # omega_p - omega_v.
    for j, (ae, be, ce) in enumerate(blocks):
        m = ae.shape[0]
        sl = slice(off, off + m)
        a[sl, sl] = ae
        b[sl, j] = be  # the control of the same index (a or omega_p)
        a[sl, iw + j] = -be  # minus the vehicle's input
        if i_t is not None and j == 0 and tilt != 0.0 and i_angle is not None:
            a[sl, i_angle] = tilt * be
        c_err[j, sl] = ce
        a[iw + j, iw + j] = -weights[j][2]  # the input's noise model
        off += m
    q = c_err.T @ np.diag([wt[0] for wt in weights]) @ c_err + np.diag(qd)
    r_w = [wt[1] for wt in weights]
    return a, b, q, np.diag(r_w), c_pose, c_err, n_s


def design_channel(params: OptimalParams, channel: str) -> ChannelDesign:
    """Solve the LQ problem of one channel (python-control's ``care``) and close the loop."""
    import control  # offline design only

    a, b, q, r, c_pose, c_err, n_s = channel_plant(params, channel)
    p_ric, _, k = control.care(a, b, q, r)
    p_ric = np.asarray(p_ric, dtype=np.float64)
    k = np.asarray(k, dtype=np.float64)
    a_cl = a[:n_s, :n_s] - b[:n_s] @ k[:, :n_s]
    b_cl = a[:n_s, n_s:] - b[:n_s] @ k[:, n_s:]
    if np.max(np.linalg.eigvals(a_cl).real) >= 0.0:
        raise SeacueError(f"optimal washout: the {channel} closed loop is not stable")
    return ChannelDesign(a, b, q, r, p_ric, k, n_s, c_pose, c_err, a_cl, b_cl)


def tustin(
    a: FloatArray, b: FloatArray, c: FloatArray, dt: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Tustin map of ``(A, B, C, 0)``: ``x+ = Ad x + Bd u``, ``y = Cd x + Dd u``.

    With ``M = (I - A dt/2)^{-1}``: ``Ad = M (I + A dt/2)`` and, in the balanced form,
    ``Bd = sqrt(dt) M B``, ``Cd = sqrt(dt) C M``, ``Dd = C M B dt / 2``: the transfer
    function of the bilinear substitution ``s = 2/dt (z-1)/(z+1)``.
    """
    n = a.shape[0]
    eye = np.eye(n)
    m = np.linalg.inv(eye - a * (dt / 2.0))
    ad = m @ (eye + a * (dt / 2.0))
    bd = m @ b * math.sqrt(dt)
    cd = math.sqrt(dt) * c @ m
    dd = c @ m @ b * (dt / 2.0)
    return ad, bd, cd, dd


_CHANNELS = (
    # channel, input indices into (f0, f1, f2, w0, w1, w2), pose indices
    ("surge-pitch", (0, 4), (0, 4)),
    ("sway-roll", (1, 3), (1, 3)),
    ("heave", (2,), (2,)),
    ("yaw", (5,), (5,)),
)


class OptimalWashout:
    """LQ optimal washout: specific force and angular velocity to a platform pose.

    Parameters
    ----------
    params : OptimalParams or None
        ``None`` gives the defaults of :class:`OptimalParams`.
    dt : float
        Sample time [s].

    Notes
    -----
    ``step(f_body, omega_body, euler=None)`` takes the vehicle's specific force [m/s^2]
    (``(0, 0, -g)`` at rest) and angular velocity [rad/s] and returns the pose ``[x, y, z,
    roll, pitch, yaw]`` [m, rad]; ``euler`` is accepted and not used (module notes).
    ``run`` does the same for (n, 3) series from the reset state and returns (n, 6).
    The design (python-control) runs once, here; ``step`` is numpy only.
    """

    def __init__(self, params: OptimalParams | None, dt: float) -> None:
        self.params = OptimalParams() if params is None else params
        if not (math.isfinite(dt) and dt > 0.0):
            raise SeacueError(f"dt must be a finite sample time > 0 s, got {dt}")
        self.dt = float(dt)
        self.designs = {ch: design_channel(self.params, ch) for ch, _, _ in _CHANNELS}
        # One block-diagonal discrete state space over all channels.
        n_s = sum(d.n_s for d in self.designs.values())
        a = np.zeros((n_s, n_s))
        b = np.zeros((n_s, 6))
        c = np.zeros((6, n_s))
        o = 0
        for ch, ins, outs in _CHANNELS:
            d = self.designs[ch]
            sl = slice(o, o + d.n_s)
            a[sl, sl] = d.a_cl
            b[sl, list(ins)] = d.b_cl
            c[list(outs), sl] = d.c_pose
            o += d.n_s
        self.a_d, self.b_d, self.c_d, self.d_d = tustin(a, b, c, self.dt)
        self._rest = np.array([0.0, 0.0, -G, 0.0, 0.0, 0.0])
        self.reset()

    def reset(self) -> None:
        """Return to the neutral pose with all filter states zero."""
        self._x = np.zeros(self.a_d.shape[0])

    def step(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """One sample: specific force (3,) [m/s^2], angular velocity (3,) [rad/s], optional
        vehicle attitude (3,) [rad] (unused) -> pose (6,) [m, rad]."""
        f, w = sample_arrays(f_body, omega_body)
        u = np.concatenate([f, w]) - self._rest
        y = self.c_d @ self._x + self.d_d @ u
        self._x = self.a_d @ self._x + self.b_d @ u
        return np.asarray(y, dtype=np.float64)

    def run(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """A series: (n, 3), (n, 3) and optional (n, 3) attitude (unused) -> poses (n, 6),
        from the reset state. The state of :meth:`step` is restored afterwards."""
        f, w, _ = series_arrays(f_body, omega_body, euler)
        saved = self._x
        self.reset()
        out = np.empty((f.shape[0], 6))
        for i in range(f.shape[0]):
            out[i] = self.step(f[i], w[i])
        self._x = saved
        return out
