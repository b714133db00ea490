"""The compiled washout step against the Python ClassicalWashout it stands for."""

from __future__ import annotations

import numpy as np
import pytest

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.cueing.washfast import compiled_washout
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


def test_compiled_washout_is_cached_per_parameter_set():
    a = compiled_washout(ClassicalWashout(None, DT))
    b = compiled_washout(ClassicalWashout(None, DT))
    if a is None:
        pytest.skip("no C compiler")
    assert a is not b and a._eval is not None  # separate states, one library
    a.step(np.array([1.0, 0.0, -9.8]), np.zeros(3), np.zeros(3))
    np.testing.assert_array_equal(b._s, 0.0)  # b's state is its own
