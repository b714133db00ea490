"""Resampling of external motion input onto the tick (issue 10, item 8): the resampler's maths
on exact signals, and the smoothness goal through the whole service loop: a 5 deg / 10 s roll
sent as JSON lines at 10 Hz and at 100 Hz, with a sender's timing jitter, over real loopback
UDP into a 100 Hz ServiceRunner driven with a fake clock; the commanded actuator acceleration
while the cue is fully in stays under 0.1 m/s^2 at p99."""

import math
import socket
from dataclasses import replace

import numpy as np
import pytest

from seacue.frames import G
from seacue.service.config import ServiceConfig, SourceSettings
from seacue.service.motioninput import encode_json_motion
from seacue.service.resample import OFFSET_SLEW, Resampler
from seacue.service.runner import ServiceRunner
from seacue.service.sources import UdpSource

DT = 0.01
ROLL_AMP = math.radians(5.0)
ROLL_W = 2.0 * math.pi / 10.0


def _roll(t):
    r = ROLL_AMP * math.sin(ROLL_W * t)
    f = (0.0, -G * math.sin(r), -G * math.cos(r))
    w = (ROLL_AMP * ROLL_W * math.cos(ROLL_W * t), 0.0, 0.0)
    return f, w, (r, 0.0, 0.0)


def roll_run(
    service_tools, rate_hz, mode="interpolate", seed=1, seconds=14.0, jitter_s=0.002, phase_s=0.0
):
    """Drive a 100 Hz runner from a UdpSource fed over loopback at ``rate_hz``.

    The sender computes its state on its own clock at nominal times ``j / rate_hz`` (its
    clock is 1000 s ahead of the receiver's) and sends it ``U(-jitter, +jitter)`` around that
    time; a datagram is on the socket for the first tick at or after its send time. Returns
    the per-tick largest commanded actuator acceleration [m/s^2] over the ticks with the cue
    fully in, and the runner.
    """
    rng = np.random.default_rng(seed)
    base = ServiceConfig()
    # A generous read budget: this test is about timing on the sender's clock, and a loaded
    # test machine must not drop samples for the wall-clock budget (tested on its own).
    settings = replace(base.source, kind="udp", resample=mode, read_budget_us=1e5)
    cfg = replace(base, source=settings, engage=replace(base.engage, soft_start_s=0.5))
    src = UdpSource("127.0.0.1", 0, settings)
    link = service_tools.InProcessRig()
    runner = ServiceRunner(cfg, source=src, transport=link)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    period = 1.0 / rate_hz
    n_send = int(seconds * rate_hz) + 2
    t_nom = np.arange(n_send) * period + phase_s
    t_send = t_nom + rng.uniform(-jitter_s, jitter_s, n_send)
    order = np.argsort(t_send, kind="stable")  # jitter may reorder two sends
    try:
        runner.session.request_engage()
        lengths, gains = [], []
        j = 0
        for k in range(int(seconds / DT)):
            now = k * DT
            while j < n_send and t_send[order[j]] <= now:
                i = order[j]
                f, w, e = _roll(t_nom[i])
                tx.sendto(encode_json_motion(f, w, e, seq=i + 1, t=1000.0 + t_nom[i]), src.address)
                j += 1
            link.now = now
            lengths.append(runner.tick(now, now).lengths.copy())
            gains.append(runner.cue_gain)
    finally:
        tx.close()
        src.close()
    lengths = np.array(lengths)
    gains = np.array(gains)
    acc = np.abs(np.diff(lengths, 2, axis=0)) / DT**2
    full = (gains[:-2] == 1.0) & (gains[1:-1] == 1.0) & (gains[2:] == 1.0)
    assert full.sum() > 0.8 * len(gains)  # the cue was in for most of the run
    return acc[full].max(axis=1), runner


@pytest.mark.parametrize("rate_hz", [10.0, 100.0])
def test_roll_at_10_and_100_hz_is_smooth_through_the_service(service_tools, rate_hz):
    acc, runner = roll_run(service_tools, rate_hz)
    p99 = float(np.percentile(acc, 99))
    # The goal of issue 10: under 0.1 m/s^2 at p99 (the motion itself needs about 0.02;
    # holding the samples gave 4.0 at 10 Hz and 2.7 at 100 Hz, the rig's acceleration limit).
    assert p99 < 0.1, f"p99 commanded actuator acceleration {p99:.3f} m/s^2 at {rate_hz} Hz"
    src = runner.source
    assert src.mode == "interpolate" and src.health(14.0) == "ok"
    assert dict(src.rejected) == {}
    # The measured period is the sender's, to the jitter's order.
    assert src.resampler.period_s == pytest.approx(1.0 / rate_hz, abs=0.003)


def test_hold_mode_steps_at_10_hz(service_tools):
    """The behaviour before resampling ("hold"), kept as an option: a 10 Hz sender gives a
    step every 100 ms, far above the goal (measured about 4 m/s^2 at p99, the rig limit)."""
    acc, _ = roll_run(service_tools, 10.0, mode="hold", seconds=8.0)
    assert float(np.percentile(acc, 99)) > 1.0


def _exact(t):
    return np.array([0.1 * t, 0.0, -G]), np.array([0.0, 0.2, 0.0]), np.array([0.0, 0.0, 0.0])


def test_linear_interpolation_is_exact_on_a_ramp_with_the_measured_delay():
    rs = Resampler("interpolate", 0.0, 0.1)
    for j in range(30):  # 20 Hz, sender clock 500 s ahead, 3 ms path delay
        t = 500.0 + j * 0.05
        rs.push(t, t - 500.0 + 0.003, *_exact(t))
    assert rs.period_s == pytest.approx(0.05, abs=1e-12)
    assert rs.offset == pytest.approx(-500.0 + 0.003, abs=1e-9)
    f, _, _ = rs.sample(1.40)  # receiver 1.40 s -> sender 500 + 1.40 - 0.05 - 0.003
    assert f[0] == pytest.approx(0.1 * (500.0 + 1.40 - 0.05 - 0.003), abs=1e-9)


def test_offset_tracks_the_least_delay_and_slews():
    rs = Resampler("interpolate", 0.02, 0.1)
    rs.push(0.0, 0.010, *_exact(0.0))  # first sample late by 10 ms
    assert rs.offset == pytest.approx(0.010)
    rs.push(0.01, 0.011, *_exact(0.01))  # the path's least delay: 1 ms
    rs.sample(0.011)  # one tick 1 ms after the first: the offset moves by 0.005 * 1 ms only
    assert rs.offset == pytest.approx(0.010 - OFFSET_SLEW * 0.001, abs=1e-12)
    for j in range(2, 200):
        rs.push(j * 0.01, j * 0.01 + 0.001, *_exact(j * 0.01))
        rs.sample(j * 0.01 + 0.001)
    # 9 ms to go at 5 ms/s: on the minimum after 1.8 s, and it stays there.
    assert rs.offset == pytest.approx(0.001, abs=1e-12)


def test_yaw_is_unwrapped_across_pi():
    rs = Resampler("interpolate", 0.1, 0.1)
    for j, yaw in enumerate((3.10, -3.10)):  # crossing +pi: 0.083 rad apart, not 6.2
        rs.push(j * 0.1, j * 0.1, np.zeros(3), np.zeros(3), np.array([0.0, 0.0, yaw]))
    _, _, e = rs.sample(0.15)  # halfway between the two
    assert abs(abs(e[2]) - math.pi) < 1e-9


def test_extrapolation_is_bounded_then_held():
    rs = Resampler("extrapolate", 0.0, 0.05)
    for j in range(5):
        t = j * 0.1
        rs.push(t, t, *_exact(t))
    f1, _, _ = rs.sample(0.43)
    assert f1[0] == pytest.approx(0.043, abs=1e-12)  # 30 ms ahead, linear
    f2, _, _ = rs.sample(0.9)
    assert f2[0] == pytest.approx(0.045, abs=1e-12)  # capped at extrapolate_max_s = 50 ms
    hold = Resampler("hold")
    for j in range(5):
        hold.push(j * 0.1, j * 0.1, *_exact(j * 0.1))
    assert hold.sample(0.43)[0][0] == pytest.approx(0.04)


def test_unstamped_samples_use_arrival_time_and_stale_source_reads_none():
    settings = SourceSettings(kind="udp", stale_s=0.2)
    src = UdpSource("127.0.0.1", 0, settings)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        assert src.read(0.0) is None and src.health(0.0) == "no data yet"
        assert src.age(0.0) == math.inf
        for now in (0.0, 0.1, 0.2):
            f, w, e = _exact(now)
            tx.sendto(encode_json_motion(f, w, e), src.address)
            src.read(now)
        out = src.read(0.25)  # interpolated on arrival times, one period (0.1 s) behind
        assert out[0][0] == pytest.approx(0.1 * 0.15, abs=1e-9)
        assert src.age(0.25) == pytest.approx(0.05)
        assert src.read(0.41) is None and src.health(0.41) == "silent"
    finally:
        tx.close()
        src.close()
