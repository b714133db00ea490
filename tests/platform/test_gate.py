"""The last gate (MotionGate) and the following-error monitor, block by block."""

import math

import numpy as np
import pytest

from seacue.errors import KinematicsError
from seacue.platform import StewartGeometry
from seacue.platform.gate import FollowingMonitor, MotionGate

GEOM = StewartGeometry.default()
DT = 0.01
HOME = GEOM.home_lengths


def test_gate_passes_frames_within_the_limits_and_names_each_violation():
    gate = MotionGate(GEOM, DT)
    gate.reset(HOME)
    v, a = GEOM.max_velocity, GEOM.max_acceleration
    # From rest, a step of a * dt^2 is exactly the acceleration limit: allowed.
    step = HOME + a * DT * DT
    assert gate.check(step) is None
    # 1 % more is not (the bound has a relative 1e-9 only, and no resolution here).
    assert gate.check(HOME + 1.01 * a * DT * DT) == "acceleration"
    gate.commit(step)
    np.testing.assert_allclose(gate.velocity, a * DT, rtol=1e-12)  # (step / dt)
    # At speed v_max, another v_max * dt step is allowed; more is a velocity violation.
    gate.reset(HOME)
    gate.velocity = np.full(6, v)
    assert gate.check(HOME + v * DT) is None
    assert gate.check(HOME + 1.01 * v * DT) == "velocity"
    bad = HOME.copy()
    bad[2] = np.nan
    assert gate.check(bad) == "nonfinite"
    out = HOME.copy()
    out[0] = GEOM.stroke[1] + 1e-6
    assert gate.check(out) == "out_of_stroke"


def test_gate_bounds_widen_by_the_wire_resolution():
    # One template count of 0.4 mm at 100 Hz: two rounded values can differ by a count from
    # the exact ones, so the acceleration bound grows by 2 q / dt^2 = 7.8 m/s^2.
    q = 0.4 / 1023
    gate = MotionGate(GEOM, DT, resolution=q)
    gate.reset(HOME)
    assert gate.check(HOME + q) is None
    assert gate.check(HOME + 4 * q) == "acceleration"  # 15.6 m/s^2 > 4 + 7.8


def test_gate_checks_dof_rates_for_pose_protocols():
    rates = np.array([0.5, 0.5, 0.5, 0.7, 0.7, 0.7])
    gate = MotionGate(GEOM, DT, dof_rate_max=rates)
    gate.reset(HOME, np.zeros(6))
    pose = np.zeros(6)
    pose[3] = 0.8 * DT  # 0.8 rad/s roll
    assert gate.check(HOME, pose) == "dof_rate"
    pose[3] = 0.6 * DT
    assert gate.check(HOME, pose) is None


def test_limited_step_brakes_from_the_state_of_the_frames_sent():
    gate = MotionGate(GEOM, DT)
    gate.reset(HOME)
    gate.velocity = np.full(6, 0.3)  # moving out at 0.3 m/s
    # Asked to stop where it is: it slows by a * dt per frame, never a step to zero speed.
    nxt = gate.limited(None)
    v = (nxt - HOME) / DT
    np.testing.assert_allclose(v, 0.3 - GEOM.max_acceleration * DT, rtol=1e-9)
    assert gate.check(nxt) is None
    # Toward a far target: within both limits.
    far = HOME + 0.1
    nxt = gate.limited(far)
    assert gate.check(nxt) is None
    assert np.all(nxt > HOME)


def test_gate_band_must_lie_in_the_stroke():
    with pytest.raises(KinematicsError, match="band"):
        MotionGate(GEOM, DT, band=(GEOM.stroke[0] - 0.01, GEOM.stroke[1]))


def test_following_monitor_is_a_first_order_lag_and_latches_after_the_hold_time():
    lag = 0.05
    mon = FollowingMonitor(bound_m=0.02, hold_s=0.5, lag_s=lag, dt=DT)
    mon.reset(HOME)
    target = HOME + 0.1
    n = 20
    for _ in range(n):
        mon.commanded(target)
    # Exact discretisation of the lag: 1 - exp(-t / lag) of the step after t = n dt.
    expected = HOME + 0.1 * (1.0 - math.exp(-n * DT / lag))
    np.testing.assert_allclose(mon.expected, expected, rtol=0, atol=1e-12)
    # A rig that follows (measured = expected) never trips the monitor.
    assert mon.measured(mon.expected, 0.0) is None
    # A rig stuck at home: 0.086 m of following error, reported once it lasted 0.5 s.
    t = 0.0
    msg = None
    while msg is None and t < 2.0:
        mon.commanded(target)
        msg = mon.measured(HOME, t)
        t += DT
    assert msg is not None and "following error" in msg and "actuator 1" in msg
    assert 0.5 <= t <= 0.5 + 2 * DT  # (the first tick beyond the bound starts the clock)
    assert mon.largest_m == pytest.approx(0.1, abs=0.015)


def test_following_monitor_forgets_a_short_excursion():
    mon = FollowingMonitor(bound_m=0.02, hold_s=0.5, lag_s=0.0, dt=DT)
    mon.reset(HOME)
    mon.commanded(HOME)
    assert mon.measured(HOME + 0.05, 0.0) is None
    assert mon.measured(HOME + 0.05, 0.3) is None
    assert mon.measured(HOME, 0.4) is None  # back within the bound: the clock restarts
    assert mon.measured(HOME + 0.05, 0.6) is None
    assert mon.measured(HOME + 0.05, 0.9) is None
    assert "following error" in mon.measured(HOME + 0.05, 1.2)


def test_native_wire_values_are_what_the_rig_unpacks():
    from seacue.link.codec import Setpoint
    from seacue.link.native import decode_command
    from seacue.link.nativecodec import NativeCodec

    codec = NativeCodec(GEOM)
    lengths = HOME + np.array([1e-9, 2e-8, 3e-7, 0.0, -1e-9, 0.01])
    data = codec.motion(Setpoint(np.zeros(6), lengths))
    wire, pose = codec.wire_values(data)
    assert pose is None
    np.testing.assert_array_equal(wire, decode_command(data).lengths)  # bit for bit
    other = NativeCodec(GEOM).motion(Setpoint(np.zeros(6), HOME))
    np.testing.assert_array_equal(codec.wire_values(other)[0], decode_command(other).lengths)
