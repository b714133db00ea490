"""The cueing benchmark's command line, washout choice and goal bookkeeping (no benchmark run)."""

from __future__ import annotations

import importlib.util
import sys
import types
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.mpc import MPCParams
from seacue.cueing.optimal import OptimalParams, OptimalWashout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.platform import StewartGeometry

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "cueing.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("seacue_bench_cueing", _PATH)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_defaults(bench):
    a = bench.parse_args([])
    assert a.rates == (100.0, 500.0)
    assert a.sets == ("ship", "ship-classical", "flight", "optimal", "mpc", "mpc-preview")
    assert a.cases == "all" and a.duration == 300.0 and a.jobs == 1
    assert not a.quick and a.out is None and not a.markdown
    q = bench.parse_args(["--quick"])
    assert q.duration == 60.0


def test_options(bench, tmp_path):
    a = bench.parse_args(
        [
            "--rates",
            "500, 100,500",
            "--sets",
            "flight,ship",
            "--cases",
            "seas",
            "--duration",
            "120",
            "--out",
            str(tmp_path / "o.json"),
            "--markdown",
            "--jobs",
            "2",
        ]
    )
    # Rates keep their order (the first is the manoeuvres'), without repeats; sets keep the
    # presets' order.
    assert a.rates == (500.0, 100.0) and a.sets == ("ship", "flight")
    assert a.cases == "seas" and a.duration == 120.0 and a.jobs == 2
    assert a.out == tmp_path / "o.json" and a.markdown


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--rates", "fast"], "rates must be numbers"),
        (["--rates", "0.5"], "rates must be in [1, 2000] Hz"),
        (["--rates", ","], "rates must be in [1, 2000] Hz"),
        (["--sets", "ship,boat"], "valid: ship, ship-classical, flight, optimal, mpc, mpc-preview"),
        (["--cases", "turns"], "invalid choice"),
        (["--duration", "30"], "--duration must be > 40 s"),
        (["--jobs", "0"], "--jobs must be >= 1"),
    ],
)
def test_bad_options_are_refused(bench, argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        bench.parse_args(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_help_prints_and_runs_nothing(bench, capsys):
    with pytest.raises(SystemExit) as exc:
        bench.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "--rates" in out and "--quick" in out
    assert '"results"' not in out  # no JSON: nothing ran


def test_case_selection_and_rates(bench):
    every = bench.selected_cases("all", quick=False)
    assert len(every) == 26
    quick = bench.selected_cases("all", quick=True)
    assert [c.name for c in quick] == list(bench.QUICK_CASES)
    assert [c.name for c in bench.selected_cases("manoeuvres", quick=True)] == [
        "bulk-160/turning-35",
        "kvlcc2/zigzag-20",
    ]
    sea = next(c for c in every if c.kind == "sea")
    man = next(c for c in every if c.kind == "manoeuvre")
    assert bench.case_rates(sea, (100.0, 500.0)) == (100.0, 500.0)
    assert bench.case_rates(man, (100.0, 500.0)) == (100.0,)


def test_washout_runs_as_the_python_class(bench):
    dt = 0.01
    rng = np.random.default_rng(3)
    n = 400
    f = np.column_stack([0.3 * rng.standard_normal((n, 2)), -9.81 + 0.2 * rng.standard_normal(n)])
    w = 0.02 * rng.standard_normal((n, 3))
    e = np.cumsum(w, axis=0) * dt
    for name in CLASSICAL_PRESETS:
        wo, kind = bench.make_washout(name, dt)
        assert kind in ("compiled", "compiled-step", "python")
        ref = ClassicalWashout(CLASSICAL_PRESETS[name], dt).run(f, w, e)
        # The compiled step is the Python step's formulas in C: equal to round-off.
        np.testing.assert_allclose(wo.run(f, w, e), ref, rtol=0, atol=1e-9)
        np.testing.assert_allclose(wo.run(f, w, e), ref, rtol=0, atol=1e-9)  # run resets


def _axis(**kw):
    base = dict.fromkeys(bench_axis_keys(), None)
    base.update(kw)
    return base


def bench_axis_keys():
    return (
        "rmse",
        "correlation",
        "lag_s",
        "phase_deg",
        "coherence",
        "peak_omega_rad_s",
        "band_gain",
        "correct_share",
        "false_share",
        "missing_share",
        "spurious_share",
        "quiet_share",
        "vehicle_peak",
        "platform_peak",
        "vehicle_rms",
        "platform_rms",
        "nrmse",
    )


def _entry(bench, peaks, corr_z=0.5, stroke=0.4, false=0.0, missing=0.1):
    axes = {}
    for j, axis in enumerate(bench.AXES):
        vp, pp = peaks[j]
        axes[axis] = _axis(
            vehicle_peak=vp,
            platform_peak=pp,
            correlation=corr_z if axis == "f_z" else 0.9,
            false_share=false,
            missing_share=missing,
        )
    return {"axes": axes, "platform_kinematics": {}, "workspace": {"stroke_use": stroke}}


def test_goals_by_hand(bench):
    quiet = [(1.0, 0.5)] * 6
    # f_y: bound 0.855 + 0.17 = 1.025, platform 2.05: ratio 2; roll rate: bound
    # 0.01 + 3 deg/s = 0.0623599 rad/s, platform 0.0623 (inside).
    loud = [(1.0, 0.5), (0.855, 2.05), (1.0, 0.5), (0.01, 0.0623), (1.0, 0.5), (1.0, 0.5)]
    results = {
        "bulk-160/rough/beam": {
            "sea": "rough",
            "rates": {
                "100": {
                    "ship": _entry(bench, quiet, corr_z=0.7, stroke=0.5),
                    "flight": _entry(bench, loud, corr_z=0.2, stroke=0.9, false=0.02),
                },
                "500": {"ship": _entry(bench, quiet, corr_z=0.6, stroke=0.6)},
            },
        },
        "bulk-160/calm/beam": {  # not a heave-goal sea
            "sea": "calm",
            "rates": {"100": {"ship": _entry(bench, quiet, corr_z=-0.5, stroke=0.99)}},
        },
        "kvlcc2/turning-35": {
            "sea": None,
            "rates": {"100": {"ship": _entry(bench, quiet, missing=0.7)}},
        },
    }
    g = bench.goals(results)
    p = g["peaks"]
    assert not p["met"] and p["violations"] == 1
    v = p["list"][0]
    assert (v["case"], v["set"], v["rate_hz"], v["axis"]) == (
        "bulk-160/rough/beam",
        "flight",
        "100",
        "f_y",
    )
    assert v["bound"] == pytest.approx(1.025, abs=1e-4) and v["ratio"] == pytest.approx(2.0)
    assert p["worst"]["ratio"] == pytest.approx(2.0) and p["worst"]["axis"] == "f_y"
    h = g["heave"]["by_set"]
    assert h["ship"]["min_correlation"] == 0.6 and h["ship"]["rate_hz"] == "500"
    assert h["ship"]["stroke_use"] == 0.6  # the calm sea's 0.99 does not count
    assert h["flight"]["min_correlation"] == 0.2 and h["flight"]["stroke_use"] == 0.9
    f = g["false_cues"]
    assert f["false_share"]["flight"]["max"] == 0.02 and not f["false_share"]["flight"]["met"]
    assert f["false_share"]["ship"]["max"] == 0.0 and f["false_share"]["ship"]["met"]
    assert f["missing_share"]["ship"]["max"] == 0.7
    assert f["missing_share"]["ship"]["case"] == "kvlcc2/turning-35"
    assert g["omct"] is None
    out = {"results": results, "goals": g}
    md = bench.markdown(out)
    assert "| bulk-160/rough/beam | 100 | flight |" in md and "2.00" in md
    # The grouped table: each sea state and the manoeuvres, per rate and set.
    assert "| rough (1) | 100 | flight |" in md and "| manoeuvres (1) | 100 | ship |" in md


def test_summarise_takes_the_report_per_axis(bench):
    report = {
        "perception": {
            "specific_force": {
                "rmse": [0.1, 0.2, 0.3],
                "nrmse": [0.5, 0.25, None],
                "false_share": [0.0, 0.01, 0.0],
            },
            "angular_velocity": {"rmse": [0.01, 0.02, 0.0], "nrmse": [0.1, 0.2, 0.3]},
            "platform_kinematics": {"jerk_peak": [1.0, 2.0, 3.0]},
        },
        "workspace": {"stroke_use": 0.5, "stroke_use_p99": 0.4, "outside_share": 0.0},
    }
    s = bench.summarise(report)
    ax = s["axes"]
    assert ax["f_x"]["nrmse"] == 0.5 and ax["f_z"]["nrmse"] is None
    assert ax["yaw_rate"]["nrmse"] == 0.3 and ax["pitch_rate"]["rmse"] == 0.02
    assert ax["f_y"]["false_share"] == 0.01 and ax["f_y"]["missing_share"] is None
    assert s["platform_kinematics"]["jerk_peak"] == [1.0, 2.0, 3.0]
    assert s["platform_kinematics"]["jerk_rms"] is None
    assert s["workspace"]["stroke_use"] == 0.5


def test_omct_goal_at_the_standard_ship_band_frequencies(bench):
    # The four standard OMCT frequencies 10^(-1 + 0.2 k) inside the ship band (k = 3..6), and
    # the goal's verdict follows the points (0.9-1.1 gain, +-10 deg).
    np.testing.assert_allclose(bench.OMCT_OMEGAS, [0.398107, 0.630957, 1.0, 1.584893], rtol=1e-6)
    g = bench.omct_goal(100.0)
    pts = g["roll->roll"]
    assert [p["omega_rad_s"] for p in pts] == [round(w, 4) for w in bench.OMCT_OMEGAS]
    ok = all(0.9 <= p["gain"] <= 1.1 and abs(p["phase_deg"]) <= 10.0 for p in pts)
    assert g["met"] is ok


# -- the optimal and MPC sets, the side-by-side comparison and the MPC goal -------------------


def test_new_sets_parse_in_the_sets_order(bench):
    a = bench.parse_args(["--sets", "mpc-preview, optimal,ship,mpc"])
    assert a.sets == ("ship", "optimal", "mpc", "mpc-preview")
    with pytest.raises(ValueError, match="unknown set 'boat'"):
        bench.make_washout("boat", 0.01)


def _series(n=300, dt=0.01, seed=4):
    rng = np.random.default_rng(seed)
    f = np.column_stack([0.3 * rng.standard_normal((n, 2)), -9.81 + 0.2 * rng.standard_normal(n)])
    w = 0.02 * rng.standard_normal((n, 3))
    return f, w, np.cumsum(w, axis=0) * dt


def test_optimal_set_is_the_lq_washout_with_its_defaults(bench):
    f, w, e = _series()
    wo, kind = bench.make_washout("optimal", 0.01)
    assert kind == "python"
    ref = OptimalWashout(OptimalParams(), 0.01).run(f, w, e)
    np.testing.assert_array_equal(wo.run(f, w, e), ref)
    assert np.all(np.isfinite(ref)) and np.max(np.abs(ref)) > 0.0
    assert bench.solver_stats(wo) is None  # no solver


class _StandInMPC:
    """The MPC's interface (reset, step, run with preview, uses_preview, stats) over the LQ
    washout, recording how it was called."""

    uses_preview = True
    made: ClassVar[list] = []

    def __init__(self, params, dt, geometry=None):
        self.params, self.dt, self.geometry = params, dt, geometry
        self.inner = OptimalWashout(None, dt)
        self.previews: list = []
        self.stats = {"solves": 0, "fallbacks": 0, "solve_s": []}
        _StandInMPC.made.append(self)

    def reset(self):
        self.inner.reset()

    def step(self, f, omega, euler=None, preview=None):
        return self.inner.step(f, omega)

    def run(self, f, omega, euler=None, preview=False):
        self.previews.append(preview)
        n = np.shape(f)[0]
        self.stats = {"solves": n, "fallbacks": 2, "solve_s": [0.001, 0.002, 0.003, 0.004]}
        return self.inner.run(f, omega)


@pytest.fixture
def stand_in_mpc(monkeypatch):
    import seacue.cueing.mpc as real

    mod = types.ModuleType("seacue.cueing.mpc")
    mod.__dict__.update(real.__dict__)  # MPCParams and what its fields' types name
    mod.MPCWashout = _StandInMPC  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "seacue.cueing.mpc", mod)
    _StandInMPC.made = []
    return _StandInMPC


def test_mpc_sets_call_the_mpc_with_and_without_preview(bench, stand_in_mpc):
    f, w, e = _series()
    geom = StewartGeometry.default()
    mpc, kind = bench.make_washout("mpc", 0.01, geom)
    assert kind == "mpc" and isinstance(mpc, stand_in_mpc) and mpc.geometry is geom
    # the defaults but the time budget: offline nothing falls back for being late
    assert mpc.params == MPCParams(time_budget_s=bench.OFFLINE_BUDGET_S) and mpc.dt == 0.01
    pv, _ = bench.make_washout("mpc-preview", 0.01, geom)
    ref = OptimalWashout(None, 0.01).run(f, w)
    np.testing.assert_array_equal(mpc.run(f, w, e), ref)
    np.testing.assert_array_equal(pv.run(f, w, e), ref)
    inner = stand_in_mpc.made[1]
    assert mpc.previews == [False] and inner.previews == [True]
    assert pv.uses_preview and pv.stats is inner.stats  # the wrapper shows the MPC's stats
    st = bench.solver_stats(pv)
    # By hand: median of 1, 2, 3, 4 ms is 2.5 ms; numpy's linear 99th percentile
    # 3 + 0.97 (4 - 3) = 3.97 ms.
    assert st == {
        "solves": 300,
        "fallbacks": 2,
        "solve_ms_median": 2.5,
        "solve_ms_p99": 3.97,
        "solve_ms_max": 4.0,
    }


def _motion(rate, duration=45.0):
    from seacue.motion import VehicleMotion

    n = round(duration * rate)
    t = np.arange(n) / rate
    f = np.zeros((n, 3))
    f[:, 2] = -9.81
    f[:, 1] = 0.3 * np.sin(0.6 * t)
    w = np.zeros((n, 3))
    w[:, 0] = 0.02 * np.cos(0.6 * t)
    e = np.zeros((n, 3))
    e[:, 0] = 0.02 / 0.6 * np.sin(0.6 * t)
    return VehicleMotion(t, f, w, e)


def test_run_case_runs_the_mpc_at_100_hz_only(bench, stand_in_mpc, monkeypatch):
    monkeypatch.setattr(bench, "case_motion", lambda case, rate, duration: _motion(rate))
    case = bench.selected_cases("all", quick=True)[0]
    geom = StewartGeometry.default()
    sets = ("ship", "optimal", "mpc", "mpc-preview")
    out, tm = bench.run_case(case, 100.0, sets, 45.0, geom)
    assert list(out) == list(sets) and tm["skipped"] == []
    assert out["mpc"]["stats"]["solves"] == 4500 and "stats" not in out["ship"]
    ws = out["optimal"]["workspace"]
    assert 0.0 < ws["stroke_use_rms"] <= ws["stroke_use"] and ws["outside_samples"] == 0
    out5, tm5 = bench.run_case(case, 500.0, sets, 45.0, geom)
    assert list(out5) == ["ship", "optimal"] and tm5["skipped"] == ["mpc", "mpc-preview"]


def _row(bench, nrmse, stroke, *, yaw_none=False, outside=0.0, stats=None):
    axes = {}
    for a in bench.AXES:
        v = None if (yaw_none and a == "yaw_rate") else nrmse
        axes[a] = _axis(
            nrmse=v,
            rmse=None if v is None else v / 10,
            correlation=0.5,
            lag_s=0.1,
            phase_deg=5.0,
            correct_share=0.6,
            false_share=0.01,
            missing_share=0.1,
            spurious_share=0.05,
        )
    e = {
        "axes": axes,
        "platform_kinematics": {
            "acceleration_peak": [0.1, 0.3 * stroke, 0.2],
            "angular_acceleration_peak": [0.01, 0.02, 0.0],
        },
        "workspace": {
            "stroke_use": stroke,
            "outside_share": outside,
            "stroke_use_rms": stroke / 2,
            "outside_samples": 7 if outside else 0,
        },
    }
    if stats is not None:
        e["stats"] = stats
    return e


def _results(bench):
    # Case A: every axis; case B: yaw without perceived motion (null nrmse for every set).
    sets_a = {
        "ship": (0.8, 0.8),
        "flight": (0.9, 0.6),
        "mpc": (0.5, 0.7),
        "mpc-preview": (0.4, 1.02),
    }
    sets_b = {
        "ship": (0.6, 0.5),
        "flight": (0.9, 0.4),
        "mpc": (0.5, 0.6),
        "mpc-preview": (0.45, 0.9),
    }
    st = {"solves": 10, "fallbacks": 1, "solve_ms_median": 1.0, "solve_ms_p99": 3.0}
    st2 = {"solves": 20, "fallbacks": 0, "solve_ms_median": 2.0, "solve_ms_p99": 4.0}
    return {
        "A": {
            "sea": "rough",
            "rates": {
                "100": {
                    n: _row(
                        bench,
                        v,
                        s,
                        outside=0.01 if s > 1 else 0.0,
                        stats=st if "mpc" in n else None,
                    )
                    for n, (v, s) in sets_a.items()
                },
                # Not the comparison's rate: ignored by the comparison and the goal.
                "500": {"ship": _row(bench, 5.0, 3.0), "flight": _row(bench, 0.01, 0.1)},
            },
        },
        "B": {
            "sea": None,
            "rates": {
                "100": {
                    n: _row(bench, v, s, yaw_none=True, stats=st2 if "mpc" in n else None)
                    for n, (v, s) in sets_b.items()
                }
            },
        },
    }


def test_mpc_goal_by_hand(bench):
    g = bench.mpc_goal(_results(bench))
    # Means over 6 + 5 axis values: ship (6 * 0.8 + 5 * 0.6) / 11 = 7.8 / 11 = 0.709091,
    # flight 0.9: the best classical set is ship, its peak stroke use 0.8 (case A).
    assert g["rate_hz"] == "100" and g["cases"] == 2 and g["best_classical"] == "ship"
    assert g["mean_nrmse"]["ship"] == pytest.approx(0.7091, abs=1e-4)
    assert g["mean_nrmse"]["flight"] == 0.9 and g["best_classical_stroke_use"] == 0.8
    m = g["mpc"]
    # mpc 0.5 everywhere: 1 - 0.5 / 0.709091 = 0.294872 >= 0.25; stroke 0.7 <= 0.8.
    assert m["mean_nrmse"] == 0.5 and m["reduction"] == pytest.approx(0.2949, abs=1e-4)
    assert m["reduction_met"] and m["stroke_met"] and m["no_violation"] and m["met"]
    p = g["mpc-preview"]
    # (6 * 0.4 + 5 * 0.45) / 11 = 4.65 / 11 = 0.422727: 1 - 0.422727 / 0.709091 = 0.403846
    # >= 0.40, but stroke use 1.02 (a length out of stroke in case A): not met.
    assert p["mean_nrmse"] == pytest.approx(0.4227, abs=1e-4)
    assert p["reduction"] == pytest.approx(0.4038, abs=1e-4) and p["reduction_met"]
    assert p["stroke_use"] == 1.02 and not p["stroke_met"] and p["violations"] == 1
    assert not p["no_violation"] and not p["met"] and g["met"] is False
    # Without the MPC sets: nothing to judge.
    classical_only = {
        c: {
            **v,
            "rates": {
                r: {n: e for n, e in by.items() if "mpc" not in n} for r, by in v["rates"].items()
            },
        }
        for c, v in _results(bench).items()
    }
    g2 = bench.mpc_goal(classical_only)
    assert g2["best_classical"] == "ship" and g2["mpc"] is None and g2["met"] is None


def test_comparison_and_its_tables_by_hand(bench):
    results = _results(bench)
    comp = bench.comparison(results)
    assert comp["rate_hz"] == "100"
    assert list(comp["sets"]) == ["ship", "flight", "mpc", "mpc-preview"]  # the sets' order
    s = comp["sets"]["ship"]
    assert s["cases"] == 2 and s["mean_nrmse"] == pytest.approx(0.7091, abs=1e-4)
    assert s["axes"]["f_x"]["nrmse"] == pytest.approx(0.7) and s["axes"]["yaw_rate"]["nrmse"] == 0.8
    assert s["axes"]["f_x"]["rmse"] == pytest.approx(0.07)
    assert s["shares"]["false_share"] == 0.01 and s["shares"]["spurious_share"] == 0.05
    # rms of the per-case rms 0.4 and 0.25: sqrt((0.16 + 0.0625) / 2) = 0.333542.
    assert s["stroke_use_peak"] == 0.8 and s["stroke_use_rms"] == pytest.approx(0.3335, abs=1e-4)
    assert s["acceleration_peak"] == pytest.approx(0.24) and s["angular_acceleration_peak"] == 0.02
    assert s["violations"] == 0 and s["stats"] is None
    p = comp["sets"]["mpc-preview"]
    assert p["violations"] == 1 and p["outside_samples"] == 7
    # Solver: sums, the median of the medians, the largest p99.
    assert p["stats"] == {"solves": 30, "fallbacks": 1, "solve_ms_median": 1.5, "solve_ms_p99": 4.0}
    out = {
        "results": results,
        "goals": {**bench.goals(results), "omct_sets": None},
        "skipped": {"mpc": {"500": 1}},
    }
    text = bench.side_by_side(out)
    assert "| ship | 2 | 0.709 |" in text and "| mpc-preview | 2 | 0.423 |" in text
    # Stroke rms: sqrt((0.51^2 + 0.45^2) / 2) = 0.4810.
    assert "| mpc-preview | 60.0 % | 1.0 % | 10.0 % | 5.0 % | 1.02 | 0.48 |" in text
    assert "1 (7)" in text and "30, 1, 1.50 / 4.00" in text
    assert "Skipped (the MPC runs at 100 Hz only): mpc at 500 Hz (1 case runs)" in text
    assert (
        "Goal 5 (MPC): best classical ship" in text
        and "mpc-preview: 0.423 (reduction 40.4 %, goal 40 %)" in text
    )
    assert text in bench.markdown(out)


def test_omct_of_the_optimal_set(bench):
    g = bench.omct_goal(100.0, "optimal")
    assert g["set"] == "optimal" and g["rate_hz"] == 100.0
    gains = [p["gain"] for p in g["roll->roll"]]
    # A sane roll->roll: the LQ roll channel renders the wave band's rotation nearly one to
    # one (0.91-1.05 measured; tests/tools/test_omctwashout.py checks it against the filter).
    assert len(gains) == 4 and all(0.85 < v < 1.15 for v in gains)
    assert bench.omct_rate("mpc", 500.0) == 100.0 and bench.omct_rate("optimal", 500.0) == 500.0
