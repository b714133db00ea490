"""Parameters of the classical washout and its named sets.

:class:`ClassicalParams` holds every gain, break frequency and limit of
:class:`seacue.cueing.classical.ClassicalWashout` (the blocks are described there), checked
when it is built; :data:`FLIGHT_CLASSICAL`, :data:`SHIP_CLASSICAL` and :data:`SHIP_ATTITUDE`
are the sets seacue ships.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, spec
from seacue.errors import SeacueError

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

__all__ = ["FLIGHT_CLASSICAL", "SHIP_ATTITUDE", "SHIP_CLASSICAL", "ClassicalParams"]

Vec3 = tuple[float, float, float]
Vec2 = tuple[float, float]


def _axes(unit: str, lo: float, hi: float) -> dict[str, Any]:
    """Metadata of a per-axis field: a tuple, or one number for every axis, each in
    ``[lo, hi]``."""
    return spec(unit, lo, hi, broadcast=True)


P = TypeVar("P", bound="DataclassInstance")


def sample_arrays(f_body: ArrayLike, omega_body: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """One sample's specific force and angular velocity as float arrays of shape (3,)
    (the washouts' common input check); raises SeacueError naming both shapes."""
    f = np.asarray(f_body, dtype=np.float64)
    w = np.asarray(omega_body, dtype=np.float64)
    if f.shape != (3,) or w.shape != (3,):
        raise SeacueError(f"f_body and omega_body must have shape (3,), got {f.shape}, {w.shape}")
    return f, w


def series_arrays(
    f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """A series' specific force, angular velocity (n, 3) and optional attitude (n, 3) as
    float arrays (the washouts' common input check); raises SeacueError naming the shapes."""
    f = np.asarray(f_body, dtype=np.float64)
    w = np.asarray(omega_body, dtype=np.float64)
    if f.ndim != 2 or f.shape[1] != 3 or w.shape != f.shape:
        raise SeacueError(
            f"f_body and omega_body must both have shape (n, 3), got {f.shape}, {w.shape}"
        )
    e = None if euler is None else np.asarray(euler, dtype=np.float64)
    if e is not None and e.shape != f.shape:
        raise SeacueError(f"euler must have shape {f.shape}, got {e.shape}")
    return f, w, e


def replace_params(base: P, values: Mapping[str, Any], what: str) -> P:
    """``base`` (a frozen parameter dataclass) with the fields of ``values`` replaced, checked
    on construction; unknown keys raise, naming the valid ones (``what``: which washout)."""
    names = {f.name for f in fields(base)}
    unknown = sorted(set(values) - names)
    if unknown:
        raise SeacueError(
            f"unknown {what} washout parameter(s) {', '.join(unknown)}; "
            f"valid: {', '.join(sorted(names))}"
        )
    return replace(base, **values)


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
    tilt_accel_limit_deg : float
        Largest tilt-coordination angular acceleration [deg/s^2] (at 1 m above the platform,
        8 deg/s^2 is 0.14 m/s^2, under the perception threshold).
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
        Bound of the translational channel's workspace limiter [m]: the platform's excursion
        stays within ``+-L``, braked before the integrators (step 4 of the classical module's
        notes; the default, 100 m, leaves the channel linear).
    brake_accel : (float, float, float)
        Deceleration with which the workspace limiter brakes towards ``position_limit``
        [m/s^2]; kept below the perception thresholds by default, so that braking is not felt.
    brake_time_s : float
        Time constant with which the limiter's velocity follows its braking envelope [s]
        (at least two samples are used).
    limit_knee : float
        The soft limits of the specific force, the angular velocity and the attitude channel
        are linear up to ``limit_knee`` times their level, then bend smoothly towards it (0:
        the plain ``tanh`` curve) [-].
    gravity_tilt : float
        Share of the vehicle's gravity that the reproduced attitude leaves out (a list, a trim
        or a heel washed out of the rotational or attitude channel) handed to the tilt path
        [-]: 1 renders it by a slow platform tilt, 0 leaves it washed out.
    """

    force_scale: Vec3 = field(default=(0.5, 0.5, 0.5), metadata=_axes("-", 0.0, 10.0))
    force_limit: Vec3 = field(default=(4.0, 4.0, 4.0), metadata=_axes("m/s^2", 1e-6, 100.0))
    hp_force_wn: Vec3 = field(default=(1.25, 1.25, 2.5), metadata=_axes("rad/s", 1e-4, 100.0))
    hp_force_zeta: Vec3 = field(default=(0.707, 0.707, 0.707), metadata=_axes("-", 1e-3, 10.0))
    hp_force_wb: Vec3 = field(default=(0.125, 0.125, 0.25), metadata=_axes("rad/s", 1e-4, 100.0))
    tilt_scale: Vec2 | None = field(default=None, metadata=_axes("-", 0.0, 10.0))
    tilt_wn: Vec2 = field(default=(2.0, 2.0), metadata=_axes("rad/s", 1e-4, 100.0))
    tilt_zeta: Vec2 = field(default=(1.0, 1.0), metadata=_axes("-", 1e-3, 10.0))
    tilt_rate_limit_deg: float = field(default=3.0, metadata=spec("deg/s", 0.0, 90.0))
    tilt_accel_limit_deg: float = field(default=8.0, metadata=spec("deg/s^2", 0.01, 1000.0))
    tilt_limit_deg: float = field(default=20.0, metadata=spec("deg", 0.0, 45.0))
    rate_scale: Vec3 = field(default=(0.5, 0.5, 0.5), metadata=_axes("-", 0.0, 10.0))
    rate_limit: Vec3 = field(default=(0.5, 0.5, 0.5), metadata=_axes("rad/s", 1e-6, 10.0))
    hp_rate_wn: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("rad/s", 1e-4, 100.0))
    hp_rate_zeta: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("-", 1e-3, 10.0))
    attitude_channel: bool = field(default=False, metadata=spec())
    attitude_scale: Vec2 = field(default=(1.0, 1.0), metadata=_axes("-", 0.0, 2.0))
    attitude_limit_deg: Vec2 = field(default=(15.0, 15.0), metadata=_axes("deg", 1e-3, 45.0))
    attitude_wb: Vec2 = field(default=(0.02, 0.02), metadata=_axes("rad/s", 1e-5, 10.0))
    position_limit: Vec3 = field(default=(100.0, 100.0, 100.0), metadata=_axes("m", 1e-3, 100.0))
    brake_accel: Vec3 = field(default=(0.1, 0.1, 0.15), metadata=_axes("m/s^2", 1e-3, 20.0))
    brake_time_s: float = field(default=0.1, metadata=spec("s", 1e-3, 10.0))
    limit_knee: float = field(default=0.6, metadata=spec("-", 0.0, 0.95))
    gravity_tilt: float = field(default=1.0, metadata=spec("-", 0.0, 1.0))

    def __post_init__(self) -> None:
        check_fields(self)

    @classmethod
    def from_dict(
        cls, values: Mapping[str, Any], base: ClassicalParams | None = None
    ) -> ClassicalParams:
        """Build from a mapping (a TOML table) on top of ``base`` (default: the flight set).

        Unknown keys raise, naming the valid ones.
        """
        return replace_params(FLIGHT_CLASSICAL if base is None else base, values, "classical")


#: Flight-simulator style classical set (Reid & Nahon structure): translational high-pass
#: 1.25 rad/s, 0.707, with a 0.125 rad/s first-order break in surge and sway; half-scale cues.
FLIGHT_CLASSICAL = ClassicalParams()

#: Classical structure for ship motion, without the attitude channel: roll and pitch pass the
#: rotational channel at rate gain 1 behind a slow 0.024 rad/s break, the translational and
#: tilt channels see only the kinematic acceleration (gravity is cued once, by the platform's
#: attitude), heave behind a 0.12 rad/s break at gain 0.024, small surge and sway gains
#: (0.038) with a 5 cm workspace. Found by ``scripts/tune_presets.py --preset ship-classical``
#: on the cases of :mod:`seacue.tools.cases` at 100 Hz from the hand-tuned set before it, in
#: two runs (40 evaluations, then 24 with the stroke cap at the earlier set's largest stroke
#: use, 0.86); the README gives the benchmark's figures. Without an attitude estimate the
#: integrated Euler angles of a turn (a yaw rate on a heeled platform) drift in pitch: in the
#: manoeuvres its surge cue is off (nRMSE above 1), which the attitude channel of the default
#: set avoids.
SHIP_CLASSICAL = ClassicalParams(
    force_scale=(0.0381, 0.0381, 0.0244),
    force_limit=(3.0, 3.0, 3.0),
    hp_force_wn=(2.0, 2.0, 0.1172),
    hp_force_zeta=(1.0, 1.0, 0.625),
    hp_force_wb=(0.05, 0.05, 0.05),
    tilt_wn=(1.6, 1.6),
    tilt_zeta=(1.0, 1.0),
    tilt_rate_limit_deg=3.0,
    tilt_limit_deg=10.0,
    rate_scale=(1.0, 1.0, 0.5),
    rate_limit=(0.3, 0.3, 0.3),
    hp_rate_wn=(0.0244, 0.0244, 0.5),
    hp_rate_zeta=(1.0, 1.0, 1.0),
    position_limit=(0.05, 0.05, 0.15),
    gravity_tilt=0.0,
)

#: The ship set, seacue's default (``ClassicalWashout(None, dt)``): the attitude channel
#: reproduces roll and pitch one to one (linear to 7.2 deg, softly limited to 12 deg; 50 s
#: washout), so the translational and tilt channels see only the kinematic acceleration; a
#: heave channel whose break (0.12 rad/s, zeta 0.78) sits below the wave band, so heave is cued
#: in phase at a small gain (0.029, inside a 15 cm workspace); small surge and sway gains
#: (0.031 behind a 0.51 rad/s break) and a tilt path of full gain behind a slow 0.1 rad/s
#: low-pass for sustained accelerations (a turn, a speed change). Found by
#: ``scripts/tune_presets.py --preset ship`` (its module notes state the objective: perceived
#: nRMSE, false and spurious cues, and the hard goals as penalties) on the cases of
#: :mod:`seacue.tools.cases` at 100 Hz, from the hand-tuned set before it, in three runs: 80
#: evaluations, 40 more, then 40 with the attitude limit held at 12 deg and the yaw break at
#: 0.5 rad/s (the search had lowered them to 8 deg and 0.05 rad/s: roll traded for heave
#: correlation, and a yaw washout slow enough to carry the platform beyond a Moog envelope's
#: yaw; both reverted, see the script's notes); the README gives the benchmark's figures. List
#: and trim are washed out (``gravity_tilt`` 0; 1 holds them by the tilt).
SHIP_ATTITUDE = ClassicalParams(
    force_scale=(0.0312, 0.0312, 0.0293),
    force_limit=(3.0, 3.0, 3.0),
    hp_force_wn=(0.512, 0.512, 0.1221),
    hp_force_zeta=(1.0, 1.0, 0.7812),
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
    position_limit=(0.2, 0.2, 0.15),
    gravity_tilt=0.0,
)
