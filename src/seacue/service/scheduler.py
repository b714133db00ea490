"""A fixed-rate tick scheduler on the monotonic clock (hybrid sleep and spin).

Tick ``k`` is due at ``t0 + k * period``. :meth:`FixedRateScheduler.wait` sleeps until shortly
before the due time and spins the rest (``time.sleep`` alone overshoots by tens to hundreds of
microseconds), then returns. :meth:`FixedRateScheduler.done` closes the tick: its compute time is
recorded and, if the work ended after the next tick was due, a deadline miss is counted and the
missed slots are skipped so that the loop keeps its phase instead of bursting to catch up.

Timing is kept in two preallocated rings of ``window`` ticks (no allocation per tick, memory
bounded however long the run): the percentiles of :meth:`FixedRateScheduler.stats` describe the
newest ``window`` ticks (all of them in a run shorter than that), while the tick count, the
deadline misses, the skipped slots and the maxima are exact over the whole run.

:func:`apply_realtime` pins the process to a CPU and gives it a real-time priority where the
configuration asks for it.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import SeacueError

__all__ = ["WINDOW", "FixedRateScheduler", "SchedulerStats", "TimingStats", "apply_realtime"]

log = logging.getLogger(__name__)

#: Ticks whose wake-up latency and compute time are kept (2**20: 35 min at 500 Hz, 17 min at
#: 1000 Hz; 16 MB for both rings).
WINDOW = 1 << 20


@dataclass(frozen=True)
class SchedulerStats:
    """Timing of a run. Times in microseconds, except ``start_s``.

    ``jitter_*``: wake-up latency, actual wake minus due time; ``period_jitter_*``: the
    absolute difference between each actual period and the nominal one (the difference of
    consecutive wake-up latencies; skipped slots after a miss are not periods of their own);
    ``compute_*``: from wake-up to the end of the tick's work. The percentiles cover the
    newest ``window_ticks`` ticks, the counts and the maxima the whole run.
    """

    ticks: int
    deadline_misses: int
    skipped_slots: int
    jitter_p50_us: float
    jitter_p99_us: float
    jitter_max_us: float
    period_jitter_p99_us: float
    period_jitter_max_us: float
    compute_p50_us: float
    compute_p99_us: float
    compute_max_us: float
    #: tick 0's due time on the monotonic clock [s]
    start_s: float = 0.0
    #: ticks the percentiles are taken over (``min(ticks, window)``)
    window_ticks: int = 0

    def as_dict(self) -> dict[str, float | int]:
        """The timing figures as a plain dict (for JSON): every field but ``start_s`` and
        ``window_ticks`` (the ``timing`` of the service summary)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name not in _EXTRA}


_EXTRA = frozenset({"start_s", "window_ticks"})

#: The former name of :class:`SchedulerStats`.
TimingStats = SchedulerStats


class FixedRateScheduler:
    """Fixed-rate ticks.

    Parameters
    ----------
    rate_hz : float
        Tick rate [Hz].
    window : int
        Ticks whose timing is kept for the percentiles (a ring: later ticks overwrite the
        oldest; counts and maxima cover every tick).
    spin_s : float
        Time before each due time spent spinning instead of sleeping [s].
    clock, sleep : callable, optional
        The monotonic clock [s] and the sleep function (tests drive a fake clock).
    """

    def __init__(
        self,
        rate_hz: float,
        window: int = WINDOW,
        spin_s: float = 0.0008,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if not (math.isfinite(rate_hz) and 0.1 <= rate_hz <= 5000.0):
            raise SeacueError(f"rate_hz must be in [0.1, 5000] Hz, got {rate_hz}")
        self.rate_hz = float(rate_hz)
        self.period = 1.0 / self.rate_hz
        self.spin_s = float(spin_s)
        self._clock = clock
        self._sleep = sleep
        self._jitter = np.zeros(max(1, int(window)))
        self._compute = np.zeros(max(1, int(window)))
        self.ticks = 0
        self.deadline_misses = 0
        self.skipped_slots = 0
        self._slot = 0
        self._t0 = 0.0
        self._tick_start = 0.0
        self._late = 0.0  # the current tick's wake-up latency [s]
        self._jitter_max = 0.0
        self._period_max = 0.0
        self._compute_max = 0.0

    @property
    def window(self) -> int:
        """Ticks whose timing is kept."""
        return int(self._jitter.size)

    @property
    def t0(self) -> float:
        """Tick 0's due time on the monotonic clock [s] (set by :meth:`start`)."""
        return self._t0

    def start(self, t0: float | None = None) -> float:
        """Begin; tick 0 is due at ``t0`` (default: now). Returns ``t0``."""
        self._t0 = self._clock() if t0 is None else t0
        self._slot = 0
        self.ticks = 0
        return self._t0

    def due(self) -> float:
        """Due time of the next tick on the monotonic clock [s]."""
        return self._t0 + self._slot * self.period

    def wait(self) -> float:
        """Block until the next tick is due; returns the tick's scheduled time since start [s]."""
        clock = self._clock
        due = self.due()
        remaining = due - clock()
        if remaining > self.spin_s:
            self._sleep(remaining - self.spin_s)
        while clock() < due:
            pass
        now = clock()
        self._tick_start = now
        late = now - due
        k = self.ticks
        self._jitter[k % self._jitter.size] = late
        if late > self._jitter_max:
            self._jitter_max = late
        if k > 0:
            step = abs(late - self._late)
            if step > self._period_max:
                self._period_max = step
        self._late = late
        return due - self._t0

    def done(self) -> None:
        """Close the tick started by :meth:`wait`."""
        now = self._clock()
        took = now - self._tick_start
        self._compute[self.ticks % self._compute.size] = took
        if took > self._compute_max:
            self._compute_max = took
        self.ticks += 1
        self._slot += 1
        next_due = self.due()
        if now > next_due:
            self.deadline_misses += 1
            skip = int((now - next_due) / self.period)
            self.skipped_slots += skip
            self._slot += skip

    def _ordered(self, ring: FloatArray, n: int) -> FloatArray:
        """The newest ``n`` closed ticks' values of ``ring``, oldest first (a copy)."""
        n = min(n, self.ticks, ring.size)
        if n <= 0:
            return np.zeros(0)
        end = self.ticks % ring.size
        if n <= end:
            return ring[end - n : end].copy()
        return np.concatenate([ring[ring.size - (n - end) :], ring[:end]])

    def recent_jitter_s(self, n: int) -> FloatArray:
        """Wake-up latencies of the newest ``n`` closed ticks [s], oldest first (fewer if
        fewer are kept)."""
        return self._ordered(self._jitter, n)

    def wake_latencies_s(self) -> FloatArray:
        """Every kept wake-up latency [s], oldest first (the whole run if it was shorter than
        the window)."""
        return self._ordered(self._jitter, self._jitter.size)

    def compute_times_s(self) -> FloatArray:
        """Every kept compute time [s], oldest first."""
        return self._ordered(self._compute, self._compute.size)

    @property
    def last_compute_s(self) -> float:
        """The compute time of the newest closed tick [s] (NaN before the first)."""
        if self.ticks == 0:
            return math.nan
        return float(self._compute[(self.ticks - 1) % self._compute.size])

    def stats(self) -> SchedulerStats:
        """Timing so far."""
        n = min(self.ticks, self._jitter.size)
        if n == 0:
            z = 0.0
            return SchedulerStats(0, 0, 0, z, z, z, z, z, z, z, z, start_s=self._t0)
        j = self.wake_latencies_s() * 1e6
        c = self.compute_times_s() * 1e6
        # Period jitter: each actual period minus the nominal one (due times are exact).
        pj = np.abs(np.diff(j)) if n > 1 else np.zeros(1)
        if self.ticks <= self._jitter.size:  # everything kept: the maxima from the arrays
            j_max, pj_max, c_max = float(j.max()), float(pj.max()), float(c.max())
        else:  # the ring has wrapped: the maxima kept over the whole run
            j_max = self._jitter_max * 1e6
            pj_max = self._period_max * 1e6
            c_max = self._compute_max * 1e6
        return SchedulerStats(
            ticks=self.ticks,
            deadline_misses=self.deadline_misses,
            skipped_slots=self.skipped_slots,
            jitter_p50_us=float(np.percentile(j, 50)),
            jitter_p99_us=float(np.percentile(j, 99)),
            jitter_max_us=j_max,
            period_jitter_p99_us=float(np.percentile(pj, 99)),
            period_jitter_max_us=pj_max,
            compute_p50_us=float(np.percentile(c, 50)),
            compute_p99_us=float(np.percentile(c, 99)),
            compute_max_us=c_max,
            start_s=self._t0,
            window_ticks=n,
        )


def apply_realtime(cpu: int, realtime_priority: int) -> dict[str, int | None]:
    """Pin the process to ``cpu`` (if >= 0) and give it SCHED_FIFO ``realtime_priority`` (if
    > 0); returns what took effect, ``{"cpu": int | None, "realtime_priority": int}``. What
    cannot be applied is logged as a warning and the run goes on with normal scheduling."""
    got: dict[str, int | None] = {"cpu": None, "realtime_priority": 0}
    if cpu >= 0:
        try:
            os.sched_setaffinity(0, {cpu})
            got["cpu"] = cpu
        except (AttributeError, OSError) as exc:
            log.warning("service.cpu = %d not applied: %s", cpu, exc)
    if realtime_priority > 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(realtime_priority))
            got["realtime_priority"] = realtime_priority
        except (AttributeError, OSError) as exc:
            log.warning(
                "service.realtime_priority = %d not applied (%s): running with normal scheduling",
                realtime_priority,
                exc,
            )
    return got
