"""Filter blocks: step loop against run, frequency responses against python-control."""

import math

import control
import numpy as np
import pytest

from seacue.errors import SeacueError
from seacue.filters import (
    ContinuousFilter,
    FilterBank,
    first_order_highpass,
    second_order_highpass,
    second_order_lowpass,
)

FILTERS = [
    second_order_highpass(1.25, 0.707) * first_order_highpass(0.125),
    (second_order_highpass(1.25, 0.707) * first_order_highpass(0.125)).divide_by_s(2),
    second_order_lowpass(2.0, 1.0),
    second_order_highpass(1.0, 1.0).divide_by_s(1),
]


@pytest.mark.parametrize("dt", [0.01, 0.002])
def test_step_loop_equals_run(dt):
    bank = FilterBank(FILTERS, dt)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(3000, len(FILTERS)))
    stepped = np.array([bank.step(row) for row in u])
    # Same cascade of sections in both: differences are round-off (contract: 1e-9).
    np.testing.assert_allclose(stepped, bank.run(u), rtol=0, atol=1e-9)


@pytest.mark.parametrize("dt", [0.01, 0.002])
def test_discrete_response_equals_control_c2d_tustin(dt):
    w = np.logspace(-3, math.log10(0.9 * math.pi / dt), 400)
    bank = FilterBank(FILTERS, dt)
    for f, sos in zip(FILTERS, bank.sos, strict=True):
        ref = control.c2d(f.tf(), dt, method="tustin")
        h_ref = np.asarray(ref(np.exp(1j * w * dt))).ravel()
        z = np.exp(1j * w * dt)
        h = np.ones_like(z)
        for b0, b1, b2, _, a1, a2 in sos:
            h = h * (b0 + b1 / z + b2 / z**2) / (1 + a1 / z + a2 / z**2)
        # Exact check: Tustin means H_d(z) = H_c(s) with s = (2/dt)(z - 1)/(z + 1).
        s = (2 / dt) * (z - 1) / (z + 1)
        h_exact = (
            f.gain
            * np.prod([s - q for q in f.zeros], axis=0)
            / np.prod([s - q for q in f.poles], axis=0)
        )
        # (Evaluating the sections' polynomials at z near 1 cancels digits: atol 1e-10 on
        # filters of unit passband gain.)
        np.testing.assert_allclose(h, h_exact, rtol=1e-8, atol=1e-10)
        # python-control's polynomial route has an absolute floor near 5e-7 at the lowest
        # frequencies of the third-order filters (its coefficients lose digits near z = 1;
        # the reason seacue maps roots instead); above that floor the two agree closely.
        np.testing.assert_allclose(h, h_ref, rtol=1e-5, atol=1e-6)


def test_continuous_response_equals_control():
    w = np.logspace(-3, 2, 200)
    for f in FILTERS:
        h_ref = np.asarray(f.tf()(1j * w)).ravel()
        np.testing.assert_allclose(f.frequency_response(w), h_ref, rtol=1e-9, atol=1e-12)


def test_step_response_against_forced_response():
    dt = 0.01
    f = second_order_lowpass(2.0, 0.7)
    t = np.arange(0, 10, dt)
    u = np.ones_like(t)
    resp = control.forced_response(control.c2d(f.tf(), dt, method="tustin"), t, u)
    y = FilterBank([f], dt).run(u[:, None])[:, 0]
    np.testing.assert_allclose(y, np.asarray(resp.outputs).ravel(), rtol=0, atol=1e-9)


def test_highpass_dc_and_lowpass_dc():
    dt = 0.01
    bank = FilterBank([second_order_highpass(1.0, 1.0), second_order_lowpass(1.0, 1.0)], dt)
    y = bank.run(np.ones((6000, 2)))
    # After 60 s (60 time constants) the transients are below 1e-20.
    assert abs(y[-1, 0]) < 1e-9
    assert y[-1, 1] == pytest.approx(1.0, abs=1e-9)


def test_errors():
    with pytest.raises(SeacueError, match="poles must be stable"):
        ContinuousFilter((), (1 + 0j,), 1.0)
    with pytest.raises(SeacueError, match="no zero at the origin"):
        second_order_lowpass(1.0, 1.0).divide_by_s()
    with pytest.raises(SeacueError, match=r"u must have shape \(n, 1\)"):
        FilterBank([second_order_lowpass(1.0, 1.0)], 0.01).run(np.ones((5, 2)))
