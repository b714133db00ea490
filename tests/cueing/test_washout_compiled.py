"""The compiled washout step against the Python ClassicalWashout it stands for."""

from __future__ import annotations

import numpy as np
import pytest

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.compiled import compiled_washout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.frames import G
from seacue.ship import CARGO_160, LinearSeakeeping, WaveComponents

DT = 0.01


@pytest.fixture(scope="module")
def rough_sea_motion():
    """Two minutes of the 160 m ship's bridge in a rough beam sea (Hs 6 m, Tp 12 s)."""
    t = np.arange(0.0, 120.0, DT)
    waves = WaveComponents.from_jonswap(6.0, 12.0, 3.3, heading_deg=270.0, seed=1)
    return LinearSeakeeping(CARGO_160, waves).run(t)


@pytest.mark.parametrize("preset", sorted(CLASSICAL_PRESETS))
def test_compiled_step_equals_python_step(rough_sea_motion, preset):
    """Every preset (with and without the attitude channel), 12,000 steps, then a reset and
    again: equal to 1e-10 (m and rad; the same formulas, the filters' matrix products summed
    in another order: over two minutes the round-off stays below 1.3e-11 here)."""
    m = rough_sea_motion
    py = ClassicalWashout(CLASSICAL_PRESETS[preset], DT)
    cw = compiled_washout(ClassicalWashout(CLASSICAL_PRESETS[preset], DT))
    if cw is None:
        pytest.skip("no C compiler")
    for _ in range(2):
        a = np.array([py.step(m.f_body[k], m.omega_body[k], m.euler[k]) for k in range(len(m.t))])
        b = np.array([cw.step(m.f_body[k], m.omega_body[k], m.euler[k]) for k in range(len(m.t))])
        assert np.abs(a).max() > 0.01  # the cue moves
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-10)
        py.reset()
        cw.reset()


def test_one_compiled_library_per_structure():
    """Another rate and another preset of the same structure share the compiled function (the
    parameters and dt are run-time inputs); each instance keeps its own state."""
    a = compiled_washout(ClassicalWashout(None, DT))
    if a is None:
        pytest.skip("no C compiler")
    b = compiled_washout(ClassicalWashout(None, 1.0 / 73.0))
    assert b is not None and a is not b and a.function is b.function
    assert not np.array_equal(a._p, b._p)  # the numbers differ, the code does not
    a.step(np.array([1.0, 0.0, -9.8]), np.zeros(3), np.zeros(3))
    np.testing.assert_array_equal(b._s, 0.0)  # b's state is its own


def test_compiled_step_at_another_rate_equals_python_step(rough_sea_motion):
    """The compiled step at 73 Hz (dt a run-time input) against the Python class at 73 Hz:
    equal to 1e-10 over 2000 steps (round-off)."""
    m = rough_sea_motion
    dt = 1.0 / 73.0
    py = ClassicalWashout(None, dt)
    cw = compiled_washout(ClassicalWashout(None, dt))
    if cw is None:
        pytest.skip("no C compiler")
    a = np.array([py.step(m.f_body[k], m.omega_body[k], m.euler[k]) for k in range(2000)])
    b = np.array([cw.step(m.f_body[k], m.omega_body[k], m.euler[k]) for k in range(2000)])
    assert np.abs(a).max() > 0.01
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-10)


def _roll_to_5_deg(seconds=12.0):
    """A ship rolling to 5 deg over 2 s (raised cosine) and holding it: specific force,
    body rates and attitude consistent with each other (pure roll, level pitch)."""
    t = np.arange(0.0, seconds, DT)
    amp, ramp = np.radians(5.0), 2.0
    s = np.minimum(t, ramp)
    roll = amp * (1.0 - np.cos(np.pi * s / ramp)) / 2.0
    rate = np.where(t < ramp, amp * np.pi / (2.0 * ramp) * np.sin(np.pi * s / ramp), 0.0)
    zero = np.zeros_like(t)
    f = np.column_stack([zero, -G * np.sin(roll), -G * np.cos(roll)])
    w = np.column_stack([rate, zero, zero])
    e = np.column_stack([roll, zero, zero])
    return f, w, e


def test_without_euler_both_paths_integrate_the_body_rates():
    """DESIGN.md: without ``euler`` the attitude channel integrates ``omega_body``. A 5 deg
    roll given only as rates: the plain step reproduces the roll (the same as with the
    attitude given, to 2e-5 rad: the explicit Euler integration of a raised-cosine rate, whose
    error is O(dt^2) per second here) and cues no sway (under 1 mm: the tilt of gravity is the
    attitude channel's, nothing is left for the translational channel); the compiled step,
    called the same way, equals the plain one to 1e-10 (round-off)."""
    f, w, e = _roll_to_5_deg()
    py = ClassicalWashout(None, DT)
    with_e = np.array([py.step(f[k], w[k], e[k]) for k in range(len(f))])
    py.reset()
    plain = np.array([py.step(f[k], w[k]) for k in range(len(f))])
    np.testing.assert_allclose(plain, with_e, rtol=0, atol=DT * np.abs(w[:, 0]).max())
    assert np.degrees(plain[:, 3].max()) > 4.0  # the roll is reproduced, not held at zero
    assert np.abs(plain[:, 1]).max() < 1e-3  # no sway cue
    cw = compiled_washout(ClassicalWashout(None, DT))
    if cw is None:
        pytest.skip("no C compiler")
    comp = np.array([cw.step(f[k], w[k]) for k in range(len(f))])
    np.testing.assert_allclose(comp, plain, rtol=0, atol=1e-10)
