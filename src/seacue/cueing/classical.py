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

References
----------
L. D. Reid, M. A. Nahon, *Flight simulation motion-base drive algorithms: Part 1 - Developing
and testing the equations*, UTIAS Report 296 (1985).
M. A. Nahon, L. D. Reid, "Simulator motion-drive algorithms: a designer's perspective",
*J. Guidance, Control, and Dynamics* 13(2) (1990) 356-362.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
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
from seacue.frames import G, euler_rate_matrix

__all__ = [
    "FLIGHT_CLASSICAL",
    "SHIP_ATTITUDE",
    "SHIP_CLASSICAL",
    "ClassicalParams",
    "ClassicalWashout",
    "gravity_specific_force",
]

_F0 = np.array([0.0, 0.0, -G])
_GW = np.array([0.0, 0.0, G])


def gravity_specific_force(roll: ArrayLike, pitch: ArrayLike, g: float = G) -> FloatArray:
    """Specific force of a body at rest tilted by ``roll``, ``pitch`` [rad]; shape (..., 3)."""
    r = np.asarray(roll, dtype=np.float64)
    p = np.asarray(pitch, dtype=np.float64)
    cp = np.cos(p)
    return np.stack([g * np.sin(p), -g * cp * np.sin(r), -g * cp * np.cos(r)], -1)


def rotate_to_inertial(cs: tuple[Any, ...], fx: Any, fy: Any, fz: Any) -> tuple[Any, Any, Any]:
    """``a = R(beta) f + (0, 0, g)`` with ``R = Rz Ry Rx`` from ``cs = (cos, sin)`` of roll,
    pitch and yaw; plain arithmetic, so that it serves floats and CasADi expressions alike."""
    cr, sr, cp, sp, cy, sy = cs
    ax = cy * cp * fx + (cy * sp * sr - sy * cr) * fy + (cy * sp * cr + sy * sr) * fz
    ay = sy * cp * fx + (sy * sp * sr + cy * cr) * fy + (sy * sp * cr - cy * sr) * fz
    az = -sp * fx + cp * sr * fy + cp * cr * fz + G
    return ax, ay, az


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
        self._fk = np.array(p.force_scale)
        self._tk = self._fk[0:2] if p.tilt_scale is None else np.array(p.tilt_scale)
        self._fl = np.array(p.force_limit)
        self._fk_t = tuple(float(v) for v in self._fk)
        self._fl_t = tuple(float(v) for v in self._fl)
        self._tk_t = tuple(float(v) for v in self._tk)
        self._wk = np.array(p.rate_scale)
        self._wl = np.array(p.rate_limit)
        self._ak = np.array(p.attitude_scale)
        self._al = np.radians(np.array(p.attitude_limit_deg))
        self._pl = np.array(p.position_limit)
        self._tilt_step = math.radians(p.tilt_rate_limit_deg) * self.dt
        self._tilt_max = math.sin(math.radians(p.tilt_limit_deg))
        # With the attitude channel, roll and pitch rates do not enter the rotational channel.
        self._rot_mask = np.array([0.0, 0.0, 1.0]) if p.attitude_channel else np.ones(3)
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
        for bank in (
            self.position_filter,
            self.tilt_filter,
            self.angle_filter,
            self.attitude_filter,
        ):
            bank.reset()
        self._tilt = (0.0, 0.0)  # tilt coordination (roll, pitch) [rad]
        self._beta = (0.0, 0.0, 0.0)  # platform attitude [rad]
        self._euler_est = np.zeros(3)  # integrated vehicle attitude (no euler given) [rad]
        self._att = (0.0, 0.0)  # attitude-channel output of the previous sample [rad]

    # -- pieces shared by step and run --------------------------------------------------------

    def _integrate_euler(self, w: FloatArray) -> FloatArray:
        """Vehicle attitude from body rates (semi-implicit Euler), when no ``euler`` is given."""
        e = self._euler_est
        self._euler_est = e + self.dt * (euler_rate_matrix(e) @ w)
        return self._euler_est

    def _front(
        self, f: FloatArray, w: FloatArray, euler: FloatArray | None
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Scaled residual specific force, scaled rates, tilt-path input (vectorised)."""
        if self.params.attitude_channel:
            df = f - gravity_specific_force(euler[..., 0], euler[..., 1])  # type: ignore[index]
        else:
            df = f - _F0
        df_s = self._fl * np.tanh(self._fk * df / self._fl)
        ws = self._wl * np.tanh(self._wk * w / self._wl)
        df_t = self._fl[0:2] * np.tanh(self._tk * df[..., 0:2] / self._fl[0:2])
        return df_s, ws, np.concatenate([df_t, df_s[..., 0:2]], -1)

    def _attitude(self, washed: FloatArray) -> FloatArray:
        return self._al * np.tanh(self._ak * washed / self._al)

    def _advance(
        self, df_s: FloatArray, ws: FloatArray, lp: FloatArray, att: FloatArray
    ) -> FloatArray:
        """One sample of the coupled part: tilt rate limit, rotations, channel filters.

        ``lp`` holds ``LP(df_t)`` (x, y) then ``LP(df_s)`` (x, y). Written with scalars: this
        runs every tick, and numpy's per-call overhead dominates on 3-vectors.
        """
        tm, ts = self._tilt_max, self._tilt_step
        sx = min(max(lp[0] / G, -tm), tm)
        sy = min(max(lp[1] / G, -tm), tm)
        t_roll, t_pitch = self._tilt
        t_roll += min(max(-math.asin(sy) - t_roll, -ts), ts)
        t_pitch += min(max(math.asin(sx) - t_pitch, -ts), ts)
        self._tilt = (t_roll, t_pitch)
        # The attitude channel's gravity term uses the same (previous-sample) attitude as R,
        # so that a reproduced list or trim cancels exactly and moves nothing else.
        a_r, a_p = self._att
        ca_p = math.cos(a_p)
        fx = G * math.sin(a_p) + df_s[0] + lp[0] - lp[2]
        fy = -G * ca_p * math.sin(a_r) + df_s[1] + lp[1] - lp[3]
        fz = -G * ca_p * math.cos(a_r) + df_s[2]
        br, bp, by = self._beta
        cr, sr = math.cos(br), math.sin(br)
        cp, sp = math.cos(bp), math.sin(bp)
        ax, ay, az = rotate_to_inertial((cr, sr, cp, sp, math.cos(by), math.sin(by)), fx, fy, fz)
        pos = self.position_filter.step(np.array([ax, ay, az]))
        pos = self._pl * np.tanh(pos / self._pl)
        # d(beta)/dt = T(beta) w_s (Euler-rate matrix with the platform attitude).
        p_, q_, r_ = ws
        tp = sp / cp
        rates = np.array(
            [p_ + (sr * q_ + cr * r_) * tp, cr * q_ - sr * r_, (sr * q_ + cr * r_) / cp]
        )
        ang = self.angle_filter.step(self._rot_mask * rates)
        out = np.empty(6)
        out[0:3] = pos
        out[3] = ang[0] + t_roll + att[0]
        out[4] = ang[1] + t_pitch + att[1]
        out[5] = ang[2]
        self._beta = (out[3], out[4], out[5])
        self._att = (float(att[0]), float(att[1]))
        return out

    # -- public faces -------------------------------------------------------------------------

    def step(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """One sample: specific force (3,) [m/s^2], angular velocity (3,) [rad/s], optional
        vehicle attitude (3,) [rad] -> pose (6,) [m, rad]."""
        f = np.asarray(f_body, dtype=np.float64)
        w = np.asarray(omega_body, dtype=np.float64)
        att = np.zeros(2)
        e = None
        if self.params.attitude_channel:
            e = self._integrate_euler(w) if euler is None else np.asarray(euler, np.float64)
            att = self._attitude(self.attitude_filter.step(e[0:2]))
        if e is None:
            gx, gy, gz = 0.0, 0.0, -G
        else:
            cp = math.cos(e[1])
            gx, gy, gz = G * math.sin(e[1]), -G * cp * math.sin(e[0]), -G * cp * math.cos(e[0])
        # The same as _front, with scalars (a test checks step against run to 1e-9).
        dfx, dfy, dfz = f[0] - gx, f[1] - gy, f[2] - gz
        (fkx, fky, fkz), (flx, fly, flz) = self._fk_t, self._fl_t
        df_s = np.array(
            [
                flx * math.tanh(fkx * dfx / flx),
                fly * math.tanh(fky * dfy / fly),
                flz * math.tanh(fkz * dfz / flz),
            ]
        )
        ws = self._wl * np.tanh(self._wk * w / self._wl)
        tkx, tky = self._tk_t
        tilt_in = np.array(
            [flx * math.tanh(tkx * dfx / flx), fly * math.tanh(tky * dfy / fly), df_s[0], df_s[1]]
        )
        return self._advance(df_s, ws, self.tilt_filter.step(tilt_in), att)

    def run(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """A series: (n, 3), (n, 3) and optional (n, 3) attitude -> poses (n, 6), from the
        reset state. The state of :meth:`step` is restored afterwards."""
        f = np.asarray(f_body, dtype=np.float64)
        w = np.asarray(omega_body, dtype=np.float64)
        if f.ndim != 2 or f.shape[1] != 3 or w.shape != f.shape:
            raise SeacueError(
                f"f_body and omega_body must both have shape (n, 3), got {f.shape}, {w.shape}"
            )
        n = f.shape[0]
        saved = self._save()
        self.reset()
        att = np.zeros((n, 2))
        e = None
        if self.params.attitude_channel:
            if euler is None:
                e = np.empty((n, 3))
                for i in range(n):
                    e[i] = self._integrate_euler(w[i])
            else:
                e = np.asarray(euler, dtype=np.float64)
                if e.shape != f.shape:
                    raise SeacueError(f"euler must have shape {f.shape}, got {e.shape}")
            att = self._attitude(self.attitude_filter.run(e[:, 0:2]))
        df_s, ws, tilt_in = self._front(f, w, e)
        lp = self.tilt_filter.run(tilt_in)
        out = np.empty((n, 6))
        for i in range(n):
            out[i] = self._advance(df_s[i], ws[i], lp[i], att[i])
        self._restore(saved)
        return out

    def _save(self) -> tuple:
        banks = (self.position_filter, self.tilt_filter, self.angle_filter, self.attitude_filter)
        return (
            tuple(b.get_state() for b in banks),
            self._tilt,
            self._beta,
            self._euler_est.copy(),
            self._att,
        )

    def _restore(self, saved: tuple) -> None:
        banks = (self.position_filter, self.tilt_filter, self.angle_filter, self.attitude_filter)
        for b, x in zip(banks, saved[0], strict=True):
            b.set_state(x)
        self._tilt, self._beta, self._euler_est, self._att = saved[1:5]
