"""The classical washout's step compiled to C, for the real-time tick.

:class:`CompiledWashout` runs :meth:`seacue.cueing.classical.ClassicalWashout.step` for one
parameter set as one C call: the same blocks in the same order (the attitude channel and its
gravity term, the soft limiters, the tilt low-pass with its angle and rate limits, the
rotation of the specific force by the platform attitude, the position and angle filters as
their discrete state-space step matrices), written once as a CasADi SX graph with the
parameter set's numbers in it, compiled and cached by :func:`seacue.compiled.cache.compile_casadi`
(one library per parameter set and sample time, built in a second or two the first time).

The Python class stays the reference and the offline tool (``run``, the plots, the tuning):
the tests run both on the same ship motion. With the attitude channel the compiled step takes
the vehicle attitude from its input (every service source gives it; without one it holds the
last attitude given); it keeps its state in one vector and offers ``step`` and ``reset``,
which is all the service uses. Without a C compiler the
service runs the Python class.
"""

from __future__ import annotations

import hashlib
import logging
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.compiled.cache import compile_casadi
from seacue.cueing.classical import ClassicalWashout, rotate_to_inertial
from seacue.frames import G

__all__ = ["CompiledWashout", "compiled_washout"]

log = logging.getLogger(__name__)

_cache: dict[str, Any] = {}


def _banks(wo: ClassicalWashout) -> tuple[Any, ...]:
    return (wo.position_filter, wo.tilt_filter, wo.angle_filter, wo.attitude_filter)


def _build(wo: ClassicalWashout) -> Any:
    import casadi as ca

    p = wo.params
    banks = _banks(wo)
    sizes = [b.step_matrix.shape[1] - b.channels for b in banks]
    n_state = sum(sizes) + 2 + 3 + 2
    f = ca.SX.sym("f", 3)
    w = ca.SX.sym("w", 3)
    e = ca.SX.sym("e", 3)
    s = ca.SX.sym("s", n_state)
    parts, i = [], 0
    for m in sizes:
        parts.append(s[i : i + m])
        i += m
    xp, xt, xg, xa = parts
    t_roll, t_pitch = s[i], s[i + 1]
    br, bp, by = s[i + 2], s[i + 3], s[i + 4]
    a_r, a_p = s[i + 5], s[i + 6]

    def bank_step(bank: Any, x: Any, u: Any) -> tuple[Any, Any]:
        out = ca.mtimes(ca.DM(bank.step_matrix), ca.vertcat(x, u))
        m = x.shape[0]
        return out[:m], out[m:]

    def soft(limit: Any, gain: Any, x: Any) -> Any:
        return limit * ca.tanh(gain * x / limit)

    fk, fl, tk = wo._fk_t, wo._fl_t, wo._tk_t
    wk, wl = wo._wk.tolist(), wo._wl.tolist()
    if p.attitude_channel:
        xa_n, ya = bank_step(banks[3], xa, e[0:2])
        al, ak = wo._al.tolist(), wo._ak.tolist()
        att = [soft(al[0], ak[0], ya[0]), soft(al[1], ak[1], ya[1])]
        cpe = ca.cos(e[1])
        g = [G * ca.sin(e[1]), -G * cpe * ca.sin(e[0]), -G * cpe * ca.cos(e[0])]
    else:
        xa_n = xa
        att = [0.0, 0.0]
        g = [0.0, 0.0, -G]
    df = [f[k] - g[k] for k in range(3)]
    df_s = [soft(fl[k], fk[k], df[k]) for k in range(3)]
    ws = [soft(wl[k], wk[k], w[k]) for k in range(3)]
    tilt_in = ca.vertcat(soft(fl[0], tk[0], df[0]), soft(fl[1], tk[1], df[1]), df_s[0], df_s[1])
    xt_n, lp = bank_step(banks[1], xt, tilt_in)
    tm, ts = wo._tilt_max, wo._tilt_step

    def clamp(x: Any, lo: Any, hi: Any) -> Any:
        return ca.fmin(ca.fmax(x, lo), hi)

    sx = clamp(lp[0] / G, -tm, tm)
    sy = clamp(lp[1] / G, -tm, tm)
    t_roll_n = t_roll + clamp(-ca.asin(sy) - t_roll, -ts, ts)
    t_pitch_n = t_pitch + clamp(ca.asin(sx) - t_pitch, -ts, ts)
    ca_p = ca.cos(a_p)
    fx = G * ca.sin(a_p) + df_s[0] + lp[0] - lp[2]
    fy = -G * ca_p * ca.sin(a_r) + df_s[1] + lp[1] - lp[3]
    fz = -G * ca_p * ca.cos(a_r) + df_s[2]
    cr, sr = ca.cos(br), ca.sin(br)
    cp, sp = ca.cos(bp), ca.sin(bp)
    ax, ay, az = rotate_to_inertial((cr, sr, cp, sp, ca.cos(by), ca.sin(by)), fx, fy, fz)
    xp_n, pos = bank_step(banks[0], xp, ca.vertcat(ax, ay, az))
    pl = wo._pl.tolist()
    pos = [pl[k] * ca.tanh(pos[k] / pl[k]) for k in range(3)]
    p_, q_, r_ = ws
    tp = sp / cp
    mask = wo._rot_mask.tolist()
    rates = ca.vertcat(
        mask[0] * (p_ + (sr * q_ + cr * r_) * tp),
        mask[1] * (cr * q_ - sr * r_),
        mask[2] * ((sr * q_ + cr * r_) / cp),
    )
    xg_n, ang = bank_step(banks[2], xg, rates)
    roll = ang[0] + t_roll_n + att[0]
    pitch = ang[1] + t_pitch_n + att[1]
    pose = ca.vertcat(pos[0], pos[1], pos[2], roll, pitch, ang[2])
    s_n = ca.vertcat(
        xp_n, xt_n, xg_n, xa_n, t_roll_n, t_pitch_n, roll, pitch, ang[2], att[0], att[1]
    )
    return ca.Function(
        "seacue_washout_step",
        [f, w, e, s],
        [ca.cse(pose), ca.cse(s_n)],
        ["f", "w", "e", "s"],
        ["pose", "s_next"],
    )


class CompiledWashout:
    """The compiled step of one :class:`ClassicalWashout` (see the module notes).

    ``step(f_body, omega_body, euler)`` and ``reset()`` as the Python class; ``params`` and
    ``dt`` are the washout's.
    """

    def __init__(self, function: Any, washout: ClassicalWashout, n_state: int) -> None:
        self.params = washout.params
        self.dt = washout.dt
        self._attitude = washout.params.attitude_channel
        self._f = np.zeros(3)
        self._w = np.zeros(3)
        self._e = np.zeros(3)
        self._s = np.zeros(n_state)
        self._pose = np.zeros(6)
        self._s_next = np.zeros(n_state)
        self._buf, self._eval = function.buffer()
        for k, a in enumerate((self._f, self._w, self._e, self._s)):
            self._buf.set_arg(k, memoryview(a))
        self._buf.set_res(0, memoryview(self._pose))
        self._buf.set_res(1, memoryview(self._s_next))

    def reset(self) -> None:
        """Neutral pose, every state zero (as :meth:`ClassicalWashout.reset`)."""
        self._s[:] = 0.0

    def step(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> FloatArray:
        """One sample -> pose (6,) [m, rad] (a new array)."""
        if euler is not None:
            self._e[:] = euler
        # (Without euler the attitude channel holds the last attitude given, zero at first:
        # every service source gives one; the Python class integrates the rates instead.)
        self._f[:] = f_body
        self._w[:] = omega_body
        self._eval()
        self._s[:] = self._s_next
        return self._pose.copy()


def compiled_washout(washout: ClassicalWashout) -> CompiledWashout | None:
    """The compiled step for ``washout``'s parameters and sample time, starting from the reset
    state; None where it cannot be compiled (logged)."""
    key = hashlib.sha256(repr((washout.params, washout.dt)).encode()).hexdigest()
    if key not in _cache:
        try:
            fn = _build(washout)
            built = compile_casadi([fn], "the washout step")
        except Exception as exc:  # any CasADi problem: the Python washout runs, say why
            log.warning("compiled washout unavailable: %s", exc)
            built = None
        _cache[key] = None if built is None else (built[0][0], fn.size1_in(3))
    entry = _cache[key]
    if entry is None:
        return None
    return CompiledWashout(entry[0], washout, entry[1])
