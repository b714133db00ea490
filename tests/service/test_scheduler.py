"""Scheduler logic: wake-up latency and compute time are measured from the due time and the
wake-up, deadline misses are counted and missed slots skipped, the timing rings stay bounded
and their statistics equal the unbounded ones on a run that fits."""

import time

import numpy as np
import pytest

from seacue.errors import SeacueError
from seacue.service.scheduler import WINDOW, FixedRateScheduler, SchedulerStats

#: The keys of the service summary's ``timing`` (docs and benchmark JSON read them).
TIMING_KEYS = [
    "ticks",
    "deadline_misses",
    "skipped_slots",
    "jitter_p50_us",
    "jitter_p99_us",
    "jitter_max_us",
    "period_jitter_p99_us",
    "period_jitter_max_us",
    "compute_p50_us",
    "compute_p99_us",
    "compute_max_us",
]


class FakeClock:
    """A monotonic clock that moves by ``read_s`` each time it is read, by the time asked
    plus ``overshoot_s`` when slept on (as ``time.sleep`` overshoots), and by :meth:`work`."""

    def __init__(self, read_s=1e-6, overshoot_s=1e-3):
        self.t = 100.0
        self.read_s = read_s
        self.overshoot_s = overshoot_s

    def __call__(self):
        self.t += self.read_s
        return self.t

    def sleep(self, d):
        self.t += d + self.overshoot_s

    def work(self, d):
        self.t += d


def _fake_run(works, rate_hz=100.0, window=WINDOW):
    clock = FakeClock()
    s = FixedRateScheduler(rate_hz, window=window, clock=clock, sleep=clock.sleep)
    s.start()
    for w in works:
        s.wait()
        clock.work(w)
        s.done()
    return s


def test_counts_ticks_and_keeps_rate():
    s = FixedRateScheduler(200.0, window=100)
    t0 = s.start()
    for _ in range(40):
        s.wait()
        s.done()
    elapsed = time.monotonic() - t0
    st = s.stats()
    assert st.ticks == 40 and st.window_ticks == 40 and st.start_s == t0 == s.t0
    # 40 ticks at 200 Hz: the last is due at 39 * 5 ms; generous bound for a loaded CI machine.
    assert 0.190 <= elapsed < 0.5
    late = s.wake_latencies_s()
    assert late.shape == (40,) and np.all(late >= 0.0)  # wait() never returns before the due
    assert st.jitter_max_us == pytest.approx(late.max() * 1e6, rel=1e-12)


def test_latency_is_measured_from_the_due_time_and_compute_from_the_wake_up():
    # The fake sleep overshoots by 1 ms, more than the 0.8 ms spin: each tick after the first
    # wakes 0.2 ms late plus the two clock reads after the sleep (2 us). The first tick is
    # due at start and wakes after three reads (3 us). Each tick's work is 2 ms; its compute
    # time is the work plus the one read in done() (1 us). Exact up to float round-off at
    # t = 100 s (1e-14 s): 1e-6 us.
    s = _fake_run([0.002] * 20)
    st = s.stats()
    late = s.wake_latencies_s() * 1e6
    assert late[0] == pytest.approx(3.0, abs=1e-6)
    np.testing.assert_allclose(late[1:], 202.0, atol=1e-6)
    np.testing.assert_allclose(s.compute_times_s() * 1e6, 2001.0, atol=1e-6)
    assert st.jitter_p50_us == pytest.approx(202.0, abs=1e-6)
    assert st.jitter_max_us == pytest.approx(202.0, abs=1e-6)
    assert st.period_jitter_max_us == pytest.approx(199.0, abs=1e-6)  # tick 0 -> tick 1
    assert st.compute_max_us == pytest.approx(2001.0, abs=1e-6)
    assert st.deadline_misses == 0 and st.skipped_slots == 0
    assert s.last_compute_s == pytest.approx(0.002001, abs=1e-12)


def test_overrun_counts_a_miss_and_skips_slots():
    # Tick 0 wakes at t0 + 3 us and works 35 ms (3.5 periods): done() at t0 + 35.004 ms is
    # past the due time of tick 1 (t0 + 10 ms) by 25.004 ms, two whole periods: one miss,
    # slots 1 and 2 skipped, the next tick due at t0 + 30 ms.
    clock = FakeClock()
    s = FixedRateScheduler(100.0, window=10, clock=clock, sleep=clock.sleep)
    t0 = s.start()
    s.wait()
    clock.work(0.035)
    s.done()
    assert (s.deadline_misses, s.skipped_slots, s.ticks) == (1, 2, 1)
    assert s.due() == pytest.approx(t0 + 0.030, abs=1e-12)
    assert s.wait() == pytest.approx(0.030, abs=1e-12)  # the scheduled time since start
    s.done()
    assert s.deadline_misses == 1  # the late tick itself finished in time


def test_overrun_on_the_real_clock():
    s = FixedRateScheduler(100.0, window=10)
    s.start()
    s.wait()
    time.sleep(0.035)  # 3.5 periods of work
    s.done()
    assert s.deadline_misses == 1
    assert s.skipped_slots >= 2
    due_next = s.due()
    assert due_next >= time.monotonic() - 0.01  # the next slot is not in the past


def test_a_bounded_window_keeps_the_newest_ticks_and_exact_counts_and_maxima():
    rng = np.random.default_rng(7)
    works = rng.uniform(0.0005, 0.004, 50).tolist()
    works[5] = 0.025  # one overrun early on, before the window
    full = _fake_run(works)
    ring = _fake_run(works, window=16)
    assert ring.window == 16 and full.window == WINDOW
    a, b = full.stats(), ring.stats()
    assert (b.ticks, b.deadline_misses, b.skipped_slots) == (50, 1, 1)
    assert (a.ticks, a.deadline_misses, a.skipped_slots) == (50, 1, 1)
    assert b.window_ticks == 16 and a.window_ticks == 50
    # Maxima over the whole run, the overrun included, though it left the ring long ago.
    assert b.compute_max_us == pytest.approx(a.compute_max_us, rel=1e-12)
    assert b.compute_max_us == pytest.approx(25001.0, abs=1e-6)
    assert b.jitter_max_us == pytest.approx(a.jitter_max_us, rel=1e-9)
    assert b.period_jitter_max_us == pytest.approx(a.period_jitter_max_us, rel=1e-9)
    # The ring holds the newest 16 ticks in order; the percentiles are theirs.
    np.testing.assert_array_equal(ring.compute_times_s(), full.compute_times_s()[-16:])
    np.testing.assert_array_equal(ring.wake_latencies_s(), full.wake_latencies_s()[-16:])
    np.testing.assert_array_equal(ring.recent_jitter_s(5), full.wake_latencies_s()[-5:])
    newest = full.compute_times_s()[-16:] * 1e6
    assert b.compute_p50_us == pytest.approx(float(np.percentile(newest, 50)), rel=1e-12)
    assert ring.last_compute_s == full.last_compute_s == pytest.approx(works[-1] + 1e-6)


def test_a_run_that_fits_reports_the_same_figures_as_an_unbounded_record():
    works = np.random.default_rng(3).uniform(0.0005, 0.012, 40).tolist()
    a = _fake_run(works, window=40).stats()
    b = _fake_run(works).stats()
    assert a.as_dict() == b.as_dict()
    assert a.deadline_misses > 0  # some of the works exceed the 10 ms period


def test_stats_are_frozen_and_as_dict_holds_the_summary_timing_keys():
    st = _fake_run([0.001] * 3).stats()
    assert isinstance(st, SchedulerStats)
    assert list(st.as_dict()) == TIMING_KEYS
    with pytest.raises(AttributeError):
        st.ticks = 0  # type: ignore[misc]
    empty = FixedRateScheduler(50.0).stats()
    assert empty.ticks == 0 and empty.jitter_p99_us == 0.0
    assert np.isnan(FixedRateScheduler(50.0).last_compute_s)


def test_rate_validation():
    with pytest.raises(SeacueError, match=r"rate_hz must be in \[0.1, 5000\] Hz"):
        FixedRateScheduler(0.0, 1)
