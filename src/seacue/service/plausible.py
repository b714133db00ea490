"""Physical plausibility of vehicle-motion input: ranges and rates of change a ship cannot
exceed, checked on every sample before it reaches the resampler or the washout.

A sample is rejected when any component is outside its range, or when it changed faster than
allowed since the last *accepted* sample (rates by the samples' time stamps, or their arrival
times when they carry none). The reference stays the last accepted sample, so a burst of
rejected samples cannot walk the reference away, and a good stream after a bad one is
accepted again as soon as the allowed change (rate times elapsed time) covers the distance.

Why the defaults of :class:`PlausibleSettings` are safe for any ship:

- ``f_max_mps2 = 30`` [m/s^2] per component, about 3 g: gravity alone is 9.81; ship motion
  criteria (NORDFORSK 1987) put vertical accelerations on a bridge at 0.15-0.3 g in heavy
  weather, and even bow slamming of fast craft stays well below 3 g at the helm.
- ``omega_max_rad_s = 2`` [rad/s] per component (115 deg/s): roll periods of ships are 5-30 s,
  so 30 deg of roll at a 5 s period peaks at 0.66 rad/s; a yacht broaching yaws at a fraction
  of a rad/s.
- ``roll_pitch_max_deg = 60`` [deg]: past the angle of vanishing stability of most ships;
  a bridge simulator that reports more has lost the vessel (or its data).
- ``f_rate_max_mps3 = 500`` [m/s^3]: 5 m/s^2 within 10 ms, more than a slam at the wheelhouse;
  the simulated jerk of a ship is of order 1-10 m/s^3.
- ``omega_rate_max_rad_s2 = 50`` [rad/s^2]: 0.5 rad/s within 10 ms.

Rates between samples closer in time than :data:`MIN_RATE_DT_S` are taken over that time, so
two samples that arrive in one tick (no time stamps) are not compared over a near-zero time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from seacue.config import check_fields, spec

__all__ = ["MIN_RATE_DT_S", "Implausible", "PlausibilityCheck", "PlausibleSettings"]

#: Shortest time over which a rate of change is computed [s] (the period of a 100 Hz sender).
MIN_RATE_DT_S = 0.01

_F = ("f_x", "f_y", "f_z")
_W = ("omega_x", "omega_y", "omega_z")
_E = ("roll", "pitch")


@dataclass(frozen=True)
class PlausibleSettings:
    """Physical ranges that vehicle-motion input must lie in (``[source.plausible]``); a
    sample outside any of them is rejected and counted (by reason) and never reaches the
    washout. The module docstring says why each default is safe.

    Parameters
    ----------
    f_max_mps2 : float
        Largest magnitude of each specific-force component [m/s^2] (default 30, about 3 g).
    omega_max_rad_s : float
        Largest magnitude of each angular-velocity component [rad/s] (default 2).
    roll_pitch_max_deg : float
        Largest roll and pitch magnitude [deg] (default 60).
    f_rate_max_mps3 : float
        Largest change of a specific-force component between two accepted samples, per
        second of their time stamps [m/s^3] (default 500).
    omega_rate_max_rad_s2 : float
        The same for the angular velocity [rad/s^2] (default 50).
    """

    f_max_mps2: float = field(default=30.0, metadata=spec("m/s^2", 10.0, 1000.0))
    omega_max_rad_s: float = field(default=2.0, metadata=spec("rad/s", 0.01, 100.0))
    roll_pitch_max_deg: float = field(default=60.0, metadata=spec("deg", 1.0, 90.0))
    f_rate_max_mps3: float = field(default=500.0, metadata=spec("m/s^3", 1.0, 1e6))
    omega_rate_max_rad_s2: float = field(default=50.0, metadata=spec("rad/s^2", 0.1, 1e5))

    def __post_init__(self) -> None:
        check_fields(self, "source.plausible")


class Implausible(str):
    """The message of a rejected sample (a ``str``), with its reason word in ``reason``
    (``f_range``, ``omega_range``, ``attitude_range``, ``f_rate`` or ``omega_rate``); the
    message starts with the reason and a colon."""

    reason: str

    def __new__(cls, reason: str, detail: str) -> Implausible:
        self = super().__new__(cls, f"{reason}: {detail}")
        self.reason = reason
        return self


def _floats(values: ArrayLike) -> list[float]:
    """Three (or more) values as Python floats (an ndarray's tolist() is the fast way)."""
    tolist = getattr(values, "tolist", None)
    if tolist is not None:
        out = tolist()
        if isinstance(out, list):
            return out
    return [float(v) for v in np.asarray(values, dtype=np.float64).ravel()]


class PlausibilityCheck:
    """The checks of one :class:`PlausibleSettings`.

    Parameters
    ----------
    settings : PlausibleSettings
        The ranges (``[source.plausible]``).

    Notes
    -----
    :meth:`check` returns None for a plausible sample (which becomes the reference for the
    rates) or an :class:`Implausible` message, whose ``reason`` is ``f_range``,
    ``omega_range``, ``attitude_range``, ``f_rate`` or ``omega_rate`` (the message starts with
    it, as a :class:`~seacue.errors.ProtocolError`'s does).
    """

    def __init__(self, settings: PlausibleSettings) -> None:
        self.settings = settings
        self.f_max = settings.f_max_mps2
        self.w_max = settings.omega_max_rad_s
        self.att_max = math.radians(settings.roll_pitch_max_deg)
        self.f_rate = settings.f_rate_max_mps3
        self.w_rate = settings.omega_rate_max_rad_s2
        self._last: tuple[float, list[float], list[float]] | None = None

    def reset(self) -> None:
        """Forget the reference sample (after a source was forgotten or restarted)."""
        self._last = None

    def ranges(self, f: ArrayLike, omega: ArrayLike, euler: ArrayLike) -> Implausible | None:
        """The range check alone: None or the reason message (see the class notes)."""
        return self._ranges(_floats(f), _floats(omega), _floats(euler))

    def _ranges(self, f: list[float], w: list[float], e: list[float]) -> Implausible | None:
        # Scalar code: it runs on every sample of the real-time path, on nine values.
        fm, wm, am = self.f_max, self.w_max, self.att_max
        if (
            -fm <= f[0] <= fm
            and -fm <= f[1] <= fm
            and -fm <= f[2] <= fm
            and -wm <= w[0] <= wm
            and -wm <= w[1] <= wm
            and -wm <= w[2] <= wm
            and -am <= e[0] <= am
            and -am <= e[1] <= am
            and math.isfinite(e[2])
        ):
            return None  # (NaN fails every comparison: it takes the path below)
        s = self.settings
        for names, vals, lim, key, reason in (
            (_F, f, fm, "f_max_mps2", "f_range"),
            (_W, w, wm, "omega_max_rad_s", "omega_range"),
        ):
            for name, v in zip(names, vals, strict=False):
                if not abs(v) <= lim:
                    return Implausible(
                        reason,
                        f"source.plausible.{key} = {getattr(s, key):g} exceeded: {name} = {v:.6g}",
                    )
        for name, v in zip(_E, e[0:2], strict=True):
            if not abs(v) <= am:
                return Implausible(
                    "attitude_range",
                    f"source.plausible.roll_pitch_max_deg = {s.roll_pitch_max_deg:g} exceeded: "
                    f"{name} = {math.degrees(v):.6g} deg",
                )
        return Implausible("attitude_range", f"yaw = {e[2]} is not finite")

    def _rates(self, t: float, f: list[float], w: list[float]) -> Implausible | None:
        if self._last is None:
            return None
        t0, f0, w0 = self._last
        dt = max(t - t0, MIN_RATE_DT_S)
        s = self.settings
        for names, a, b, lim, key, reason in (
            (_F, f, f0, self.f_rate, "f_rate_max_mps3", "f_rate"),
            (_W, w, w0, self.w_rate, "omega_rate_max_rad_s2", "omega_rate"),
        ):
            d = [abs(x - y) for x, y in zip(a, b, strict=True)]
            i = max(range(3), key=d.__getitem__)
            if not d[i] <= lim * dt:
                return Implausible(
                    reason,
                    f"source.plausible.{key} = {getattr(s, key):g} exceeded: "
                    f"{names[i]} changed by {d[i]:.6g} in {t - t0:.6g} s",
                )
        return None

    def check(
        self, t: float, f: ArrayLike, omega: ArrayLike, euler: ArrayLike
    ) -> Implausible | None:
        """Check one sample at time ``t`` [s] (its time stamp, or its arrival time).

        Returns
        -------
        Implausible or None
            None if plausible (the sample is then the reference for the next rates), else
            the message with its ``reason``; a rejected sample leaves the reference unchanged.
        """
        fl, wl = _floats(f), _floats(omega)
        why = self._ranges(fl, wl, _floats(euler))
        if why is not None:
            return why
        why = self._rates(float(t), fl, wl)
        if why is None:
            self._last = (float(t), fl, wl)
        return why

    def check_series(
        self, t: ArrayLike, f: ArrayLike, omega: ArrayLike, euler: ArrayLike
    ) -> tuple[int, str] | None:
        """Check a whole recording (rows in time order).

        Returns
        -------
        (int, str) or None
            None if every row is plausible, else the first bad row (0-based) and the reason
            message. The rates are taken between consecutive rows (each row is accepted or
            the recording is refused, so consecutive rows are consecutive accepted samples).
        """
        ta = np.asarray(t, dtype=np.float64)
        fa = np.asarray(f, dtype=np.float64)
        wa = np.asarray(omega, dtype=np.float64)
        ea = np.asarray(euler, dtype=np.float64)
        bad = ~(np.abs(fa) <= self.f_max).all(axis=1)
        bad |= ~(np.abs(wa) <= self.w_max).all(axis=1)
        bad |= ~(np.abs(ea[:, 0:2]) <= self.att_max).all(axis=1)
        bad |= ~np.isfinite(ea[:, 2])
        if ta.size > 1:
            dt = np.maximum(np.diff(ta), MIN_RATE_DT_S)[:, None]
            rb = (np.abs(np.diff(fa, axis=0)) > self.f_rate * dt).any(axis=1)
            rb |= (np.abs(np.diff(wa, axis=0)) > self.w_rate * dt).any(axis=1)
            bad[1:] |= rb
        idx = np.flatnonzero(bad)
        if idx.size == 0:
            return None
        i = int(idx[0])
        self.reset()
        if i > 0:
            self.check(ta[i - 1], fa[i - 1], wa[i - 1], ea[i - 1])
        why = self.check(ta[i], fa[i], wa[i], ea[i])
        self.reset()
        return i, str(why)
