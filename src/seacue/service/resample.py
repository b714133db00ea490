"""Resampling of vehicle-motion input onto the service tick, by the senders' time stamps.

An external simulator sends at its own rate (typically 10-120 Hz) and its datagrams arrive
with a varying delay; read once per tick, held samples reach the washout as steps (and with
jitter as ticks with zero or two new samples). :class:`Resampler` instead keeps the recent
samples on the sender's time axis and returns, each tick, the motion at one fixed time behind:

Clock mapping
    Each sample's offset ``arrival - t_sender`` is the clock difference plus that sample's
    path delay. The smallest offset over a sliding window (:data:`OFFSET_WINDOW_S`) is the
    clock difference plus the path's *least* delay: a fixed transport latency, free of
    jitter (the method of NTP's clock filter, RFC 5905 section 10, and of the minimum-delay
    estimators for one-way clock offset). The offset used follows that minimum at no more
    than :data:`OFFSET_SLEW` seconds per second, so a change of the estimate (convergence, a
    drifting clock) changes the playback speed by a fraction of a percent, never steps it;
    an offset that suddenly differs by more than ``stale_s`` (a sender that paused or
    reset its clock) re-seeds it.

Interpolation (``"interpolate"``)
    The output at receiver time ``now`` is the interpolation at sender time
    ``now - delay - offset``: a cubic Hermite segment between the two samples around it, with
    each sample's slope the backward difference to the sample before it. The curve passes
    through every sample, is exact on a ramp and, unlike straight lines between the samples,
    has a continuous slope: piecewise-linear playback of a 10 Hz sender changes the velocity
    at every sample, a 0.15 m/s^2 spike in the commanded actuator acceleration every 100 ms
    for a 5 deg / 10 s roll, against 0.02 m/s^2 for the motion itself. Backward slopes need
    no sample beyond the next one, so the delay stays one input period. ``delay`` is
    ``resample_delay_s`` or, when that is 0, one input period measured as the median of the
    recent time-stamp differences (robust to lost and reordered samples). A sample arriving
    later than the least delay plus ``delay`` leaves the target past the newest sample: the
    output is then extrapolated from the last two samples (along the newest sample's slope,
    so without a kink), by at most ``extrapolate_max_s``, and held beyond that.

Extrapolation (``"extrapolate"``)
    No delay: linear extrapolation from the last two samples up to ``extrapolate_max_s`` past
    the newest, then held. Less latency, but an overshoot at every turn of the motion.

Hold (``"hold"``)
    The newest sample as it is (the behaviour before resampling existed).

Samples without a time stamp are placed at their arrival time (offset 0). Yaw is unwrapped
across +-pi while interpolating and wrapped back to [-pi, pi) on output.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from seacue.arrays import FloatArray

__all__ = ["OFFSET_SLEW", "OFFSET_WINDOW_S", "RESAMPLE_MODES", "Resampler"]

RESAMPLE_MODES = ("interpolate", "extrapolate", "hold")
#: Span of the sliding window of the clock-offset minimum [s].
OFFSET_WINDOW_S = 4.0
#: Fastest change of the offset estimate [s/s].
OFFSET_SLEW = 0.005
_KEEP = 64  # samples kept (more than a period's worth at any rate the delay allows)
_PERIODS = 33  # time-stamp differences in the period median


class Resampler:
    """Samples on the sender's clock in, one sample per tick out.

    Parameters
    ----------
    mode : str
        ``"interpolate"``, ``"extrapolate"`` or ``"hold"``.
    delay_s : float
        Interpolation delay [s]; 0 = one measured input period.
    extrapolate_max_s : float
        Longest extrapolation past the newest sample [s].
    stale_s : float
        An offset this far from the estimate [s] re-seeds the clock mapping.
    """

    def __init__(
        self,
        mode: str = "interpolate",
        delay_s: float = 0.0,
        extrapolate_max_s: float = 0.1,
        stale_s: float = 0.25,
    ) -> None:
        if mode not in RESAMPLE_MODES:
            raise ValueError(f"resample mode must be one of {RESAMPLE_MODES}, got {mode!r}")
        self.mode = mode
        self.delay_s = float(delay_s)
        self.extrapolate_max_s = float(extrapolate_max_s)
        self.stale_s = float(stale_s)
        self.reset()

    def reset(self) -> None:
        """Forget every sample and the clock mapping."""
        self._t: deque[float] = deque(maxlen=_KEEP)  # sender time [s]
        self._v: deque[FloatArray] = deque(maxlen=_KEEP)  # f, omega, euler (yaw unwrapped)
        self._dts: deque[float] = deque(maxlen=_PERIODS)
        self._mins: deque[tuple[float, float]] = deque()  # (arrival, offset), increasing offsets
        self.offset: float | None = None  # receiver - sender clock [s] used
        self._target = 0.0  # the window minimum the offset moves toward [s]
        self._offset_at = 0.0
        self._stamped = True

    @property
    def period_s(self) -> float:
        """The measured input period [s] (median of recent time-stamp steps; 0 before two)."""
        if not self._dts:
            return 0.0
        return float(np.median(np.fromiter(self._dts, float)))

    @property
    def delay(self) -> float:
        """The interpolation delay in use [s]."""
        if self.mode != "interpolate":
            return 0.0
        return self.delay_s if self.delay_s > 0.0 else self.period_s

    def _track_offset(self, arrival: float, off: float) -> None:
        q = self._mins
        if self.offset is None or abs(off - self._target) > self.stale_s:
            # First sample, or the sender's clock jumped (paused, restarted): start again.
            self.offset = self._target = off
            self._offset_at = arrival
            q.clear()
            q.append((arrival, off))
            return
        while q and q[-1][1] >= off:
            q.pop()
        q.append((arrival, off))
        while q[0][0] < arrival - OFFSET_WINDOW_S:
            q.popleft()
        self._target = q[0][1]

    def _slew(self, now: float) -> float:
        """The offset in use at ``now``, moved toward the window minimum (once per tick, so
        the playback speed changes smoothly and never steps)."""
        assert self.offset is not None
        step = OFFSET_SLEW * max(now - self._offset_at, 0.0)
        self.offset += min(max(self._target - self.offset, -step), step)
        self._offset_at = max(now, self._offset_at)
        return self.offset

    def push(
        self, t_sender: float | None, arrival: float, f: FloatArray, w: FloatArray, e: FloatArray
    ) -> None:
        """Add one accepted sample: its time stamp [s] (None: none) and arrival [s]."""
        stamped = t_sender is not None
        if stamped != self._stamped and self._t:
            self.reset()  # the sender changed how it stamps: start the mapping again
        self._stamped = stamped
        t = float(t_sender) if t_sender is not None else float(arrival)
        self._track_offset(arrival, arrival - t if stamped else 0.0)
        v = np.concatenate([f, w, e]).astype(np.float64)
        if self._t:
            yaw0 = self._v[-1][8]
            v[8] = yaw0 + math.remainder(v[8] - yaw0, 2.0 * math.pi)
            if t <= self._t[-1]:  # the same time stamp (a newer seq): replace
                if t == self._t[-1]:
                    self._v[-1] = v
                return
            self._dts.append(t - self._t[-1])
        self._t.append(t)
        self._v.append(v)

    def _at(self, ts: float) -> FloatArray:
        """The interpolation (or bounded linear extrapolation) at sender time ``ts``."""
        t, v = self._t, self._v
        n = len(t)
        if n == 1 or ts <= t[0]:
            return v[0] if ts <= t[0] else v[-1]
        if ts >= t[-1]:
            ahead = min(ts - t[-1], self.extrapolate_max_s)
            if ahead <= 0.0:
                return v[-1]
            span = t[-1] - t[-2]
            return v[-1] + (v[-1] - v[-2]) * (ahead / span)
        # Search from the newest end: the target is almost always among the last samples.
        i = n - 2
        while t[i] > ts:
            i -= 1
        t0, t1 = t[i], t[i + 1]
        h = t1 - t0
        m1 = (v[i + 1] - v[i]) / h
        m0 = m1 if i == 0 else (v[i] - v[i - 1]) / (t0 - t[i - 1])
        s = (ts - t0) / h
        s2, s3 = s * s, s * s * s
        return (
            (2.0 * s3 - 3.0 * s2 + 1.0) * v[i]
            + (s3 - 2.0 * s2 + s) * h * m0
            + (-2.0 * s3 + 3.0 * s2) * v[i + 1]
            + (s3 - s2) * h * m1
        )

    def sample(self, now: float) -> tuple[FloatArray, FloatArray, FloatArray] | None:
        """The motion for receiver time ``now`` [s] (None before the first sample)."""
        if not self._t:
            return None
        if self.mode == "hold":
            out = self._v[-1].copy()
        else:
            off = self._slew(now) if self._stamped and self.offset is not None else 0.0
            out = self._at(now - self.delay - off).copy()
        out[8] = math.remainder(out[8], 2.0 * math.pi)
        if out[8] >= math.pi:
            out[8] -= 2.0 * math.pi
        return out[0:3], out[3:6], out[6:9]
