"""The washout evaluation against computations done here by hand: a pure heave sinusoid."""

from __future__ import annotations

import numpy as np
import pytest

from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.platform import StewartGeometry
from seacue.platform.chain import LimitChain
from seacue.tools.evaluate import evaluate_washout, workspace_use

GEOM = StewartGeometry.default()
DT = 0.01
T = np.arange(0.0, 40.0, DT)
W = 2.0 * np.pi / 5.0  # a 5 s heave period [rad/s]


def _heave_motion(amp):
    """A vehicle heaving ``amp`` sin(W t) [m] (z down), level: f = (0, 0, z'' - G)."""
    zdd = -amp * W**2 * np.sin(W * T)
    zero = np.zeros_like(T)
    f = np.column_stack([zero, zero, zdd - G])
    return VehicleMotion(T, f, np.zeros((T.size, 3)), np.zeros((T.size, 3)))


class _Heave:
    """A "washout" that moves the platform in heave by ``gain`` times the vehicle's heave."""

    def __init__(self, amp, gain):
        self.amp, self.gain = amp, gain

    def run(self, f_body, omega_body, euler=None):
        poses = np.zeros((T.size, 6))
        poses[:, 2] = self.gain * self.amp * np.sin(W * T)
        return poses


def _lengths_by_hand(z):
    """|p_i - b_i + (0, 0, z - h)| per leg, (n, 6): the leg vectors of a pure heave."""
    d = GEOM.platform_joints - GEOM.base_joints  # (6, 3)
    v = np.repeat(d[None, :, :], z.size, axis=0)
    v[:, :, 2] += z[:, None] - GEOM.home_height
    return np.linalg.norm(v, axis=2)


def _use_by_hand(lengths):
    home = np.linalg.norm(_lengths_by_hand(np.zeros(1)), axis=0)  # (6,)
    lo, hi = GEOM.stroke
    up = (lengths - home) / (hi - home)
    down = (home - lengths) / (home - lo)
    return np.max(np.maximum(up, down), axis=1)


@pytest.mark.parametrize("amp", [0.05, 0.4])
def test_stroke_use_of_a_heave_sinusoid(amp):
    """Stroke use, its 99th percentile, the peak pose and the share outside the stroke from
    the leg vectors written out here (a 0.4 m heave leaves the stroke part of the time)."""
    z = amp * np.sin(W * T)
    poses = np.zeros((T.size, 6))
    poses[:, 2] = z
    use = _use_by_hand(_lengths_by_hand(z))
    ws = workspace_use(GEOM, poses)
    assert ws["stroke_use"] == pytest.approx(use.max(), abs=1e-12)
    assert ws["stroke_use_p99"] == pytest.approx(np.percentile(use, 99), abs=1e-12)
    assert ws["peak_pose"] == pytest.approx([0.0, 0.0, amp, 0.0, 0.0, 0.0], abs=1e-12)
    assert ws["outside_share"] == pytest.approx(np.mean(use > 1.0), abs=1e-12)
    assert (ws["outside_share"] > 0.0) == (amp > 0.1)


def test_perceived_error_of_a_heave_sinusoid():
    """A platform that reproduces the heave is felt as the vehicle (error only from the
    numerical second derivative of the poses, O((W dt)^2) of the 0.08 m/s^2 amplitude: below
    1e-4 m/s^2), and a scaled one misses the rest linearly (the perception models are
    linear): the error at half the heave is half the error of a platform at rest, and the
    two stay perfectly correlated."""
    amp = 0.05
    motion = _heave_motion(amp)
    errs = {}
    for gain in (1.0, 0.5, 0.0):
        rep = evaluate_washout(_Heave(amp, gain), motion, GEOM, skip_s=5.0)
        errs[gain] = rep["perception"]["specific_force"]["rmse"]
        assert rep["workspace"]["peak_pose"][2] == pytest.approx(gain * amp, abs=1e-12)
    assert errs[1.0][2] < 1e-4
    assert errs[0.0][2] > 0.01  # the vehicle's heave is felt, the still platform's is not
    assert errs[0.5][2] == pytest.approx(0.5 * errs[0.0][2], rel=1e-3)
    assert max(errs[0.0][0], errs[0.0][1]) < 1e-12  # nothing in surge and sway


def test_evaluation_through_the_limit_chain():
    """With the rig's limits: a heave beyond the stroke is limited (pose limiter) and stays
    inside the band (stroke use at most 1), nothing is held; a small one passes untouched."""
    for amp, limited in ((0.4, True), (0.02, False)):
        chain = LimitChain(GEOM, DT, GEOM.stroke, compiled=False)
        rep = evaluate_washout(_Heave(amp, 1.0), _heave_motion(amp), GEOM, limits=chain)
        lim = rep["limits"]
        assert lim["stroke_use"] <= 1.0 + 1e-12
        assert (lim["pose_limited_share"] > 0.0) == limited
        assert lim["held_share"] == 0.0
        if not limited:
            assert lim["stroke_use"] == pytest.approx(rep["workspace"]["stroke_use"], abs=1e-9)
