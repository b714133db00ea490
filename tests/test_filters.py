"""Filter blocks: step loop against run, the numpy Tustin map against scipy and python-control,
frequency responses against python-control."""

import math
import subprocess
import sys

import control
import numpy as np
import pytest
import scipy.signal

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.params import FLIGHT_CLASSICAL, SHIP_ATTITUDE, SHIP_CLASSICAL
from seacue.errors import SeacueError
from seacue.filters import (
    ContinuousFilter,
    FilterBank,
    first_order_highpass,
    second_order_highpass,
    second_order_lowpass,
    tustin_zpk,
    zpk_to_sos,
)
from seacue.vestibular import (
    CANAL_REID_NAHON_1985,
    CANAL_TELBAN_CARDULLO_2005,
    OTOLITH_REID_NAHON_1985,
    OTOLITH_TELBAN_CARDULLO_2005,
    CanalModel,
    OtolithModel,
)

FILTERS = [
    second_order_highpass(1.25, 0.707) * first_order_highpass(0.125),
    (second_order_highpass(1.25, 0.707) * first_order_highpass(0.125)).divide_by_s(2),
    second_order_lowpass(2.0, 1.0),
    second_order_highpass(1.0, 1.0).divide_by_s(1),
]


def _model_filters() -> list[ContinuousFilter]:
    """Every filter the washout presets and the vestibular models build."""
    out: list[ContinuousFilter] = []
    for p in (SHIP_ATTITUDE, SHIP_CLASSICAL, FLIGHT_CLASSICAL):
        for chans in ClassicalWashout(p, 0.01).channel_filters().values():
            out += chans
    for oto in (OTOLITH_REID_NAHON_1985, OTOLITH_TELBAN_CARDULLO_2005):
        out += OtolithModel(oto).filters
    for can in (CANAL_REID_NAHON_1985, CANAL_TELBAN_CARDULLO_2005):
        out += CanalModel(can).filters
    return out


MODEL_FILTERS = _model_filters()
RATES_DT = [0.1, 1.0 / 73.0, 0.01, 0.002, 0.001]


@pytest.mark.parametrize("dt", RATES_DT)
def test_numpy_tustin_sections_equal_scipy(dt):
    # Same map and same pairing rules as scipy's bilinear_zpk + zpk2sos("nearest"), so the
    # filter banks are built as before the numpy version: equal to 1e-12 of the largest
    # coefficient (in practice bit for bit; the margin is for another libm's complex
    # division).
    for f in [*FILTERS, *MODEL_FILTERS]:
        z, p, k = scipy.signal.bilinear_zpk(
            np.array(f.zeros, dtype=complex), np.array(f.poles, dtype=complex), f.gain, fs=1 / dt
        )
        ref = scipy.signal.zpk2sos(z, p, k, pairing="nearest")
        mine = zpk_to_sos(*tustin_zpk(f.zeros, f.poles, f.gain, dt))
        assert mine.shape == ref.shape
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_zpk_to_sos_pairs_complex_zeros_and_odd_orders():
    # A discrete notch (complex zeros on the circle) with a real and a complex pole pair:
    # three sections' worth of roots, padded to even, paired as scipy pairs them.
    z = np.array([np.exp(0.3j), np.exp(-0.3j), 0.5])
    p = np.array([0.9 * np.exp(0.2j), 0.9 * np.exp(-0.2j), 0.2])
    ref = scipy.signal.zpk2sos(z, p, 2.0, pairing="nearest")
    np.testing.assert_allclose(zpk_to_sos(z, p, 2.0), ref, rtol=0, atol=1e-14)
    with pytest.raises(SeacueError, match="conjugate pairs"):
        zpk_to_sos([0.5j], [0.1, 0.2], 1.0)
    np.testing.assert_array_equal(zpk_to_sos([], [], 3.0), [[3.0, 0, 0, 1.0, 0, 0]])


@pytest.mark.parametrize("dt", RATES_DT)
def test_impulse_response_equals_control_c2d_tustin_state_space(dt):
    # python-control's Tustin on a state-space model (the bilinear formulas
    # (I - A dt/2)^-1 (I + A dt/2), ...) against the filter bank, sample by sample over 2000
    # samples of the impulse response. python-control's transfer-function route is not the
    # reference: it goes back to a polynomial through the eigenvalues, and repeated poles near
    # z = 1 (zeta = 1 at 1 kHz) cost it 1e-8. The bank's own floor is its second-order
    # sections: a1 ~ -2, a2 ~ 1 rounded to 1e-16 move a double pole near z = 1 by about
    # sqrt(1e-16) of its distance from 1, which reaches 2.5e-10 of the peak here (a 40-digit
    # reference puts python-control's state-space route within 2e-13); 1e-9 of the peak.
    n = 2000
    filters = list(dict.fromkeys([*FILTERS, *MODEL_FILTERS]))  # one of each (frozen dataclass)
    bank = FilterBank(filters, dt)
    u = np.zeros(len(filters))
    y = [bank.step(u + 1.0)]
    y += [bank.step(u) for _ in range(n - 1)]
    got = np.array(y)
    for j, f in enumerate(filters):
        d = control.c2d(control.ss(f.tf()), dt, method="tustin")
        a, b, c, dd = (np.asarray(m, dtype=np.float64) for m in (d.A, d.B, d.C, d.D))
        x = b[:, 0].copy()  # the state after the unit impulse at k = 0
        ref = np.empty(n)
        ref[0] = dd[0, 0]
        for k in range(1, n):
            ref[k] = c[0] @ x
            x = a @ x
        np.testing.assert_allclose(got[:, j], ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_building_a_filter_bank_imports_no_design_libraries():
    # The real-time path builds filter banks; python-control (with matplotlib) and
    # scipy.signal take seconds to import and must stay out of it.
    code = (
        "import sys; from seacue.filters import FilterBank, second_order_highpass;"
        "FilterBank([second_order_highpass(1.0, 0.7)], 0.01).step([1.0]);"
        "bad = [m for m in ('control', 'matplotlib', 'scipy.signal') if m in sys.modules];"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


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
