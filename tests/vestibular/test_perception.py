"""Perceived error metrics, thresholds, and the motion felt on a platform."""

import math

import numpy as np
import pytest

from seacue.frames import G
from seacue.motion import PlatformPose, VehicleMotion
from seacue.vestibular import (
    BENSON_1986_1989,
    REID_NAHON_1985,
    dead_band,
    perceived_error,
    perceived_signals,
)

DT = 0.01
T = np.arange(0.0, 60.0, DT)


def _motion(shift=0.0, sign=1.0):
    # A smooth onset (zero before t = shift) makes a shifted motion an exact delayed copy.
    tau = T - shift
    env = np.where(tau <= 0, 0.0, np.where(tau < 5, 0.5 * (1 - np.cos(np.pi * tau / 5)), 1.0))
    f = np.zeros((T.size, 3))
    f[:, 2] = -G
    f[:, 0] = sign * env * 0.8 * np.sin(0.9 * tau)
    f[:, 1] = sign * env * 0.5 * np.sin(0.6 * tau + 1.0)
    w = np.column_stack(
        [
            sign * env * 0.05 * np.sin(0.7 * tau),
            sign * env * 0.03 * np.cos(0.5 * tau),
            np.zeros_like(T),
        ]
    )
    return VehicleMotion(T, f, w, np.zeros((T.size, 3)))


# The published thresholds, written here from the sources (not from seacue): specific force
# x / y / z [m/s^2], angular velocity roll / pitch / yaw [deg/s]. Reid & Nahon, UTIAS Report
# 296 (1985); Benson et al., Aviat. Space Environ. Med. 57 (1986) (linear) and 60 (1989)
# (angular).
PUBLISHED = {
    "reid_nahon_1985": (REID_NAHON_1985, (0.17, 0.17, 0.28), (3.0, 3.6, 2.6)),
    "benson_1986_1989": (BENSON_1986_1989, (0.063, 0.057, 0.154), (2.04, 2.07, 1.5)),
}


def test_dead_band():
    np.testing.assert_allclose(dead_band([-0.5, 0.1, 0.3], 0.2), [-0.3, 0.0, 0.1], atol=1e-15)
    np.testing.assert_allclose(
        dead_band([[0.1, -0.4, 1.0]], [0.2, 0.3, 1.0]), [[0.0, -0.1, 0.0]], atol=1e-15
    )


def test_identical_motion_is_perfect():
    r = perceived_error(_motion(), _motion())
    assert r.specific_force.rmse == [0.0, 0.0, 0.0]
    assert r.specific_force.correlation[0] == pytest.approx(1.0, abs=1e-12)
    assert r.specific_force.correlation[2] is None  # z is constant
    assert r.angular_velocity.lag_s[:2] == [0.0, 0.0]
    assert r.specific_force.false_cue_share == [0.0, 0.0, 0.0]


def test_delay_is_found_as_lag():
    r = perceived_error(_motion(), _motion(shift=0.4), skip_s=10.0)
    # The platform's input is an exact delayed copy, so are its perceived signals (linear
    # models, zero initial state): the cross-correlation peak sits at the shift, to a grid step
    # (the finite window weights the peak slightly).
    assert r.specific_force.lag_s[0] == pytest.approx(0.4, abs=DT)
    assert r.angular_velocity.lag_s[1] == pytest.approx(0.4, abs=DT)


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_inverted_cue_is_a_false_cue(name):
    # Each set acts at its published values: the false-cue share the metric reports equals an
    # independent count with the published threshold, per axis, force and rate alike.
    thresholds, force, rate_deg = PUBLISHED[name]
    veh, plat = _motion(), _motion(sign=-1.0)
    r = perceived_error(veh, plat, thresholds=thresholds)
    assert r.specific_force.correlation[0] == pytest.approx(-1.0, abs=1e-9)
    fv, wv = perceived_signals(veh)
    fp, wp = perceived_signals(plat)
    for axis in range(2):
        # Platform above threshold with the opposite sign.
        expect = np.mean((np.abs(fp[:, axis]) > force[axis]) & (fp[:, axis] * fv[:, axis] < 0))
        assert r.specific_force.false_cue_share[axis] == pytest.approx(expect, abs=1e-12)
        th = math.radians(rate_deg[axis])
        expect = np.mean((np.abs(wp[:, axis]) > th) & (wp[:, axis] * wv[:, axis] < 0))
        assert r.angular_velocity.false_cue_share[axis] == pytest.approx(expect, abs=1e-12)
    assert r.specific_force.false_cue_share[0] > 0.5
    # With the dead band on, errors shrink.
    rd = perceived_error(veh, plat, thresholds=thresholds, use_dead_band=True)
    assert rd.specific_force.rmse[0] < r.specific_force.rmse[0]


def test_published_thresholds_separate_the_counts():
    # The two sets differ enough to change the count on this motion (so the test above
    # would notice one set standing in for the other).
    veh, plat = _motion(), _motion(sign=-1.0)
    shares = [
        perceived_error(veh, plat, thresholds=PUBLISHED[n][0]).angular_velocity.false_cue_share
        for n in sorted(PUBLISHED)
    ]
    assert shares[0][:2] != shares[1][:2]


def test_felt_motion_of_a_sinusoidal_pose():
    w = 0.8
    pose = np.zeros((T.size, 6))
    pose[:, 0] = 0.1 * np.sin(w * T)
    pose[:, 3] = 0.05 * np.sin(w * T)
    felt = PlatformPose(T, pose).felt_motion()
    inner = slice(2, -2)
    # Central differences: relative error (w dt)^2 / 12 ~ 5e-6 of the amplitude.
    expect_fx = -0.1 * w * w * np.sin(w * T)
    np.testing.assert_allclose(felt.f_body[inner, 0], expect_fx[inner], rtol=0, atol=1e-5)
    np.testing.assert_allclose(
        felt.f_body[inner, 1], -G * np.sin(pose[inner, 3]), rtol=0, atol=1e-5
    )
    np.testing.assert_allclose(
        felt.omega_body[inner, 0], 0.05 * w * np.cos(w * T[inner]), rtol=0, atol=1e-6
    )


def test_felt_motion_head_offset_adds_tangential_acceleration():
    # Roll about the platform origin with the head 1 m above it: lateral acceleration at the
    # head is -1 m * roll'' (head moves to port... the y of the head is +sin(roll) * 1 m).
    w, amp = 1.0, 0.05
    pose = np.zeros((T.size, 6))
    pose[:, 3] = amp * np.sin(w * T)
    base = PlatformPose(T, pose).felt_motion()
    head = PlatformPose(T, pose).felt_motion(head=(0.0, 0.0, -1.0))
    # Head position y = sin(roll) (1 m lever): the extra body-y specific force is the body-y
    # component of that acceleration, about -amp w^2 sin(w t) for small roll.
    extra = head.f_body[2:-2, 1] - base.f_body[2:-2, 1]
    np.testing.assert_allclose(extra, -amp * w * w * np.sin(w * T[2:-2]), rtol=0, atol=3e-3)
    assert math.isclose(float(np.max(np.abs(extra))), amp * w * w, rel_tol=0.05)
