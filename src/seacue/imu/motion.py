"""Turn an :class:`~seacue.imu.readers.ImuLog` (sensor axes) into a
:class:`~seacue.motion.VehicleMotion` (vehicle body FRD, NED attitude, uniform time grid).

Steps, in order: cut the time window; rotate every sample into body axes (mounting and
accelerometer sign); trim rows at either end that miss a needed quantity; fill interior gaps
no longer than ``max_gap_s`` by linear interpolation (longer gaps raise, naming the time
range); resample onto a uniform grid (with a zero-phase anti-alias low-pass when the rate goes
down); optionally build the specific force from the attitude (and speed) or the attitude from
the rates; check the measured specific force against gravity from the attitude.
"""

from __future__ import annotations

import logging
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import (
    G,
    euler_from_matrix,
    euler_rates_from_body_rates,
    euler_to_matrix,
    rot_z,
    wrap_angle,
)
from seacue.frames import specific_force as _specific_force
from seacue.imu.readers import ImuLog
from seacue.motion import VehicleMotion

__all__ = [
    "SPECIFIC_FORCE_MODES",
    "Mounting",
    "axis_matrix",
    "resample_uniform",
    "specific_force_from_attitude",
    "to_vehicle_motion",
    "to_vehicle_motion_with_report",
    "world_matrix",
]

log = logging.getLogger(__name__)


_VEHICLE = {
    "F": (1.0, 0.0, 0.0),
    "B": (-1.0, 0.0, 0.0),
    "R": (0.0, 1.0, 0.0),
    "L": (0.0, -1.0, 0.0),
    "D": (0.0, 0.0, 1.0),
    "U": (0.0, 0.0, -1.0),
}
_WORLD = {
    "N": (1.0, 0.0, 0.0),
    "S": (-1.0, 0.0, 0.0),
    "E": (0.0, 1.0, 0.0),
    "W": (0.0, -1.0, 0.0),
    "D": (0.0, 0.0, 1.0),
    "U": (0.0, 0.0, -1.0),
}

#: ``specific_force=`` choices of :func:`to_vehicle_motion`.
SPECIFIC_FORCE_MODES = ("measured", "gravity", "gravity+centripetal")


def _letters_matrix(axes: str, table: dict[str, tuple[float, float, float]], what: str):
    a = axes.upper()
    if len(a) != 3 or any(c not in table for c in a):
        raise MotionDataError(
            f"{what} must be three of the letters {''.join(table)} (directions of the x, y, z "
            f"axes), got {axes!r}"
        )
    m = np.array([table[c] for c in a], dtype=np.float64).T
    det = float(np.linalg.det(m))
    if abs(det - 1.0) > 1e-9:
        why = "repeats an axis" if abs(det) < 0.5 else "is left-handed"
        raise MotionDataError(f"{what} {axes!r} {why}; a right-handed triad is needed")
    return m


def axis_matrix(axes: str) -> FloatArray:
    """Rotation ``A`` with ``v_body = A @ v_sensor`` for a named axis map.

    ``axes`` gives the vehicle directions of the sensor's x, y, z axes, one letter each of
    F(orward), B(ack), L(eft), R(ight), U(p), D(own): ``"FRD"`` is aligned with the body,
    ``"FLU"`` is a z-up sensor with x forward (Witmotion, and ROS's body convention),
    ``"RFU"`` a phone lying screen up with its top toward the bow. Raises
    :class:`MotionDataError` for a repeated axis or a left-handed set.
    """
    return _letters_matrix(axes, _VEHICLE, "mounting axes")


def world_matrix(frame: str) -> FloatArray:
    """Rotation ``C`` with ``v_NED = C @ v_world`` for a world frame named by the directions
    of its x, y, z axes, letters of N, S, E, W, U, D (``"NWU"``, ``"ENU"``, ``"NED"``)."""
    return _letters_matrix(frame, _WORLD, "attitude frame")


@dataclass(frozen=True)
class Mounting:
    """How the sensor sits in the vehicle.

    Parameters
    ----------
    axes : str
        Named axis map (see :func:`axis_matrix`), e.g. ``"FLU"`` or ``"FRD"``.
    euler : tuple of float
        A further rotation ``(roll, pitch, yaw)`` [rad], Euler ZYX, of the sensor's nominal
        frame (after the axis map) relative to the body frame: the residual misalignment of a
        sensor mounted a little off the hull's axes (``(0, 0, 0)`` when aligned).

    The sensor-to-body rotation is ``M = R(euler) @ A(axes)``: ``v_body = M @ v_sensor``.
    """

    axes: str = "FRD"
    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        axis_matrix(self.axes)
        e = tuple(float(v) for v in self.euler)
        if len(e) != 3 or not all(math.isfinite(v) for v in e):
            raise MotionDataError(f"mounting euler must be 3 finite angles [rad], got {e}")
        object.__setattr__(self, "euler", e)

    @property
    def matrix(self) -> FloatArray:
        """``M`` with ``v_body = M @ v_sensor``."""
        return euler_to_matrix(np.array(self.euler)) @ axis_matrix(self.axes)


def _mounting_matrix(mounting: Any) -> FloatArray:
    if isinstance(mounting, Mounting):
        return mounting.matrix
    if isinstance(mounting, str):
        return axis_matrix(mounting)
    m = np.asarray(mounting, dtype=np.float64)
    if m.shape == (3,):
        return Mounting("FRD", tuple(m.tolist())).matrix
    if m.shape == (3, 3):
        if not np.allclose(m @ m.T, np.eye(3), atol=1e-6) or np.linalg.det(m) < 0.0:
            raise MotionDataError("a mounting matrix must be a rotation (orthonormal, det +1)")
        return m
    raise MotionDataError(
        "mounting must be an axis map such as 'FLU', a Mounting, Euler angles (roll, pitch, "
        f"yaw) [rad] or a 3x3 rotation, got {mounting!r}"
    )


# --- gaps and resampling ----------------------------------------------------------------------


def _runs(bad: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """Half-open index ranges [i, j) of the True runs of ``bad``."""
    d = np.diff(np.concatenate([[0], bad.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist(), strict=True))


def _fill_gaps(
    t: FloatArray, x: FloatArray, name: str, max_gap_s: float, where: str
) -> tuple[FloatArray, int, int]:
    """Linear interpolation over interior NaN runs no longer than ``max_gap_s``.

    A run's length is the time between the valid samples on either side. Returns the filled
    array, the number of runs and of samples filled. Raises naming the time range otherwise.
    """
    x = np.array(x, dtype=np.float64)
    bad = ~np.all(np.isfinite(x.reshape(x.shape[0], -1)), axis=1)
    runs = _runs(bad)
    filled = 0
    for i, j in runs:
        span = t[j] - t[i - 1]
        if span > max_gap_s:
            raise MotionDataError(
                f"{where}{name} is missing for {span:.3f} s, from t = {t[i - 1]:.3f} s to "
                f"{t[j]:.3f} s (max_gap_s = {max_gap_s:g} s); cut the log with t_start/t_stop "
                "or allow a longer max_gap_s"
            )
        filled += j - i
    if runs:
        ok = ~bad
        cols = x.reshape(x.shape[0], -1)
        for k in range(cols.shape[1]):
            cols[bad, k] = np.interp(t[bad], t[ok], cols[ok, k])
    return x, len(runs), filled


def resample_uniform(
    t: ArrayLike, x: ArrayLike, rate_hz: float, anti_alias: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Resample ``x`` (n, ...) given at times ``t`` (n,) onto ``t[0] + k / rate_hz``.

    Linear interpolation. When ``rate_hz`` is below 0.9 times the source's median rate and
    ``anti_alias`` is set, the signal is first interpolated onto a uniform grid at the source
    rate and low-passed there with a zero-phase 4th-order Butterworth filter
    (``scipy.signal.sosfiltfilt``, so an effective 8th order with no delay) at 0.8 times the
    new Nyquist frequency, so that content above the new Nyquist frequency does not fold back.

    Returns
    -------
    t_new : ndarray, shape (m,)
        Uniform grid [s], from ``t[0]`` to at most ``t[-1]``.
    x_new : ndarray, shape (m, ...)
        The resampled values.

    Notes
    -----
    The linear-interpolation error of a smooth signal is at most ``max|x''| h^2 / 8`` for a
    source step ``h``; the tests check it against that bound.
    """
    tt = np.asarray(t, dtype=np.float64)
    xx = np.asarray(x, dtype=np.float64)
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise MotionDataError(f"rate_hz must be a positive number, got {rate_hz!r}")
    if tt.size < 2:
        raise MotionDataError("resampling needs at least 2 samples")
    m = math.floor((tt[-1] - tt[0]) * rate_hz + 1e-9) + 1
    t_new = tt[0] + np.arange(m) / rate_hz
    flat = xx.reshape(xx.shape[0], -1)
    src_rate = 1.0 / float(np.median(np.diff(tt)))
    if anti_alias and rate_hz < 0.9 * src_rate and tt.size > 27:
        nu = math.floor((tt[-1] - tt[0]) * src_rate + 1e-9) + 1
        tu = tt[0] + np.arange(nu) / src_rate
        xu = np.column_stack([np.interp(tu, tt, flat[:, k]) for k in range(flat.shape[1])])
        sos = signal.butter(4, 0.8 * rate_hz / 2.0, fs=src_rate, output="sos")
        xu = signal.sosfiltfilt(sos, xu, axis=0)
        tt, flat = tu, xu
    out = np.column_stack([np.interp(t_new, tt, flat[:, k]) for k in range(flat.shape[1])])
    return t_new, out.reshape((m, *xx.shape[1:]))


def _unwrap_valid(e: FloatArray) -> FloatArray:
    out = np.array(e, dtype=np.float64)
    for k in range(out.shape[1]):
        ok = np.isfinite(out[:, k])
        if ok.any():
            out[ok, k] = np.unwrap(out[ok, k])
    return out


def _integrate_attitude(t: FloatArray, omega: FloatArray, f: FloatArray | None) -> FloatArray:
    """Euler angles from body rates by Heun's method on the grid; the initial roll and pitch
    from the mean specific force over the first second (yaw starts at 0)."""
    e = np.zeros((t.size, 3))
    if f is not None:
        k = max(1, int(np.searchsorted(t, t[0] + 1.0)))
        fx, fy, fz = f[:k].mean(axis=0)
        e[0] = (math.atan2(-fy, -fz), math.atan2(fx, math.hypot(fy, fz)), 0.0)
    for i in range(t.size - 1):
        h = t[i + 1] - t[i]
        d1 = euler_rates_from_body_rates(e[i], omega[i])
        d2 = euler_rates_from_body_rates(e[i] + h * d1, omega[i + 1])
        e[i + 1] = e[i] + 0.5 * h * (d1 + d2)
    return e


#: What ``mounting=`` takes (see :func:`to_vehicle_motion`).
MountingLike = str | Mounting | Sequence[float] | ArrayLike


def to_vehicle_motion_with_report(
    log_: ImuLog,
    *,
    mounting: MountingLike,
    rate_hz: float | None = None,
    acc_sign: float = 1.0,
    specific_force: str = "measured",
    attitude: str = "measured",
    max_gap_s: float = 0.5,
    t_start: float | None = None,
    t_stop: float | None = None,
    g: float = G,
    anti_alias: bool = True,
) -> tuple[VehicleMotion, dict[str, Any]]:
    """An IMU log as vehicle motion, with a report of what the conversion did.

    The same conversion as :func:`to_vehicle_motion` (see there for the parameters, the
    conventions and the errors), returning the report beside the motion.

    Returns
    -------
    motion : VehicleMotion
        As :func:`to_vehicle_motion` returns it.
    report : dict
        What was done: ``rate_hz``, ``samples_in``, ``samples_out``, ``gaps_filled`` and
        ``samples_filled`` per quantity, ``trimmed_start_s``, ``trimmed_end_s``,
        ``specific_force``, ``attitude``, ``gravity_cosine`` (the mean cosine between measured
        specific force and gravity from the attitude; near 1 when the mounting and
        ``acc_sign`` are right; None unless ``specific_force="measured"``).
    """
    return _convert(
        log_,
        mounting=mounting,
        rate_hz=rate_hz,
        acc_sign=acc_sign,
        specific_force=specific_force,
        attitude=attitude,
        max_gap_s=max_gap_s,
        t_start=t_start,
        t_stop=t_stop,
        g=g,
        anti_alias=anti_alias,
        stacklevel=3,
    )


def _convert(
    log_: ImuLog,
    *,
    mounting: MountingLike,
    rate_hz: float | None,
    acc_sign: float,
    specific_force: str,
    attitude: str,
    max_gap_s: float,
    t_start: float | None,
    t_stop: float | None,
    g: float,
    anti_alias: bool,
    stacklevel: int,
) -> tuple[VehicleMotion, dict[str, Any]]:
    """The conversion of :func:`to_vehicle_motion_with_report`; ``stacklevel`` points its
    warning at the public function's caller."""
    where = f"{log_.source}: " if log_.source else ""
    if specific_force not in SPECIFIC_FORCE_MODES:
        raise MotionDataError(
            f"specific_force must be one of {', '.join(SPECIFIC_FORCE_MODES)}, got "
            f"{specific_force!r}"
        )
    if attitude not in ("measured", "integrate"):
        raise MotionDataError(f"attitude must be 'measured' or 'integrate', got {attitude!r}")
    if acc_sign not in (1.0, -1.0):
        raise MotionDataError(f"acc_sign must be +1 or -1, got {acc_sign!r}")
    if not (math.isfinite(max_gap_s) and max_gap_s >= 0.0):
        raise MotionDataError(f"max_gap_s must be a non-negative number, got {max_gap_s!r}")
    m = _mounting_matrix(mounting)
    c = world_matrix(log_.attitude_frame)

    keep = np.ones(len(log_), dtype=bool)
    if t_start is not None:
        keep &= log_.t >= t_start
    if t_stop is not None:
        keep &= log_.t <= t_stop
    t = log_.t[keep]
    if t.size < 2:
        raise MotionDataError(f"{where}fewer than 2 samples in the chosen time window")

    need_acc = specific_force == "measured" or attitude == "integrate"
    if need_acc and not log_.has_acc:
        raise MotionDataError(
            f"{where}the log has no accelerations (format {log_.format}); specific force "
            "cannot be measured from it: pass specific_force='gravity' (from the attitude) or "
            "'gravity+centripetal' (adds U * r, needs speed) to build it, knowing what they "
            "leave out"
        )
    if not log_.has_gyro:
        raise MotionDataError(f"{where}the log has no angular rates (format {log_.format})")
    if attitude == "measured" and not log_.has_euler:
        raise MotionDataError(
            f"{where}the log has no attitude (format {log_.format}); pass attitude='integrate' "
            "to integrate it from the rates (drifts; short logs only)"
        )
    speed = None
    if specific_force == "gravity+centripetal":
        if log_.speed is None or not np.isfinite(log_.speed).any():
            raise MotionDataError(
                f"{where}specific_force='gravity+centripetal' needs a speed series "
                f"(extra['speed']) and format {log_.format} has none; use 'gravity'"
            )
        speed = log_.speed[keep]

    series: dict[str, FloatArray] = {"gyro": log_.gyro[keep] @ m.T}
    if need_acc:
        series["acc"] = acc_sign * (log_.acc[keep] @ m.T)
    if attitude == "measured":
        r_body = c @ euler_to_matrix(log_.euler[keep]) @ m.T
        series["euler"] = _unwrap_valid(euler_from_matrix(r_body))
    if speed is not None:
        series["speed"] = speed

    ok = np.ones(t.size, dtype=bool)
    for x in series.values():
        ok &= np.all(np.isfinite(x.reshape(t.size, -1)), axis=1)
    if not ok.any():
        raise MotionDataError(f"{where}no sample has all of {', '.join(series)}")
    i0, i1 = int(np.argmax(ok)), int(t.size - np.argmax(ok[::-1]))
    trimmed = (float(t[i0] - t[0]), float(t[-1] - t[i1 - 1]))
    t = t[i0:i1]
    if t.size < 2:
        raise MotionDataError(f"{where}fewer than 2 complete samples")
    steps = np.diff(t)
    if steps.max() > max_gap_s:
        i = int(np.argmax(steps))
        raise MotionDataError(
            f"{where}no samples for {steps[i]:.3f} s, from t = {t[i]:.3f} s to {t[i + 1]:.3f} "
            f"s (max_gap_s = {max_gap_s:g} s); cut the log with t_start/t_stop or allow a "
            "longer max_gap_s"
        )
    report: dict[str, Any] = {"gaps_filled": {}, "samples_filled": {}}
    for name in list(series):
        x, runs, filled = _fill_gaps(t, series[name][i0:i1], name, max_gap_s, where)
        series[name] = x
        report["gaps_filled"][name] = runs
        report["samples_filled"][name] = filled

    rate = float(rate_hz) if rate_hz is not None else 1.0 / float(np.median(steps))
    grid: dict[str, FloatArray] = {}
    tg = t
    for name, x in series.items():
        tg, grid[name] = resample_uniform(t, x, rate, anti_alias=anti_alias)
    if tg.size < 2:
        raise MotionDataError(f"{where}fewer than 2 samples at {rate:g} Hz")
    omega = grid["gyro"]
    if attitude == "integrate":
        euler = _integrate_attitude(tg, omega, grid["acc"])
    else:
        euler = grid["euler"]
    euler = np.column_stack([wrap_angle(euler[:, 0]), euler[:, 1], wrap_angle(euler[:, 2])])

    cosine = None
    if specific_force == "measured":
        f = grid["acc"]
        grav = specific_force_from_attitude(euler, g)
        num = np.sum(f * grav, axis=1)
        den = np.linalg.norm(f, axis=1) * np.linalg.norm(grav, axis=1)
        cosine = float(np.mean(num / np.where(den > 0.0, den, 1.0)))
        if cosine < 0.0:
            warnings.warn(
                f"{where}measured specific force points against gravity from the attitude "
                f"(mean cosine {cosine:.2f}): the mounting or acc_sign is very likely wrong",
                UserWarning,
                stacklevel=stacklevel,
            )
    elif specific_force == "gravity":
        f = specific_force_from_attitude(euler, g)
    else:
        f = _centripetal_force(euler, omega, grid["speed"], g)
    motion = VehicleMotion(tg, f, omega, euler)
    report.update(
        rate_hz=rate,
        samples_in=int(keep.sum()),
        samples_out=len(motion),
        trimmed_start_s=trimmed[0],
        trimmed_end_s=trimmed[1],
        specific_force=specific_force,
        attitude=attitude,
        gravity_cosine=cosine,
    )
    log.info("%sto_vehicle_motion: %s", where, report)
    return motion, report


@overload
def to_vehicle_motion(
    log_: ImuLog,
    *,
    mounting: MountingLike,
    rate_hz: float | None = ...,
    acc_sign: float = ...,
    specific_force: str = ...,
    attitude: str = ...,
    max_gap_s: float = ...,
    t_start: float | None = ...,
    t_stop: float | None = ...,
    g: float = ...,
    anti_alias: bool = ...,
    return_report: Literal[False] = ...,
) -> VehicleMotion: ...


@overload
def to_vehicle_motion(
    log_: ImuLog,
    *,
    mounting: MountingLike,
    rate_hz: float | None = ...,
    acc_sign: float = ...,
    specific_force: str = ...,
    attitude: str = ...,
    max_gap_s: float = ...,
    t_start: float | None = ...,
    t_stop: float | None = ...,
    g: float = ...,
    anti_alias: bool = ...,
    return_report: Literal[True],
) -> tuple[VehicleMotion, dict[str, Any]]: ...


def to_vehicle_motion(
    log_: ImuLog,
    *,
    mounting: MountingLike,
    rate_hz: float | None = None,
    acc_sign: float = 1.0,
    specific_force: str = "measured",
    attitude: str = "measured",
    max_gap_s: float = 0.5,
    t_start: float | None = None,
    t_stop: float | None = None,
    g: float = G,
    anti_alias: bool = True,
    return_report: bool = False,
) -> VehicleMotion | tuple[VehicleMotion, dict[str, Any]]:
    """An IMU log as the motion of the vehicle it was mounted in (body FRD, NED, uniform t).

    Parameters
    ----------
    log_ : ImuLog
        From :func:`seacue.imu.readers.read_imu_log`.
    mounting : str, Mounting, (3,) or (3, 3) array_like
        Required: how the sensor sits in the vehicle, so that ``v_body = M @ v_sensor``. A
        named axis map (``"FLU"``: sensor x forward, y left, z up, the convention of Witmotion
        modules and Xsens MTi casings laid flat with x to the bow; ``"FRD"``: already body
        axes, as the vessel captures, PX4 and seacue CSVs are; ``"RFU"``: a phone lying screen
        up with its top toward the bow, since phone axes are x right, y top, z out of the
        screen), a :class:`Mounting` (axis map plus a small misalignment), Euler angles
        ``(roll, pitch, yaw)`` [rad] of the sensor relative to the body, or a rotation matrix.
        There is no default: a wrong guess here flips signs silently, so the caller states it.
    rate_hz : float, optional
        Rate of the uniform output grid [Hz] (default: the log's median rate). The washout
        and vestibular filters are discretised for a fixed step and need a uniform grid.
    acc_sign : {1.0, -1.0}
        Accelerometer sign convention. ``+1`` (default): the sensor reports specific force,
        reading about +9.81 m/s^2 on an axis that points up at rest (Witmotion, Xsens, PX4,
        Android and phyphox). Rotated into FRD, where up is -z, a level sensor at rest then
        gives ``f = (0, 0, -9.80665)``, seacue's convention, with no extra sign flip. ``-1``:
        the sensor reports the gravity-direction "acceleration" (-1 g on an up axis at rest,
        as iOS Core Motion does), which is negated.
    specific_force : {"measured", "gravity", "gravity+centripetal"}
        ``"measured"`` (default) uses the accelerometer and raises for a log without one.
        For logs without accelerations (the vessel captures) it must be asked for explicitly:
        ``"gravity"`` builds ``f = R^T (0 - g_world)`` from the attitude alone (the felt tilt,
        no kinematic acceleration); ``"gravity+centripetal"`` adds the centripetal
        acceleration of a turn, ``a_world = Rz(yaw) (0, U dpsi/dt, 0)``, with ``U`` the log's
        speed (``extra["speed"]``, over ground for the vessel captures) and ``dpsi/dt`` the
        turn rate from the body rates and attitude: ``f = R^T (a_world - g_world)``. It leaves
        out surge acceleration, sway and heave motion and the lever arm to the bridge, so it
        is a lower bound of what a person on board feels.
    attitude : {"measured", "integrate"}
        ``"measured"`` (default) uses the log's attitude and raises for a log without one.
        ``"integrate"`` integrates the Euler rates ``T(euler) omega`` (Heun's method) from
        a roll and pitch estimated from the mean specific force of the first second and a yaw
        of 0; gyro bias makes it drift, so it suits short logs only (phyphox).
    max_gap_s : float
        Longest gap [s] filled by linear interpolation (the time between the valid samples on
        either side of a run of missing values, and the longest step between timestamps).
        Samples missing at either end are trimmed, not filled; the report counts both.
    t_start, t_stop : float, optional
        Keep only ``t_start <= t <= t_stop`` [s] of the log.
    g : float
        Gravitational acceleration [m/s^2].
    anti_alias : bool
        Low-pass before downsampling (see :func:`resample_uniform`).
    return_report : bool
        Deprecated (a :class:`DeprecationWarning`): ``True`` returns ``(motion, report)`` as
        :func:`to_vehicle_motion_with_report` does; call that function instead.

    Returns
    -------
    VehicleMotion
        Body FRD, attitude relative to NED, on a uniform time grid. The report of the
        conversion (rate, samples in and out, gaps filled, trimming, ``gravity_cosine``) comes
        from :func:`to_vehicle_motion_with_report`.

    Raises
    ------
    MotionDataError
        For a missing quantity that was not asked to be synthesised, a gap longer than
        ``max_gap_s`` (naming the quantity and the time range), a bad mounting or option, or
        too few samples.

    Warns
    -----
    UserWarning
        When the measured specific force points against gravity from the attitude on average
        (``gravity_cosine`` < 0): the mounting or ``acc_sign`` is very likely wrong.

    Notes
    -----
    With ``M`` the sensor-to-body rotation, ``C`` the log's attitude frame to NED and
    ``R_s`` the sensor attitude: ``f = acc_sign M acc``, ``omega = M gyro`` and the body
    attitude ``R = C R_s M^T``. For a z-up sensor with x forward ("FLU") whose attitude is
    relative to a z-up world with x toward its yaw zero ("NWU"), this keeps roll and negates
    pitch and yaw, the usual FLU-to-FRD conversion.

    References
    ----------
    T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Wiley
    2021, ch. 2 (Euler ZYX, the Euler-rate matrix T, NED and body frames; an accelerometer
    measures specific force ``f = R^T (a - g)``).
    T. Foote, M. Purvis, *REP 103: Standard Units of Measure and Coordinate Conventions*, ROS
    (body axes x forward, y left, z up, and the FLU-to-FRD relation).
    """
    if return_report:
        warnings.warn(
            "to_vehicle_motion(..., return_report=True) is deprecated; call "
            "to_vehicle_motion_with_report(...), which returns (motion, report)",
            DeprecationWarning,
            stacklevel=2,
        )
    motion, report = _convert(
        log_,
        mounting=mounting,
        rate_hz=rate_hz,
        acc_sign=acc_sign,
        specific_force=specific_force,
        attitude=attitude,
        max_gap_s=max_gap_s,
        t_start=t_start,
        t_stop=t_stop,
        g=g,
        anti_alias=anti_alias,
        stacklevel=3,
    )
    return (motion, report) if return_report else motion


def specific_force_from_attitude(euler: ArrayLike, g: float = G) -> FloatArray:
    """Specific force of a body at rest with attitude ``euler`` (n, 3) [rad]: ``R^T (0, 0,
    -g)``, i.e. ``(g sin(pitch), -g cos(pitch) sin(roll), -g cos(pitch) cos(roll))``."""
    e = np.asarray(euler, dtype=np.float64)
    return _specific_force(np.zeros_like(e), e, g)


def _centripetal_force(euler: FloatArray, omega: FloatArray, speed: FloatArray, g: float):
    """``R^T (Rz(yaw) (0, U dpsi/dt, 0) - g_world)``: gravity plus the centripetal term."""
    psi_dot = euler_rates_from_body_rates(euler, omega)[:, 2]
    a_h = np.zeros_like(euler)
    a_h[:, 1] = speed * psi_dot
    a_world = np.einsum("nij,nj->ni", rot_z(euler[:, 2]), a_h)
    return _specific_force(a_world, euler, g)
