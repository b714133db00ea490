"""Perceived-motion error between a vehicle and the platform that cues it.

Both motions go through the same otolith and canal models; the perceived signals (in stimulus
units, relative to rest so the models start in their steady state) are compared per axis:

- ``rmse``: root-mean-square of the perceived difference [m/s^2 or rad/s];
- ``correlation``: Pearson correlation of the perceived signals [-] (``None`` if either is
  constant);
- ``lag_s``: the lag [s] at which the overlapping parts of the two signals correlate best
  (normalised cross-correlation), positive when the platform's cue comes later, searched
  within ``max_lag_s``;
- ``false_cue_share``: the share of samples where the platform's perceived signal is above the
  perception threshold and of the opposite sign to the vehicle's (a wrong cue is felt);
- ``spurious_share``: the share where the platform's is above threshold while the vehicle's is
  below it (a cue is felt that the vehicle does not give).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.signal

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import G
from seacue.motion import PlatformPose, VehicleMotion
from seacue.vestibular.models import CanalModel, OtolithModel
from seacue.vestibular.thresholds import REID_NAHON_1985, Thresholds, dead_band

__all__ = ["ChannelError", "PerceptionReport", "perceived_error", "perceived_signals"]

_F0 = np.array([0.0, 0.0, -G])


@dataclass(frozen=True)
class ChannelError:
    """Per-axis metrics of one sensed quantity (three axes each)."""

    rmse: list[float]
    correlation: list[float | None]
    lag_s: list[float]
    false_cue_share: list[float]
    spurious_share: list[float]

    def as_dict(self) -> dict[str, list[Any]]:
        """Plain lists (for JSON)."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class PerceptionReport:
    """Metrics for specific force (x, y, z) and angular velocity (roll, pitch, yaw)."""

    specific_force: ChannelError
    angular_velocity: ChannelError
    samples: int
    extra: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """Nested plain dict (for JSON)."""
        return {
            "specific_force": self.specific_force.as_dict(),
            "angular_velocity": self.angular_velocity.as_dict(),
            "samples": self.samples,
            **self.extra,
        }


def perceived_signals(
    motion: VehicleMotion,
    otolith: OtolithModel | None = None,
    canal: CanalModel | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Perceived specific-force deviation from rest [m/s^2] and angular velocity [rad/s].

    Both (n, 3), in stimulus units (otolith output divided by its gain).
    """
    oto = OtolithModel() if otolith is None else otolith
    can = CanalModel() if canal is None else canal
    return oto.perceived(motion.t, motion.f_body - _F0), can.perceived(motion.t, motion.omega_body)


def _corr(a: FloatArray, b: FloatArray) -> float | None:
    sa, sb = float(np.std(a)), float(np.std(b))
    if sa < 1e-15 or sb < 1e-15:
        return None
    return float(np.mean((a - a.mean()) * (b - b.mean())) / (sa * sb))


def _lag(vehicle: FloatArray, platform: FloatArray, dt: float, max_lag: int) -> float:
    """Lag [s] maximising the Pearson correlation of the overlapping parts (platform later:
    positive). Sums over each overlap come from cumulative sums, the cross terms from one FFT
    correlation, so the cost is O(n log n)."""
    v = vehicle - vehicle.mean()
    p = platform - platform.mean()
    n = v.size
    if np.std(v) < 1e-15 or np.std(p) < 1e-15:
        return 0.0
    max_lag = min(max_lag, n - 2)
    c = scipy.signal.correlate(p, v, mode="full", method="fft")
    lags = scipy.signal.correlation_lags(n, n, mode="full")
    keep = np.abs(lags) <= max_lag
    k, c = lags[keep], c[keep]
    cp = np.concatenate([[0.0], np.cumsum(p)])
    cpp = np.concatenate([[0.0], np.cumsum(p * p)])
    cv = np.concatenate([[0.0], np.cumsum(v)])
    cvv = np.concatenate([[0.0], np.cumsum(v * v)])
    m = n - np.abs(k)
    # k >= 0 pairs p[k:] with v[:n-k]; k < 0 pairs p[:n+k] with v[-k:].
    p0 = np.where(k >= 0, k, 0)
    v0 = np.where(k >= 0, 0, -k)
    sp, spp = cp[p0 + m] - cp[p0], cpp[p0 + m] - cpp[p0]
    sv, svv = cv[v0 + m] - cv[v0], cvv[v0 + m] - cvv[v0]
    den = np.sqrt(np.maximum((spp - sp * sp / m) * (svv - sv * sv / m), 1e-300))
    rho = (c - sp * sv / m) / den
    return float(k[np.argmax(rho)] * dt)


def _channel(v: FloatArray, p: FloatArray, th: FloatArray, dt: float, max_lag: int) -> ChannelError:
    above = np.abs(p) > th
    return ChannelError(
        rmse=[float(x) for x in np.sqrt(np.mean((p - v) ** 2, axis=0))],
        correlation=[_corr(v[:, j], p[:, j]) for j in range(3)],
        lag_s=[_lag(v[:, j], p[:, j], dt, max_lag) for j in range(3)],
        false_cue_share=[float(x) for x in np.mean(above & (p * v < 0.0), axis=0)],
        spurious_share=[float(x) for x in np.mean(above & (np.abs(v) <= th), axis=0)],
    )


def perceived_error(
    vehicle: VehicleMotion,
    platform: VehicleMotion | PlatformPose,
    thresholds: Thresholds = REID_NAHON_1985,
    otolith: OtolithModel | None = None,
    canal: CanalModel | None = None,
    use_dead_band: bool = False,
    max_lag_s: float = 5.0,
    skip_s: float = 0.0,
    head: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> PerceptionReport:
    """Compare what a person perceives in the vehicle and on the platform.

    Parameters
    ----------
    vehicle : VehicleMotion
        The vehicle's motion at the reference point (uniformly sampled).
    platform : VehicleMotion or PlatformPose
        The motion felt on the platform, or the platform poses (then converted with
        :meth:`PlatformPose.felt_motion` at ``head``). Must share the vehicle's time grid.
    thresholds : Thresholds
        Used for the false-cue shares and the optional dead band.
    use_dead_band : bool
        Apply the thresholds as a dead band to both perceived signals before the metrics.
    max_lag_s : float
        Largest lag searched [s].
    skip_s : float
        Leave the first ``skip_s`` seconds out of the metrics (the models still run on them).

    Returns
    -------
    PerceptionReport
    """
    felt = platform.felt_motion(head) if isinstance(platform, PlatformPose) else platform
    if felt.t.shape != vehicle.t.shape or np.max(np.abs(felt.t - vehicle.t)) > 1e-9:
        raise MotionDataError("vehicle and platform motion must share the same time grid")
    fv, wv = perceived_signals(vehicle, otolith, canal)
    fp, wp = perceived_signals(felt, otolith, canal)
    th_f = np.array(thresholds.specific_force)
    th_w = thresholds.angular_velocity
    if use_dead_band:
        fv, fp, wv, wp = (
            dead_band(fv, th_f),
            dead_band(fp, th_f),
            dead_band(wv, th_w),
            dead_band(wp, th_w),
        )
    dt = vehicle.dt
    keep = vehicle.t >= vehicle.t[0] + skip_s
    max_lag = round(max_lag_s / dt)
    return PerceptionReport(
        specific_force=_channel(fv[keep], fp[keep], th_f, dt, max_lag),
        angular_velocity=_channel(wv[keep], wp[keep], th_w, dt, max_lag),
        samples=int(np.count_nonzero(keep)),
    )
