"""The compiled IK and rate-limiter step against the Python blocks it stands for."""

from __future__ import annotations

import numpy as np
import pytest

from seacue.platform import StewartGeometry
from seacue.platform.compiled import compiled_limit
from seacue.platform.kinematics import inverse_kinematics
from seacue.platform.workspace import ActuatorRateLimiter

GEOM = StewartGeometry.default()


@pytest.fixture(scope="module")
def fast_and_limiter():
    margin = 0.005
    rl = ActuatorRateLimiter(GEOM, 0.01, margin=margin)
    lo, hi = GEOM.stroke[0] + margin, GEOM.stroke[1] - margin
    fast = compiled_limit(GEOM, rl, lo, hi)
    if fast is None:
        pytest.skip("no C compiler")
    return fast, rl, lo, hi


def test_compiled_step_equals_ik_and_rate_limiter(fast_and_limiter):
    """A random walk of poses with jumps (rate limits active), tracked by the Python limiter
    and by the compiled step from the same state: equal to rounding (1e-12 m: the same
    formulas in double precision; the compiled code may contract multiply-adds)."""
    fast, rl, lo, hi = fast_and_limiter
    rng = np.random.default_rng(7)
    scale = np.array([0.08, 0.08, 0.06, 0.12, 0.12, 0.15])
    pose = np.zeros(6)
    rl.reset()
    home = GEOM.home_lengths
    limited_ticks = 0
    for k in range(3000):
        pose = 0.97 * pose + rng.normal(0.0, 0.01, 6) * scale
        if k % 500 == 250:
            pose = rng.uniform(-1.0, 1.0, 6) * scale  # a jump: velocity and braking limits
        fast(pose, rl.lengths, rl.velocity)
        raw = inverse_kinematics(GEOM, pose)
        np.testing.assert_allclose(fast.lengths, raw, rtol=0, atol=1e-12)
        ref = rl.step(raw)
        np.testing.assert_allclose(fast.limited, ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fast.velocity, rl.velocity, rtol=0, atol=1e-9)
        use = np.max(np.maximum((ref - home) / (hi - home), (home - ref) / (home - lo)))
        info = fast.info
        assert info[0] == pytest.approx(raw.min(), abs=1e-12)
        assert info[1] == pytest.approx(raw.max(), abs=1e-12)
        assert info[2] == pytest.approx(ref.min(), abs=1e-12)
        assert info[3] == pytest.approx(ref.max(), abs=1e-12)
        assert info[4] == pytest.approx(np.max(np.abs(ref - raw)), abs=1e-12)
        assert info[5] == pytest.approx(use, abs=1e-10)
        limited_ticks += info[4] > 1e-9
    assert limited_ticks > 50  # the limits were exercised, not only the free path


def test_compiled_step_keeps_inside_the_band(fast_and_limiter):
    fast, rl, lo, hi = fast_and_limiter
    rl.reset()
    far = np.array([0.0, 0.0, -0.5, 0.0, 0.0, 0.0])  # far above the stroke
    for _ in range(400):
        fast(far, rl.lengths, rl.velocity)
        assert fast.limited.min() >= lo and fast.limited.max() <= hi
        rl.lengths, rl.velocity = fast.limited.copy(), fast.velocity.copy()
    np.testing.assert_allclose(fast.limited, hi, atol=1e-12)  # parked against the band's end


def test_batch_inverse_kinematics_equals_the_single_pose_path():
    """The leg-length formula on floats (one pose) and on numpy columns (a batch): equal to
    1e-15 m."""
    rng = np.random.default_rng(5)
    poses = rng.uniform(-1.0, 1.0, (40, 6)) * np.array([0.1, 0.1, 0.1, 0.2, 0.2, 0.2])
    batch = inverse_kinematics(GEOM, poses)
    for k in range(40):
        np.testing.assert_allclose(inverse_kinematics(GEOM, poses[k]), batch[k], atol=1e-15)
