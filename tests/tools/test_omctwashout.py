"""Any washout of the common contract through the OMCT chain (the setup's washout factory)."""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np
import pytest

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.optimal import OptimalWashout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.frames import G
from seacue.service.config import ServiceConfig
from seacue.tools.omct import effective_delay_s, omct_setup, run_point
from seacue.tools.omctwashout import washout_poles, washout_series


def test_poles_of_each_kind_of_washout():
    dt = 0.01
    cw = ClassicalWashout(CLASSICAL_PRESETS["ship"], dt)
    want = [p for fs in cw.channel_filters().values() for f in fs for p in f.poles]
    assert washout_poles(cw) == want
    ow = OptimalWashout(None, dt)
    poles = washout_poles(ow)
    assert len(poles) == sum(d.n_s for d in ow.designs.values())
    # The closed loops are stable; the slowest pole is the canal model's adaptation 1/tau_a
    # (tau_a = 30 s, Reid & Nahon 1985), which the LQ feedback leaves in place.
    assert max(p.real for p in poles) == pytest.approx(-1.0 / 30.0, rel=1e-3)

    class WithPoles:
        poles = (-2.0, -0.5 + 1j)

    assert washout_poles(WithPoles()) == [-2.0 + 0j, -0.5 + 1j]

    class Unknown:
        pass

    # No poles known: the vestibular models' defaults (otolith and canal, three axes each).
    fallback = washout_poles(Unknown())
    assert len(fallback) == 2 * 3 + 3 * 3
    assert max(p.real for p in fallback) == pytest.approx(-1.0 / 30.0)


def test_series_is_the_washouts_run():
    ow = OptimalWashout(None, 0.01)
    rng = np.random.default_rng(5)
    f = np.column_stack([0.2 * rng.standard_normal((50, 2)), np.full(50, -G)])
    w = 0.01 * rng.standard_normal((50, 3))
    np.testing.assert_array_equal(washout_series(ow, f, w, np.zeros((50, 3))), ow.run(f, w))


@pytest.mark.parametrize("omega", [0.398107, 1.0, 1.584893])
def test_optimal_roll_point_follows_its_own_filter(omega):
    # The chain's roll->roll with the optimal washout against an independent prediction: the
    # washout's discrete frequency response at z = exp(j omega dt) (roll rate p, and the
    # tilt's gravity f_y = -g phi = -g p / (j omega) into the sway-roll pair), the roll angle
    # differentiated (j omega), then the chain's own lags: the transport delay, the zero-order
    # hold of the command over a tick (dt / 2) and the mock rig's first-order servo.
    setup = omct_setup(ServiceConfig(), rate_hz=100.0)
    setup = dataclasses.replace(setup, washout=lambda dt: OptimalWashout(None, dt))
    pt = run_point(setup, "roll", omega)
    assert pt["linear"]
    got = pt["outputs"]["roll->roll"]
    wo = OptimalWashout(None, setup.dt)
    z = cmath.exp(1j * omega * setup.dt)
    h = wo.c_d @ np.linalg.solve(z * np.eye(wo.a_d.shape[0]) - wo.a_d, wo.b_d) + wo.d_d
    ratio = 1j * omega * (h[3, 3] + h[3, 1] * (-G / (1j * omega)))
    lag = omega * (effective_delay_s(setup) + setup.dt / 2.0)
    servo = math.atan(omega * setup.rig.servo_time_constant)
    want_phase = math.degrees(cmath.phase(ratio) - lag - servo)
    servo_gain = 1.0 / math.hypot(1.0, omega * setup.rig.servo_time_constant)
    # Tolerances: the fit's transient tolerance (2e-4 of the output) and the small-angle
    # gravity; measured within 0.002 % and 0.01 deg.
    assert got["gain"] == pytest.approx(abs(ratio) * servo_gain, rel=2e-3)
    assert got["phase_deg"] == pytest.approx(want_phase, abs=0.1)
    # A sane gain: the LQ roll channel renders the wave band's rotation nearly one to one.
    assert 0.85 < got["gain"] < 1.15
