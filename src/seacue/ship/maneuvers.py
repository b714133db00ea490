"""Standard manoeuvres and their indices: turning circle and zig-zag (IMO MSC.137(76)).

Both start from a straight course at the approach speed with the propeller at its service
rate, the rudder executed at ``t = 0`` and moved by the steering gear at its rate limit
(:mod:`seacue.ship.dynamics`). Indices are taken from midship, with crossings found by
linear interpolation between steps:

- turning: advance and transfer at 90 deg change of heading, tactical diameter (transfer at
  180 deg), ``t90`` and ``t180``, the steady turning diameter ``2 U / |r|`` averaged over the
  last quarter turn simulated, the speed ratio ``U / U0`` there, the steady and the largest
  heel (positive: to starboard);
- zig-zag ``A/R``: rudder ``R`` to starboard, reversed each time the heading deviation
  reaches ``A`` (at the crossing inside the step, see :mod:`seacue.ship.dynamics`; the
  switch times are interpolated to the crossing); the overshoot angles are the heading
  extremes beyond ``A`` (in order), at the peak times found from the sign changes of the
  yaw rate (parabolic interpolation).

The indices of the KVLCC2 L7 model agree with an independent implementation of the MMG
equations (SciPy RK45 at ``rtol = 1e-10`` with the switches located exactly,
``tests/ship/mmg_reference.py``) to 1e-3 deg and 1e-5 L at the default step
(``tests/ship/test_maneuvers.py``).

References
----------
IMO Resolution MSC.137(76) (2002), Standards for ship manoeuvrability, and MSC/Circ.1053
(the definitions of advance, transfer, tactical diameter and overshoot angles).
H. Yasukawa, Y. Yoshimura, *J. Mar. Sci. Technol.* 20 (2015) 37-52, section 4 (KVLCC2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import SeacueError
from seacue.ship.compiled import CompiledShip
from seacue.ship.dynamics import ModelConfig
from seacue.ship.presets import ShipParams

__all__ = ["Maneuvers", "TurningResult", "ZigzagResult"]


@dataclass(frozen=True)
class TurningResult:
    """Indices of a turning circle (lengths in ship lengths, angles in degrees)."""

    advance_L: float
    transfer_L: float
    tactical_diameter_L: float
    steady_diameter_L: float
    t90_s: float
    t180_s: float
    speed_ratio: float
    heel_steady_deg: float
    heel_max_deg: float
    t: FloatArray
    states: FloatArray

    def as_dict(self) -> dict[str, Any]:
        """The indices (no series) as a JSON-ready dict."""
        keys = (
            "advance_L",
            "transfer_L",
            "tactical_diameter_L",
            "steady_diameter_L",
            "t90_s",
            "t180_s",
            "speed_ratio",
            "heel_steady_deg",
            "heel_max_deg",
        )
        return {k: float(getattr(self, k)) for k in keys}


@dataclass(frozen=True)
class ZigzagResult:
    """Indices of a zig-zag manoeuvre."""

    overshoots_deg: list[float]
    peak_times_s: list[float]
    switch_times_s: list[float]
    t: FloatArray
    states: FloatArray

    def as_dict(self) -> dict[str, Any]:
        """The indices as a JSON-ready dict."""
        return {
            "overshoots_deg": [float(v) for v in self.overshoots_deg],
            "peak_times_s": [float(v) for v in self.peak_times_s],
            "switch_times_s": [float(v) for v in self.switch_times_s],
        }


def _crossing(t: FloatArray, y: FloatArray, level: float) -> int | None:
    above = np.flatnonzero(y >= level)
    return None if above.size == 0 else int(above[0])


def _interp_at(t: FloatArray, y: FloatArray, z: FloatArray, level: float) -> tuple[float, float]:
    """Time and value of ``z`` where ``y`` first reaches ``level`` (linear interpolation)."""
    k = _crossing(t, y, level)
    if k is None:
        raise SeacueError(f"the manoeuvre did not reach a heading change of {level} rad")
    if k == 0:
        return float(t[0]), float(z[0])
    w = (level - y[k - 1]) / (y[k] - y[k - 1])
    return float(t[k - 1] + w * (t[k] - t[k - 1])), float(z[k - 1] + w * (z[k] - z[k - 1]))


class Maneuvers:
    """Turning circles and zig-zags of one ship (calm water, compiled model).

    Parameters
    ----------
    ship : ShipParams
        The ship.
    dt : float or None
        Step [s]; default ``L / U0 / 60`` (0.1 s for the 7 m model, about 0.67 s at 320 m).
    dof : int
        3 (MMG) or 4 (with roll; gives the heel).
    speed, rps : float or None
        Approach speed [m/s] and propeller rate [1/s]; default the ship's service values.
    """

    def __init__(
        self,
        ship: ShipParams,
        dt: float | None = None,
        dof: int = 4,
        speed: float | None = None,
        rps: float | None = None,
    ) -> None:
        if dof not in (3, 4):
            raise SeacueError(f"manoeuvres use dof 3 or 4, got {dof}")
        self.ship = ship
        self.speed = ship.service_speed if speed is None else float(speed)
        self.rps = ship.rps if rps is None else float(rps)
        self.dt = ship.length / self.speed / 60.0 if dt is None else float(dt)
        ship.check_speed(self.speed)
        self.engine = CompiledShip(ship, ModelConfig(dof=dof), self.dt, chunk=200)
        self.model = self.engine.model
        self.params = self.model.params()

    def _run(self, controls: FloatArray) -> tuple[FloatArray, FloatArray]:
        x0 = self.model.initial_state(self.speed)
        states = self.engine.run(x0, controls, self.params)
        return states[:, self.model.idx["t"]], states

    def turning(self, rudder_deg: float, turns: float = 1.5) -> TurningResult:
        """Turning circle with the rudder at ``rudder_deg`` (positive: to starboard).

        Simulates until the heading has changed by ``turns`` full turns (at most 200 L/U0).
        """
        if not 0.0 < abs(rudder_deg) <= math.degrees(self.ship.rudder.max_angle):
            raise SeacueError(
                f"rudder_deg must be non-zero and within the rudder's "
                f"{math.degrees(self.ship.rudder.max_angle):.0f} deg, got {rudder_deg}"
            )
        i = self.model.idx
        sign = 1.0 if rudder_deg > 0 else -1.0
        t_max = 200.0 * self.ship.length / self.speed
        chunk = max(1, round(10.0 * self.ship.length / self.speed / self.dt))
        x = self.model.initial_state(self.speed)
        parts = [x[None, :]]
        u = np.array([math.radians(rudder_deg), self.rps, 0.0, 0.0, 0.0])
        while True:
            ctl = np.tile(u, (chunk, 1))
            seg = self.engine.run(parts[-1][-1], ctl, self.params)[1:]
            parts.append(seg)
            if abs(seg[-1, i["psi"]]) >= turns * 2.0 * math.pi:
                break
            if seg[-1, i["t"]] > t_max:
                raise SeacueError(f"no {turns} turns within {t_max:.0f} s")
        states = np.concatenate(parts)
        t = states[:, i["t"]]
        dpsi = sign * states[:, i["psi"]]
        xs, ys = states[:, i["x"]], sign * states[:, i["y"]]
        L = self.ship.length
        t90, adv = _interp_at(t, dpsi, xs, math.pi / 2)
        _, trans = _interp_at(t, dpsi, ys, math.pi / 2)
        t180, tact = _interp_at(t, dpsi, ys, math.pi)
        last = dpsi >= dpsi[-1] - math.pi / 2
        uu, vv, rr = states[last, i["u"]], states[last, i["v"]], states[last, i["r"]]
        speed = np.hypot(uu, vv)
        d_steady = float(np.mean(2.0 * speed / np.abs(rr)))
        if "phi" in i:
            phi = states[:, i["phi"]]
            heel_s = math.degrees(float(np.mean(phi[last])))
            heel_m = math.degrees(float(phi[np.argmax(np.abs(phi))]))
        else:
            heel_s = heel_m = 0.0
        return TurningResult(
            advance_L=adv / L,
            transfer_L=trans / L,
            tactical_diameter_L=tact / L,
            steady_diameter_L=d_steady / L,
            t90_s=t90,
            t180_s=t180,
            speed_ratio=float(np.mean(speed)) / self.speed,
            heel_steady_deg=heel_s,
            heel_max_deg=heel_m,
            t=t,
            states=states,
        )

    def zigzag(
        self,
        angle_deg: float,
        rudder_deg: float | None = None,
        overshoots: int = 4,
    ) -> ZigzagResult:
        """Zig-zag ``angle_deg / rudder_deg`` (rudder defaults to the angle), first to starboard.

        Simulates until ``overshoots`` heading extremes are found (at most 200 L/U0).
        """
        rud = angle_deg if rudder_deg is None else rudder_deg
        if not (0.0 < angle_deg <= 90.0 and 0.0 < rud <= math.degrees(self.ship.rudder.max_angle)):
            raise SeacueError(
                f"zig-zag needs 0 < angle_deg <= 90 and 0 < rudder_deg <= the largest rudder "
                f"angle, got {angle_deg} / {rud}"
            )
        i = self.model.idx
        L, U0 = self.ship.length, self.speed
        n = round(200.0 * L / U0 / self.dt)
        ctl = np.tile([0.0, self.rps, math.radians(rud), math.radians(angle_deg), 0.0], (n, 1))
        chunk = max(1, round(10.0 * L / U0 / self.dt))
        x = self.model.initial_state(self.speed)
        parts = [x[None, :]]
        k = 0
        peaks_t: list[float] = []
        peaks_v: list[float] = []
        while k < n:
            seg = self.engine.run(parts[-1][-1], ctl[k : k + chunk], self.params)[1:]
            parts.append(seg)
            k += chunk
            states = np.concatenate(parts)
            peaks_t, peaks_v = _extrema(states[:, i["t"]], states[:, i["psi"]], states[:, i["r"]])
            if len(peaks_t) >= overshoots:
                break
        states = np.concatenate(parts)
        t = states[:, i["t"]]
        zz = states[:, i["zz"]]
        a = math.radians(angle_deg)
        psi = states[:, i["psi"]]
        switches = [
            _switch_time(t, zz[j] * psi, int(j), a) for j in np.flatnonzero(np.diff(zz) != 0.0)
        ]
        over = [math.degrees(abs(v) - a) for v in peaks_v[:overshoots]]
        return ZigzagResult(
            overshoots_deg=over,
            peak_times_s=[float(v) for v in peaks_t[:overshoots]],
            switch_times_s=switches,
            t=t,
            states=states,
        )


def _switch_time(t: FloatArray, dev: FloatArray, j: int, angle: float) -> float:
    """Time in the step ``j -> j + 1`` (where the rudder reversed) at which the deviation
    ``dev`` reached ``angle`` (linear interpolation; the step start if it had already)."""
    d0, d1 = dev[j], dev[j + 1]
    if d0 >= angle or d1 <= d0:
        return float(t[j])
    w = min(1.0, (angle - d0) / (d1 - d0))
    return float(t[j] + w * (t[j + 1] - t[j]))


def _extrema(t: FloatArray, psi: FloatArray, r: FloatArray) -> tuple[list[float], list[float]]:
    """Heading extremes where the yaw rate changes sign, refined by a parabola through three
    samples."""
    idx = np.flatnonzero(np.sign(r[1:]) != np.sign(r[:-1])) + 1
    ts: list[float] = []
    vs: list[float] = []
    for k in idx:
        if k < 1 or k + 1 >= t.size or abs(r[k - 1]) < 1e-12:
            continue
        y0, y1, y2 = psi[k - 1], psi[k], psi[k + 1]
        den = y0 - 2.0 * y1 + y2
        h = t[k] - t[k - 1]
        off = 0.5 * (y0 - y2) / den if den != 0.0 else 0.0
        off = max(-1.0, min(1.0, off))
        ts.append(float(t[k] + off * h))
        vs.append(float(y1 - 0.25 * (y0 - y2) * off))
    return ts, vs
