"""The classical washout (Reid & Nahon structure), with an attitude channel for ship motion.

Blocks, in the order a sample passes them (per axis unless said otherwise; every linear block
is a :class:`~seacue.filters.ContinuousFilter` discretised by Tustin's method, and
:meth:`ClassicalWashout.channel_filters` returns them all by name):

1. **Residual specific force.** Without the attitude channel the whole deviation from rest is
   cued, ``df = f - (0, 0, -g)``. With it, the part of ``f`` that comes from gravity because
   the vehicle is tilted is reproduced by tilting the platform the same way, so only the
   kinematic acceleration in body axes is left, ``df = f - f_g(phi, theta)`` with
   ``f_g = (g sin theta, -g cos theta sin phi, -g cos theta cos phi)``.
2. **Scaling and smooth limiting.** ``df_s = L_f tanh(k_f df / L_f)`` and
   ``w_s = L_w tanh(k_w w / L_w)``: gain ``k`` for small signals, never beyond ``L``. The
   tilt path may take its own gain, ``df_t = L_f tanh(k_t df / L_f)`` (by default
   ``k_t = k_f``, as in Reid & Nahon), so that sustained accelerations can be cued strongly by
   tilt while wave-frequency ones use little stroke.
3. **Attitude channel** (optional, for ships). The vehicle's roll and pitch (given, or
   integrated from the body rates) pass a slow first-order washout and a soft limit,
   ``beta_a = L_a tanh(k_a HP_a(euler) / L_a)`` with

   .. math:: HP_a(s) = \\frac{s}{s + \\omega_a}

   so a wave-frequency roll or pitch is reproduced almost one to one while a steady list or
   trim decays over ``1/omega_a`` seconds instead of pinning the platform.
4. **Translational channel.** The specific force to produce in the platform frame,
   ``f_d = f_g(beta_a) + df_s``, is rotated to the base frame with the platform attitude and
   gravity is added back, ``a = R(beta) f_d + (0, 0, g)``; ``a`` is high-passed by a
   third-order filter and integrated twice, as one stable filter:

   .. math::
       \\frac{x(s)}{a(s)} = \\frac{1}{s^2} \\cdot
       \\frac{s^2}{s^2 + 2\\zeta_n\\omega_n s + \\omega_n^2} \\cdot \\frac{s}{s + \\omega_b}

   The first-order factor makes a step in acceleration end with the platform back at neutral
   (with the second-order high-pass alone it would settle at ``a / omega_n^2``). An optional
   smooth limit on the output, ``x = L_x tanh(x / L_x)``, keeps large seas inside the stroke.
5. **Tilt coordination.** ``f_lp = LP(df_t)`` with
   ``LP(s) = omega_t^2 / (s^2 + 2 zeta_t omega_t s + omega_t^2)`` is rendered by tilting the
   platform: ``pitch = asin(f_lp_x / g)``, ``roll = -asin(f_lp_y / g)``, the tilt moving no
   faster than ``tilt_rate_limit_deg`` [deg/s], applied per sample as ``rate * dt`` so that the
   limit does not depend on the sample rate. When the tilt path has its own gain, the
   translational channel's specific force is handed over accordingly,
   ``f_d = f_g(beta_a) + df_s + LP(df_t) - LP(df_s)`` (x and y): its low-frequency part is the
   tilt path's, which the tilt renders by gravity, so the high-pass sees only what the tilt
   cannot give (with equal gains the two low-pass terms cancel, as in Reid & Nahon).
6. **Rotational channel.** ``d(beta)/dt = T(beta) w_s`` (Euler-rate transformation with the
   platform attitude), high-passed and integrated:

   .. math::
       \\frac{\\beta(s)}{\\dot\\beta(s)} = \\frac{1}{s} \\cdot
       \\frac{s^2}{s^2 + 2\\zeta_r\\omega_r s + \\omega_r^2}

   so a sustained rate (a steady turn) returns the platform to zero angle. With the attitude
   channel on, roll and pitch come from step 3 and only yaw uses this channel.
7. The platform attitude is the sum of the rotational, tilt and attitude parts.

Steps 4 and 6 use the platform attitude of the previous sample (the one-sample delay of every
discrete implementation of this loop).

The one step of these blocks is written once, over an ``ops`` backend
(:mod:`seacue.compiled.ops`): :func:`washout_front` (steps 1-3 before the filters: the
residual specific force, the soft limits, the attitude limit), :func:`washout_coupled` (the
tilt rate limit, the rotations and the filters of steps 4-7) and :func:`integrate_euler` (the
vehicle attitude from the body rates when no ``euler`` is given). :class:`ClassicalWashout`
runs them on floats (the reference, ``run`` and the tools), and
:mod:`seacue.cueing.compiled` generates the compiled step of the service tick from the same
functions, with the coefficients and the sample time as run-time inputs.

References
----------
L. D. Reid, M. A. Nahon, *Flight simulation motion-base drive algorithms: Part 1 - Developing
and testing the equations*, UTIAS Report 296 (1985).
M. A. Nahon, L. D. Reid, "Simulator motion-drive algorithms: a designer's perspective",
*J. Guidance, Control, and Dynamics* 13(2) (1990) 356-362.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.compiled.ops import MATH_OPS
from seacue.cueing.params import (
    FLIGHT_CLASSICAL,
    SHIP_ATTITUDE,
    SHIP_CLASSICAL,
    ClassicalParams,
)
from seacue.errors import SeacueError
from seacue.filters import (
    ContinuousFilter,
    FilterBank,
    first_order_highpass,
    second_order_highpass,
    second_order_lowpass,
)
from seacue.frames import G, euler_rates, euler_rotation

__all__ = [
    "FLIGHT_CLASSICAL",
    "SHIP_ATTITUDE",
    "SHIP_CLASSICAL",
    "ClassicalParams",
    "ClassicalWashout",
    "WashoutCoefficients",
    "gravity_specific_force",
    "integrate_euler",
    "washout_coupled",
    "washout_front",
]


def gravity_specific_force(roll: ArrayLike, pitch: ArrayLike, g: float = G) -> FloatArray:
    """Specific force of a body at rest tilted by ``roll``, ``pitch`` [rad]; shape (..., 3)."""
    r = np.asarray(roll, dtype=np.float64)
    p = np.asarray(pitch, dtype=np.float64)
    return np.stack(_gravity(r, p, np), -1)


def _gravity(roll: Any, pitch: Any, ops: Any) -> tuple[Any, Any, Any]:
    cp = ops.cos(pitch)
    return (G * ops.sin(pitch), -G * cp * ops.sin(roll), -G * cp * ops.cos(roll))


class WashoutCoefficients(NamedTuple):
    """The numbers of one washout step besides its filters (floats, or CasADi entries of the
    compiled step's parameter vector): gains and limits per axis, the tilt limits, the
    rotational-channel mask and the sample time."""

    force_scale: Sequence[Any]  #: k_f (x, y, z) [-]
    force_limit: Sequence[Any]  #: L_f (x, y, z) [m/s^2]
    tilt_scale: Sequence[Any]  #: k_t (x, y) [-]
    rate_scale: Sequence[Any]  #: k_w (roll, pitch, yaw) [-]
    rate_limit: Sequence[Any]  #: L_w [rad/s]
    attitude_scale: Sequence[Any]  #: k_a (roll, pitch) [-]
    attitude_limit: Sequence[Any]  #: L_a [rad]
    position_limit: Sequence[Any]  #: L_x (x, y, z) [m]
    rot_mask: Sequence[Any]  #: 1 where a body rate enters the rotational channel, else 0
    tilt_step: Any  #: the tilt's largest change per sample [rad]
    tilt_max: Any  #: sine of the largest tilt [-]
    dt: Any  #: sample time [s]

    def flat(self) -> list[Any]:
        """The coefficients as one list, in field order."""
        out: list[Any] = []
        for v in self:
            out.extend(v if isinstance(v, (list, tuple)) else [v])
        return out

    @classmethod
    def from_flat(cls, v: Any) -> WashoutCoefficients:
        """The inverse of :meth:`flat` (``v`` indexable: a list, an array, a CasADi vector)."""
        sizes = (3, 3, 2, 3, 3, 2, 2, 3, 3, 1, 1, 1)
        parts, i = [], 0
        for n in sizes:
            parts.append([v[i + k] for k in range(n)] if n > 1 else v[i])
            i += n
        return cls(*parts)


#: The number of entries of :meth:`WashoutCoefficients.flat`.
N_COEFFICIENTS = 27


def _soft(limit: Any, gain: Any, x: Any, ops: Any) -> Any:
    return limit * ops.tanh(gain * x / limit)


def washout_front(
    c: WashoutCoefficients, f: Any, w: Any, e: Any | None, ops: Any
) -> tuple[list[Any], list[Any], list[Any]]:
    """Steps 1-2 of the module notes: the residual specific force ``df`` (against the gravity
    of the vehicle attitude ``e`` with the attitude channel, ``e = None`` without it), its
    soft limit ``df_s`` (3), the soft-limited rates ``w_s`` (3) and the tilt low-pass input
    ``[df_t (x, y), df_s (x, y)]`` (4). Element by element, so ``f``, ``w``, ``e`` may be
    columns of series with ``ops = numpy``."""
    g = (0.0, 0.0, -G) if e is None else _gravity(e[0], e[1], ops)
    df = [f[k] - g[k] for k in range(3)]
    fk, fl, tk = c.force_scale, c.force_limit, c.tilt_scale
    df_s = [_soft(fl[k], fk[k], df[k], ops) for k in range(3)]
    ws = [_soft(c.rate_limit[k], c.rate_scale[k], w[k], ops) for k in range(3)]
    tilt_in = [_soft(fl[0], tk[0], df[0], ops), _soft(fl[1], tk[1], df[1], ops), df_s[0], df_s[1]]
    return df_s, ws, tilt_in


def washout_attitude(c: WashoutCoefficients, washed: Any, ops: Any) -> list[Any]:
    """Step 3: the soft limit of the washed-out vehicle roll and pitch [rad]."""
    return [_soft(c.attitude_limit[k], c.attitude_scale[k], washed[k], ops) for k in range(2)]


#: ``(tilt roll, tilt pitch, platform roll, pitch, yaw, attitude roll, attitude pitch)`` [rad]:
#: the state of the coupled part besides its filters (all zero at reset).
CoupledState = tuple[Any, Any, Any, Any, Any, Any, Any]


def washout_coupled(
    c: WashoutCoefficients,
    df_s: Any,
    ws: Any,
    lp: Any,
    att: Any,
    state: CoupledState,
    position: Callable[[list[Any]], Any],
    angle: Callable[[list[Any]], Any],
    ops: Any,
) -> tuple[list[Any], CoupledState]:
    """One sample of the coupled part (steps 4-7): the tilt with its angle and rate limits,
    the specific force rotated by the platform attitude, the position and angle filters.

    ``lp`` holds ``LP(df_t)`` (x, y) then ``LP(df_s)`` (x, y); ``att`` the attitude channel's
    output (zeros without it); ``position`` and ``angle`` step the channel filters (input
    list -> outputs). Returns the pose ``[x, y, z, roll, pitch, yaw]`` and the next state.
    """
    t_roll, t_pitch, br, bp, by, a_r, a_p = state
    fmin, fmax = ops.fmin, ops.fmax
    tm, ts = c.tilt_max, c.tilt_step
    sx = fmin(fmax(lp[0] / G, -tm), tm)
    sy = fmin(fmax(lp[1] / G, -tm), tm)
    t_roll = t_roll + fmin(fmax(-ops.asin(sy) - t_roll, -ts), ts)
    t_pitch = t_pitch + fmin(fmax(ops.asin(sx) - t_pitch, -ts), ts)
    # The attitude channel's gravity term uses the same (previous-sample) attitude as R,
    # so that a reproduced list or trim cancels exactly and moves nothing else.
    ca_p = ops.cos(a_p)
    fx = G * ops.sin(a_p) + df_s[0] + lp[0] - lp[2]
    fy = -G * ca_p * ops.sin(a_r) + df_s[1] + lp[1] - lp[3]
    fz = -G * ca_p * ops.cos(a_r) + df_s[2]
    r0, r1, r2 = euler_rotation(br, bp, by, ops)
    a_in = [
        r0[0] * fx + r0[1] * fy + r0[2] * fz,
        r1[0] * fx + r1[1] * fy + r1[2] * fz,
        r2[0] * fx + r2[1] * fy + r2[2] * fz + G,
    ]
    y = position(a_in)
    pl = c.position_limit
    pos = [pl[k] * ops.tanh(y[k] / pl[k]) for k in range(3)]
    # d(beta)/dt = T(beta) w_s (Euler-rate matrix with the platform attitude).
    rates = euler_rates(br, bp, ws, ops)
    ang = angle([c.rot_mask[k] * rates[k] for k in range(3)])
    roll = ang[0] + t_roll + att[0]
    pitch = ang[1] + t_pitch + att[1]
    yaw = ang[2]
    return [pos[0], pos[1], pos[2], roll, pitch, yaw], (
        t_roll,
        t_pitch,
        roll,
        pitch,
        yaw,
        att[0],
        att[1],
    )


def integrate_euler(e: Sequence[Any], w: Sequence[Any], dt: Any, ops: Any) -> list[Any]:
    """The vehicle attitude one sample on from the body rates ``w`` [rad/s] (explicit Euler
    with this sample's rates), when no ``euler`` is given."""
    d = euler_rates(e[0], e[1], w, ops)
    return [e[k] + dt * d[k] for k in range(3)]


class ClassicalWashout:
    """Classical washout: specific force and angular velocity to a platform pose.

    Parameters
    ----------
    params : ClassicalParams or None
        ``None`` gives seacue's default for ship motion, :data:`SHIP_ATTITUDE`.
    dt : float
        Sample time [s].

    Notes
    -----
    ``step(f_body, omega_body, euler=None)`` takes one sample of the vehicle's specific force
    [m/s^2] (``(0, 0, -g)`` at rest) and angular velocity [rad/s] at the reference point and
    returns the pose ``[x, y, z, roll, pitch, yaw]`` [m, rad]. ``euler`` (the vehicle's roll,
    pitch, yaw [rad]) feeds the attitude channel; without it the channel integrates the body
    rates (a gyro bias then drifts the estimate, which the channel's washout removes). With the
    attitude channel off, ``euler`` is not needed and is not used. ``run`` does the same for
    (n, 3) series from the reset state and returns (n, 6).
    """

    def __init__(self, params: ClassicalParams | None, dt: float) -> None:
        self.params = SHIP_ATTITUDE if params is None else params
        if not (math.isfinite(dt) and dt > 0.0):
            raise SeacueError(f"dt must be a finite sample time > 0 s, got {dt}")
        self.dt = float(dt)
        p = self.params
        ch = self.channel_filters()
        self.position_filter = FilterBank(ch["position"], dt)
        self.tilt_filter = FilterBank(ch["tilt"], dt)
        self.angle_filter = FilterBank(ch["angle"], dt)
        self.attitude_filter = FilterBank(ch["attitude"], dt)
        fk = tuple(float(v) for v in p.force_scale)
        self.coefficients = WashoutCoefficients(
            force_scale=fk,
            force_limit=tuple(float(v) for v in p.force_limit),
            tilt_scale=fk[0:2] if p.tilt_scale is None else tuple(map(float, p.tilt_scale)),
            rate_scale=tuple(float(v) for v in p.rate_scale),
            rate_limit=tuple(float(v) for v in p.rate_limit),
            attitude_scale=tuple(float(v) for v in p.attitude_scale),
            attitude_limit=tuple(math.radians(v) for v in p.attitude_limit_deg),
            position_limit=tuple(float(v) for v in p.position_limit),
            # With the attitude channel, roll and pitch rates do not enter the rotational
            # channel.
            rot_mask=(0.0, 0.0, 1.0) if p.attitude_channel else (1.0, 1.0, 1.0),
            tilt_step=math.radians(p.tilt_rate_limit_deg) * self.dt,
            tilt_max=math.sin(math.radians(p.tilt_limit_deg)),
            dt=self.dt,
        )
        self.reset()

    def channel_filters(self) -> dict[str, list[ContinuousFilter]]:
        """Every linear block by channel, as continuous filters.

        ``position``: acceleration to position (x, y, z); ``acceleration``: the third-order
        high-pass alone; ``tilt``: the tilt-coordination low-pass (x, y, applied to the tilt
        path, then x, y again, applied to the translational path's input for the hand-over of
        step 5 of the module notes); ``angle``: Euler rate
        to angle (roll, pitch, yaw); ``rate``: the rotational high-pass alone; ``attitude``:
        the attitude washout (roll, pitch).
        """
        p = self.params
        hp3 = [
            second_order_highpass(wn, z) * first_order_highpass(wb)
            for wn, z, wb in zip(p.hp_force_wn, p.hp_force_zeta, p.hp_force_wb, strict=True)
        ]
        hp2 = [
            second_order_highpass(wn, z) for wn, z in zip(p.hp_rate_wn, p.hp_rate_zeta, strict=True)
        ]
        return {
            "acceleration": hp3,
            "position": [f.divide_by_s(2) for f in hp3],
            "tilt": [
                second_order_lowpass(wn, z) for wn, z in zip(p.tilt_wn, p.tilt_zeta, strict=True)
            ]
            * 2,
            "rate": hp2,
            "angle": [f.divide_by_s(1) for f in hp2],
            "attitude": [first_order_highpass(wb) for wb in p.attitude_wb],
        }

    def reset(self) -> None:
        """Return to the neutral pose with all filter states zero."""
        for bank in self._banks():
            bank.reset()
        self._state: CoupledState = (0.0,) * 7
        # Integrated vehicle attitude (no euler given) [rad].
        self._euler_est: list[float] = [0.0, 0.0, 0.0]

    def _banks(self) -> tuple[FilterBank, FilterBank, FilterBank, FilterBank]:
        return (self.position_filter, self.tilt_filter, self.angle_filter, self.attitude_filter)

    # -- public faces -------------------------------------------------------------------------

    def step(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """One sample: specific force (3,) [m/s^2], angular velocity (3,) [rad/s], optional
        vehicle attitude (3,) [rad] -> pose (6,) [m, rad]."""
        c = self.coefficients
        f = np.asarray(f_body, dtype=np.float64).tolist()
        w = np.asarray(omega_body, dtype=np.float64).tolist()
        att: Sequence[Any] = (0.0, 0.0)
        e = None
        if self.params.attitude_channel:
            if euler is None:
                self._euler_est = integrate_euler(self._euler_est, w, c.dt, MATH_OPS)
                e = self._euler_est
            else:
                e = np.asarray(euler, dtype=np.float64).tolist()
            att = washout_attitude(c, self.attitude_filter.step(e[0:2]), MATH_OPS)
        df_s, ws, tilt_in = washout_front(c, f, w, e, MATH_OPS)
        lp = self.tilt_filter.step(tilt_in)
        pose, self._state = washout_coupled(
            c,
            df_s,
            ws,
            lp,
            att,
            self._state,
            self.position_filter.step,
            self.angle_filter.step,
            MATH_OPS,
        )
        return np.array(pose, dtype=np.float64)

    def run(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """A series: (n, 3), (n, 3) and optional (n, 3) attitude -> poses (n, 6), from the
        reset state. The state of :meth:`step` is restored afterwards.

        The same formulas as :meth:`step`; the linear filters ahead of the coupled part run
        over the whole series at once.
        """
        f = np.asarray(f_body, dtype=np.float64)
        w = np.asarray(omega_body, dtype=np.float64)
        if f.ndim != 2 or f.shape[1] != 3 or w.shape != f.shape:
            raise SeacueError(
                f"f_body and omega_body must both have shape (n, 3), got {f.shape}, {w.shape}"
            )
        n = f.shape[0]
        c = self.coefficients
        saved = self._save()
        self.reset()
        att = np.zeros((n, 2))
        e = None
        if self.params.attitude_channel:
            if euler is None:
                e = np.empty((n, 3))
                wl = w.tolist()
                for i in range(n):
                    self._euler_est = integrate_euler(self._euler_est, wl[i], c.dt, MATH_OPS)
                    e[i] = self._euler_est
            else:
                e = np.asarray(euler, dtype=np.float64)
                if e.shape != f.shape:
                    raise SeacueError(f"euler must have shape {f.shape}, got {e.shape}")
            washed = self.attitude_filter.run(e[:, 0:2])
            att = np.column_stack(washout_attitude(c, washed.T, np))
        df_s, ws, tilt_in = washout_front(c, f.T, w.T, None if e is None else e.T, np)
        lp = self.tilt_filter.run(np.column_stack(tilt_in)).tolist()
        df_l = np.column_stack(df_s).tolist()
        ws_l = np.column_stack(ws).tolist()
        att_l = att.tolist()
        out = np.empty((n, 6))
        state = self._state
        pos_step, ang_step = self.position_filter.step, self.angle_filter.step
        for i in range(n):
            pose, state = washout_coupled(
                c, df_l[i], ws_l[i], lp[i], att_l[i], state, pos_step, ang_step, MATH_OPS
            )
            out[i] = pose
        self._restore(saved)
        return out

    def _save(self) -> tuple[Any, ...]:
        return (
            tuple(b.get_state() for b in self._banks()),
            self._state,
            list(self._euler_est),
        )

    def _restore(self, saved: tuple[Any, ...]) -> None:
        for b, x in zip(self._banks(), saved[0], strict=True):
            b.set_state(x)
        self._state, self._euler_est = saved[1], saved[2]
