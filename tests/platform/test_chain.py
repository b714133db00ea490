"""The limit chain: its compiled and plain paths, the hold, the pose box and the resync."""

from __future__ import annotations

import numpy as np
import pytest

from seacue.platform import StewartGeometry
from seacue.platform.chain import LimitChain
from seacue.platform.kinematics import inverse_kinematics
from seacue.platform.setpoint import Setpoint

GEOM = StewartGeometry.default()
DT = 0.01
BAND = (GEOM.stroke[0] + 0.005, GEOM.stroke[1] - 0.005)


def _walk(n=1500, seed=3):
    """Poses of a random walk with jumps (rate limits act) and two far poses (the pose limiter
    acts)."""
    rng = np.random.default_rng(seed)
    scale = np.array([0.08, 0.08, 0.06, 0.12, 0.12, 0.15])
    pose, out = np.zeros(6), []
    for k in range(n):
        pose = 0.97 * pose + rng.normal(0.0, 0.002, 6) * scale
        if k % 300 == 150:
            pose = rng.uniform(-1.0, 1.0, 6) * scale
        out.append(pose.copy() if k % 500 != 400 else np.array([0.0, 0.0, -0.6, 0.3, 0.0, 0.0]))
    return np.array(out)


def test_compiled_and_plain_chains_make_the_same_setpoints():
    """The same poses through both paths: lengths and poses equal to 1e-9 m / rad (the same
    formulas; round-off only), the same flags and stroke uses, and the limits exercised."""
    plain = LimitChain(GEOM, DT, BAND, compiled=False)
    fast = LimitChain(GEOM, DT, BAND)
    if not fast.compiled:
        pytest.skip("no C compiler")
    poses = _walk()
    a, b = plain.run(poses), fast.run(poses)
    np.testing.assert_allclose(b.lengths, a.lengths, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.poses, a.poses, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(b.pose_limited, a.pose_limited)
    np.testing.assert_array_equal(b.rate_limited, a.rate_limited)
    np.testing.assert_allclose(b.stroke_use, a.stroke_use, rtol=0, atol=1e-10)
    assert 50 < a.rate_limited.sum() < len(poses) - 50 and a.pose_limited.sum() >= 2
    assert a.lengths.min() >= BAND[0] and a.lengths.max() <= BAND[1]
    assert set(a.held) == {""}


def test_stroke_use_is_zero_at_neutral_and_one_at_the_band():
    chain = LimitChain(GEOM, DT, BAND, compiled=False)
    home = GEOM.home_lengths
    assert chain.stroke_use(home) == 0.0
    ell = home.copy()
    ell[2] = BAND[1]
    assert chain.stroke_use(ell) == pytest.approx(1.0, abs=1e-12)
    ell[4] = home[4] - 0.5 * (home[4] - BAND[0])
    assert chain.stroke_use(ell) == pytest.approx(1.0, abs=1e-12)  # the largest counts


def test_a_nonfinite_pose_without_the_pose_limiter_is_held():
    """The pose limiter would take a NaN pose to neutral; without it the hold check keeps the
    last safe setpoint and says why."""
    chain = LimitChain(GEOM, DT, BAND, pose_limiter=False, compiled=False)
    first = chain.step(np.array([0.0, 0.0, -0.01, 0.0, 0.0, 0.0]))
    assert first.held == "" and not first.pose_limited
    r = chain.step(np.array([np.nan, 0, 0, 0, 0, 0]))
    assert r.held == "nonfinite" and r.setpoint is first.setpoint
    assert r.stroke_use == pytest.approx(chain.stroke_use(first.setpoint.lengths))


def test_the_pose_box_clips_and_counts():
    box = np.tile([-0.1, 0.1], (6, 1))
    chain = LimitChain(GEOM, DT, BAND, pose_box=box, compiled=False)
    r = chain.step(np.array([0.0, 0.2, 0.0, 0.0, 0.0, 0.0]), running=False)
    assert r.pose_limited
    assert r.setpoint.pose[1] == pytest.approx(0.1 - 0.01 * 0.2)  # 1 % inside the box
    np.testing.assert_allclose(r.setpoint.lengths, inverse_kinematics(GEOM, r.setpoint.pose))


def test_resync_restarts_from_the_gate():
    """After the link sent something else, the rate limiter starts from the gate's lengths
    and rate (not from its own), and the last safe setpoint is what was sent."""
    chain = LimitChain(GEOM, DT, BAND, compiled=False)
    for k in range(20):  # a heave ramp: the limiter is moving
        chain.step(np.array([0.0, 0.0, -0.002 * k, 0.0, 0.0, 0.0]))
    own_lengths = chain.rate_limiter.lengths.copy()
    assert np.abs(chain.rate_limiter.velocity).max() > 1e-3
    # What the link actually sent: two frames of a different motion, committed at the gate.
    other = chain.step(np.array([0.01, 0.0, 0.0, 0.0, 0.0, 0.0]), running=False).setpoint
    sent = Setpoint(other.pose, other.lengths + 1e-4)
    chain.gate.reset(other.lengths, other.pose)
    chain.gate.commit(sent.lengths, sent.pose)
    assert np.abs(chain.gate.velocity - 1e-4 / DT).max() < 1e-9
    chain.resync(sent)
    np.testing.assert_array_equal(chain.rate_limiter.lengths, sent.lengths)
    np.testing.assert_array_equal(chain.rate_limiter.velocity, chain.gate.velocity)
    assert np.abs(chain.rate_limiter.lengths - own_lengths).max() > 1e-3
    assert chain.last_safe is sent
    chain.reset()
    np.testing.assert_array_equal(chain.last_safe.lengths, GEOM.home_lengths)
