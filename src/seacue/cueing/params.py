"""Parameters of the classical washout and its named sets.

:class:`ClassicalParams` holds every gain, break frequency and limit of
:class:`seacue.cueing.classical.ClassicalWashout` (the blocks are described there), checked
when it is built; :data:`FLIGHT_CLASSICAL`, :data:`SHIP_CLASSICAL` and :data:`SHIP_ATTITUDE`
are the sets seacue ships.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

from seacue.errors import SeacueError

__all__ = ["FLIGHT_CLASSICAL", "SHIP_ATTITUDE", "SHIP_CLASSICAL", "ClassicalParams"]

Vec3 = tuple[float, float, float]
Vec2 = tuple[float, float]


def _vec(name: str, value: object, n: int, lo: float, hi: float) -> tuple[float, ...]:
    bad = f"{name} must be a number or {n} numbers, got {value!r}"
    if isinstance(value, (str, bytes, bool)):
        raise SeacueError(bad)
    try:
        v = tuple(float(x) for x in value)  # type: ignore[attr-defined]
    except TypeError:
        try:
            v = (float(value),) * n  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise SeacueError(bad) from None
    except ValueError:
        raise SeacueError(bad) from None
    if len(v) != n:
        raise SeacueError(f"{name} must have {n} values, got {len(v)}")
    for x in v:
        if not (lo <= x <= hi):
            raise SeacueError(f"{name} values must be in [{lo}, {hi}], got {v}")
    return v


_RANGES: dict[str, tuple[int, float, float]] = {
    "force_scale": (3, 0.0, 10.0),
    "force_limit": (3, 1e-6, 100.0),
    "hp_force_wn": (3, 1e-4, 100.0),
    "hp_force_zeta": (3, 1e-3, 10.0),
    "hp_force_wb": (3, 1e-4, 100.0),
    "tilt_wn": (2, 1e-4, 100.0),
    "tilt_zeta": (2, 1e-3, 10.0),
    "rate_scale": (3, 0.0, 10.0),
    "rate_limit": (3, 1e-6, 10.0),
    "hp_rate_wn": (3, 1e-4, 100.0),
    "hp_rate_zeta": (3, 1e-3, 10.0),
    "attitude_scale": (2, 0.0, 2.0),
    "attitude_limit_deg": (2, 1e-3, 45.0),
    "attitude_wb": (2, 1e-5, 10.0),
    "position_limit": (3, 1e-3, 100.0),
}


@dataclass(frozen=True)
class ClassicalParams:
    """Parameters of :class:`ClassicalWashout`. Triples are per axis ``(x, y, z)`` or
    ``(roll, pitch, yaw)``; pairs are ``(x, y)`` or ``(roll, pitch)``.

    Parameters
    ----------
    force_scale : (float, float, float)
        Gain on the specific-force deviation [-].
    force_limit : (float, float, float)
        Smooth-limiter level on the scaled specific-force deviation [m/s^2].
    hp_force_wn, hp_force_zeta : (float, float, float)
        Second-order translational high-pass: natural frequency [rad/s], damping [-].
    hp_force_wb : (float, float, float)
        First-order translational high-pass break frequency [rad/s].
    tilt_scale : (float, float) or None
        Gain on the specific-force deviation in the tilt path [-]; ``None`` uses
        ``force_scale``.
    tilt_wn, tilt_zeta : (float, float)
        Second-order tilt-coordination low-pass: natural frequency [rad/s], damping [-].
    tilt_rate_limit_deg : float
        Largest tilt-coordination rate [deg/s].
    tilt_limit_deg : float
        Largest tilt-coordination angle [deg].
    rate_scale : (float, float, float)
        Gain on the angular velocity [-].
    rate_limit : (float, float, float)
        Smooth-limiter level on the scaled angular velocity [rad/s].
    hp_rate_wn, hp_rate_zeta : (float, float, float)
        Second-order rotational high-pass: natural frequency [rad/s], damping [-].
    attitude_channel : bool
        Reproduce the vehicle's roll and pitch directly (step 3 of the module docstring).
    attitude_scale : (float, float)
        Gain on roll and pitch in the attitude channel [-].
    attitude_limit_deg : (float, float)
        Smooth-limiter level of the attitude channel [deg].
    attitude_wb : (float, float)
        Break frequency of the attitude channel's first-order washout [rad/s].
    position_limit : (float, float, float)
        Smooth limit on the translational output, ``x = L tanh(x_hp / L)`` [m] (the default,
        100 m, leaves it linear).
    """

    force_scale: Vec3 = (0.5, 0.5, 0.5)
    force_limit: Vec3 = (4.0, 4.0, 4.0)
    hp_force_wn: Vec3 = (1.25, 1.25, 2.5)
    hp_force_zeta: Vec3 = (0.707, 0.707, 0.707)
    hp_force_wb: Vec3 = (0.125, 0.125, 0.25)
    tilt_scale: Vec2 | None = None
    tilt_wn: Vec2 = (2.0, 2.0)
    tilt_zeta: Vec2 = (1.0, 1.0)
    tilt_rate_limit_deg: float = 3.0
    tilt_limit_deg: float = 20.0
    rate_scale: Vec3 = (0.5, 0.5, 0.5)
    rate_limit: Vec3 = (0.5, 0.5, 0.5)
    hp_rate_wn: Vec3 = (1.0, 1.0, 1.0)
    hp_rate_zeta: Vec3 = (1.0, 1.0, 1.0)
    attitude_channel: bool = False
    attitude_scale: Vec2 = (1.0, 1.0)
    attitude_limit_deg: Vec2 = (15.0, 15.0)
    attitude_wb: Vec2 = (0.02, 0.02)
    position_limit: Vec3 = (100.0, 100.0, 100.0)

    def __post_init__(self) -> None:
        for name, (n, lo, hi) in _RANGES.items():
            object.__setattr__(self, name, _vec(name, getattr(self, name), n, lo, hi))
        if self.tilt_scale is not None:
            object.__setattr__(
                self, "tilt_scale", _vec("tilt_scale", self.tilt_scale, 2, 0.0, 10.0)
            )
        for name, lo, hi in (("tilt_rate_limit_deg", 0.0, 90.0), ("tilt_limit_deg", 0.0, 45.0)):
            v = float(getattr(self, name))
            if not (lo <= v <= hi):
                raise SeacueError(f"{name} must be in [{lo}, {hi}], got {v}")
            object.__setattr__(self, name, v)
        if not isinstance(self.attitude_channel, bool):
            raise SeacueError(
                f"attitude_channel must be true or false, got {self.attitude_channel!r}"
            )

    @classmethod
    def from_dict(
        cls, values: dict[str, object], base: ClassicalParams | None = None
    ) -> ClassicalParams:
        """Build from a mapping (a TOML table) on top of ``base`` (default: the flight set).

        Unknown keys raise, naming the valid ones.
        """
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            raise SeacueError(
                f"unknown classical washout parameter(s) {', '.join(unknown)}; "
                f"valid: {', '.join(sorted(names))}"
            )
        return replace(FLIGHT_CLASSICAL if base is None else base, **values)  # type: ignore[arg-type]


#: Flight-simulator style classical set (Reid & Nahon structure): translational high-pass
#: 1.25 rad/s, 0.707, with a 0.125 rad/s first-order break in surge and sway; half-scale cues.
FLIGHT_CLASSICAL = ClassicalParams()

#: Classical structure tuned for ship motion, without the attitude channel. Chosen on the
#: built-in sea states (``benchmarks/cueing.py``; a Nelder-Mead search over the gains, break
#: frequencies and output limits, minimising the mean normalised perceived RMSE of specific
#: force and roll and pitch rate with a penalty on stroke use above 0.95): roll and pitch
#: pass the rotational channel almost whole (0.1 rad/s break), and surge and sway get almost
#: no translation (a 1 cm soft limit), because the translational channel's input holds the
#: gravity part of the ship's roll and pitch, which the rotational channel already renders.
SHIP_CLASSICAL = ClassicalParams(
    force_scale=(0.25, 0.25, 0.10),
    force_limit=(3.0, 3.0, 3.0),
    hp_force_wn=(0.45, 0.45, 0.48),
    hp_force_zeta=(1.0, 1.0, 1.0),
    hp_force_wb=(0.05, 0.05, 0.05),
    tilt_wn=(1.0, 1.0),
    tilt_zeta=(1.0, 1.0),
    tilt_rate_limit_deg=3.0,
    tilt_limit_deg=10.0,
    rate_scale=(1.0, 1.0, 0.5),
    rate_limit=(0.3, 0.3, 0.3),
    hp_rate_wn=(0.1, 0.1, 0.5),
    hp_rate_zeta=(1.0, 1.0, 1.0),
    position_limit=(0.01, 0.01, 0.07),
)

#: The ship set, seacue's default (``ClassicalWashout(None, dt)``): the attitude channel
#: reproduces roll and pitch one to one (soft limit 12 deg, which keeps the rough sea state
#: inside the stroke: 0.92 of it in the worst direction of ``benchmarks/cueing.py``, against
#: 0.95 with 15 deg; 50 s washout), so the
#: translational and tilt channels see only the kinematic acceleration. Tuned like
#: :data:`SHIP_CLASSICAL`: small translational gains with breaks below the wave band and soft
#: output limits (20 cm surge and sway, 8 cm heave: the heave of a large ship in a seaway
#: needs metres and is given a small share), and a tilt path of full gain behind a slow
#: 0.1 rad/s low-pass, which renders sustained accelerations (a turn, a speed change) and
#: leaves wave-frequency ones alone (it costs nothing on the sea states, see the README).
SHIP_ATTITUDE = ClassicalParams(
    force_scale=(0.08, 0.08, 0.12),
    force_limit=(3.0, 3.0, 3.0),
    hp_force_wn=(0.2, 0.2, 0.5),
    hp_force_zeta=(1.0, 1.0, 1.0),
    hp_force_wb=(0.05, 0.05, 0.05),
    tilt_scale=(1.0, 1.0),
    tilt_wn=(0.1, 0.1),
    tilt_zeta=(1.0, 1.0),
    tilt_rate_limit_deg=3.0,
    tilt_limit_deg=10.0,
    rate_scale=(1.0, 1.0, 0.5),
    rate_limit=(0.3, 0.3, 0.3),
    hp_rate_wn=(0.1, 0.1, 0.5),
    hp_rate_zeta=(1.0, 1.0, 1.0),
    attitude_channel=True,
    attitude_scale=(1.0, 1.0),
    attitude_limit_deg=(12.0, 12.0),
    attitude_wb=(0.02, 0.02),
    position_limit=(0.2, 0.2, 0.08),
)
