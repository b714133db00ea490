"""The ``[washout]`` table selects one of the three washouts (classical, optimal, mpc), with
each algorithm's parameters in its own sub-table; every sub-table is checked."""

import numpy as np
import pytest

from seacue.cueing.choice import WashoutChoice, make_washout, washout_choice_from_table
from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.cueing.optimal import OptimalParams, OptimalWashout
from seacue.cueing.presets import ALGORITHMS, CLASSICAL_PRESETS, classical_params_from_table
from seacue.errors import ConfigError
from seacue.frames import G

DT = 0.01


def test_a_valid_table_of_each_algorithm():
    table = {
        "algorithm": "optimal",
        "preset": "ship-classical",
        "classical": {"tilt_limit_deg": 12.0},
        "optimal": {"accel_weight": 0.2},
        "mpc": {"horizon_s": 2.0, "preview": True},
    }
    c = washout_choice_from_table(table)
    assert c.algorithm == "optimal" and c.preset == "ship-classical"
    assert c.classical.tilt_limit_deg == 12.0
    assert c.classical.hp_force_wn == CLASSICAL_PRESETS["ship-classical"].hp_force_wn
    assert c.optimal == OptimalParams(accel_weight=0.2) and c.params is c.optimal
    # The table not selected is read all the same (a later switch meets no bad table).
    assert c.mpc == MPCParams(horizon_s=2.0, preview=True)
    assert washout_choice_from_table({}) == WashoutChoice()
    assert WashoutChoice().params is WashoutChoice().classical  # classical by default
    assert classical_params_from_table(table) == c.classical  # whatever the algorithm


def test_a_bad_algorithm_names_the_key_and_the_valid_ones():
    for bad in ("mcp", 3, "Classical"):
        with pytest.raises(ConfigError) as exc:
            washout_choice_from_table({"algorithm": bad}, "run.toml: washout")
        assert str(exc.value) == (
            f"run.toml: washout.algorithm: {bad!r} is not one of classical, optimal, mpc"
        )
    with pytest.raises(ConfigError, match=r"washout\.algorithm: 'x' is not one of"):
        WashoutChoice(algorithm="x")
    with pytest.raises(ConfigError, match=r"washout\.algorithm: 'x' is not one of"):
        classical_params_from_table({"algorithm": "x"})
    assert ALGORITHMS == ("classical", "optimal", "mpc")


@pytest.mark.parametrize(
    ("sub", "key", "valid"),
    [
        ("classical", "tilt_limt_deg", "tilt_limit_deg"),
        ("optimal", "accel_wieght", "accel_weight"),
        ("mpc", "horizn_s", "horizon_s"),
    ],
)
def test_an_unknown_key_in_each_sub_table_is_named(sub, key, valid):
    with pytest.raises(ConfigError) as exc:
        washout_choice_from_table({sub: {key: 1.0}}, "w.toml: washout")
    msg = str(exc.value)
    assert msg.startswith(f"w.toml: washout.{sub}: unknown {sub} washout parameter(s) {key}")
    assert valid in msg  # the valid keys are listed


def test_bad_values_and_shapes_are_named():
    with pytest.raises(ConfigError, match=r"washout\.mpc: .*horizon_s"):
        washout_choice_from_table({"mpc": {"horizon_s": 100.0}})
    with pytest.raises(ConfigError, match=r"washout\.optimal must be a table"):
        washout_choice_from_table({"optimal": 1.0})
    with pytest.raises(ConfigError, match=r"washout: unknown key\(s\) optimum"):
        washout_choice_from_table({"optimum": {}})
    with pytest.raises(ConfigError, match=r"washout\.preset: unknown preset 'boat'"):
        washout_choice_from_table({"algorithm": "mpc", "preset": "boat"})


def test_preset_and_mpc_the_preset_is_the_fallback():
    c = washout_choice_from_table(
        {"algorithm": "mpc", "preset": "flight", "classical": {"tilt_limit_deg": 10.0}}
    )
    assert c.name == "mpc (fallback flight)" and c.params is c.mpc
    wo = make_washout(c, DT)
    assert isinstance(wo, MPCWashout) and wo.params is c.mpc
    # The classical set of the table (the flight preset with its override) is the fallback.
    assert wo.fallback.params is c.classical and wo.fallback.params.tilt_limit_deg == 10.0
    assert wo.fallback.params.hp_force_wn == CLASSICAL_PRESETS["flight"].hp_force_wn


def test_make_washout_builds_each_with_the_common_contract():
    n = 40
    f = np.tile([0.0, 0.0, -G], (n, 1))
    f[10:, 0] += 0.5  # a surge step
    w = np.zeros((n, 3))
    e = np.zeros((n, 3))
    kinds = {"classical": ClassicalWashout, "optimal": OptimalWashout, "mpc": MPCWashout}
    for algorithm, cls in kinds.items():
        wo = make_washout(WashoutChoice(algorithm=algorithm), DT)
        assert isinstance(wo, cls), algorithm
        assert getattr(wo, "uses_preview", False) is (algorithm == "mpc")
        poses = wo.run(f, w, e)
        assert poses.shape == (n, 6) and np.all(np.isfinite(poses))
        assert np.max(np.abs(poses[:10])) < 1e-12  # at rest before the step
        assert np.max(np.abs(poses[10:, [0, 4]])) > 1e-6  # surge and pitch answer it
        wo.reset()
        assert wo.step(f[0], w[0], e[0]).shape == (6,)
