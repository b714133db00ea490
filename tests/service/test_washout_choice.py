"""The service runs the washout ``[washout] algorithm`` selects: the config's four washout
fields, the runner's washout and its preview from the source, the solver counters in the
summary (kept over resets), ``config check``, ``washout plot`` and the OMCT setup."""

import dataclasses
import json
import math

import numpy as np
import pytest

from seacue.cli import main
from seacue.cueing.choice import WashoutChoice
from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.compiled import CompiledWashout
from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.cueing.optimal import OptimalWashout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.errors import ConfigError
from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.service.checks import (
    cross_checks,
    mpc_actuator_speed,
    optimal_l1_gains,
    washout_bounds,
)
from seacue.service.config import EXAMPLE_CONFIG, ServiceConfig, load_config, parse_config
from seacue.service.runner import ServiceRunner

DT = 0.01


def test_the_config_holds_the_choice(tmp_path):
    cfg = parse_config(
        {"washout": {"algorithm": "mpc", "preset": "flight", "mpc": {"preview": True}}}
    )
    assert cfg.washout == CLASSICAL_PRESETS["flight"]  # still the classical set
    c = cfg.washout_choice
    assert c.algorithm == "mpc" and c.classical is cfg.washout and c.mpc.preview
    # Changing the classical set changes it for every algorithm (the fallback too).
    other = dataclasses.replace(cfg, washout=CLASSICAL_PRESETS["ship"])
    assert other.washout_choice.classical is CLASSICAL_PRESETS["ship"]
    assert other.washout_choice.algorithm == "mpc"
    back = ServiceConfig().with_washout(c)
    assert back.washout_choice == c
    with pytest.raises(ConfigError, match=r"washout\.algorithm: 'lqr' is not one of"):
        ServiceConfig(washout_algorithm="lqr")
    # The example's [washout] table, switched to each algorithm, parses.
    for algorithm in ("optimal", "mpc"):
        path = tmp_path / f"{algorithm}.toml"
        path.write_text(
            EXAMPLE_CONFIG.replace('algorithm = "classical"', f'algorithm = "{algorithm}"')
        )
        assert load_config(path).washout_algorithm == algorithm
    path = tmp_path / "bad.toml"
    path.write_text('[washout]\nalgorithm = "mpc"\n[washout.mpc]\nhorizn_s = 2.0\n')
    with pytest.raises(ConfigError) as exc:
        load_config(path)
    assert str(exc.value).startswith(f"{path}: washout.mpc: unknown mpc washout parameter(s)")


class WaveSource:
    """A source of a slow roll and surge; with ``predict`` when asked (the known future)."""

    name = "wave"
    finished = False

    def __init__(self, predicts=True, broken=False):
        self.t = 0.0
        self.calls = 0
        self.broken = broken
        if predicts:
            self.predict = self._predict

    @staticmethod
    def motion(t):
        t = np.asarray(t, dtype=np.float64)
        roll = 0.04 * np.sin(0.6 * t)
        f = np.column_stack([0.3 * np.sin(0.8 * t), -G * np.sin(roll), -G * np.cos(roll)])
        w = np.column_stack([0.024 * np.cos(0.6 * t), 0 * t, 0 * t])
        e = np.column_stack([roll, 0 * t, 0 * t])
        return f, w, e

    def start(self, now):
        pass

    def read(self, now):
        self.t = now
        f, w, e = self.motion([now])
        return f[0], w[0], e[0]

    def _predict(self, horizon_s, dt):
        self.calls += 1
        if self.broken:
            raise RuntimeError("no crystal ball")
        t = np.arange(0.0, horizon_s + dt, dt)
        f, w, e = self.motion(self.t + t)
        return VehicleMotion(t, f, w, e)

    def stats(self):
        return {}

    def close(self):
        pass


def _run(cfg, source, service_tools, ticks=500):
    link = service_tools.InProcessRig()
    runner = ServiceRunner(cfg, source=source, transport=link)
    runner.session.request_engage()
    for k in range(ticks):
        link.now = k * DT
        runner.tick(k * DT, k * DT)
    return runner


def _cfg(algorithm, **mpc):
    base = ServiceConfig()
    return dataclasses.replace(
        base,
        washout_algorithm=algorithm,
        washout_mpc=MPCParams(**mpc),
        engage=dataclasses.replace(base.engage, soft_start_s=0.5),
    )


def test_the_runner_builds_the_chosen_washout(service_tools):
    kinds = {"classical": (ClassicalWashout, CompiledWashout), "optimal": OptimalWashout}
    for algorithm, cls in kinds.items():
        with _run(_cfg(algorithm), WaveSource(), service_tools, ticks=300) as r:
            assert isinstance(r.washout, cls)
            assert r.phase == "running" and r.cue_gain == 1.0
            s = r.summary()["washout"]
            assert s["algorithm"] == algorithm and s["solver"] is None
            assert s["preview"] == {"asked": False, "given": 0, "missing": 0, "errors": 0}


def test_the_mpc_is_given_the_sources_preview_every_tick_it_steps(service_tools):
    src = WaveSource()
    with _run(_cfg("mpc", preview=True), src, service_tools) as r:
        assert isinstance(r.washout, MPCWashout) and r.phase == "running"
        s = r.summary()["washout"]
        solver = s["solver"]
        # One preview per washout step (the washout steps only once the cue blends in).
        assert s["preview"]["asked"] and s["preview"]["given"] == solver["solves"] > 300
        assert s["preview"]["missing"] == 0 and src.calls == solver["solves"]
        # No solver failure; a solve late on a loaded machine falls back (timing: not tested).
        assert solver["failures"] == 0 and solver["fallbacks"] == solver["overruns"]
        # The solve times: p50 <= p99 <= max, in ms, from the histogram (1 % bins).
        assert 0 < solver["solve_ms_p50"] <= solver["solve_ms_p99"] <= solver["solve_ms_max"]
        json.dumps(r.summary())


def test_no_preview_asked_none_given(service_tools):
    src = WaveSource()
    with _run(_cfg("mpc", preview=False), src, service_tools, ticks=200) as r:
        s = r.summary()["washout"]
        assert s["preview"]["asked"] is False and s["preview"]["given"] == 0 and src.calls == 0


def test_a_source_that_cannot_predict_or_fails_gives_no_preview(service_tools):
    with _run(_cfg("mpc", preview=True), WaveSource(predicts=False), service_tools, 200) as r:
        p = r.summary()["washout"]["preview"]
        assert p["given"] == 0 and p["missing"] == r.summary()["washout"]["solver"]["solves"] > 0
    with _run(_cfg("mpc", preview=True), WaveSource(broken=True), service_tools, 200) as r:
        p = r.summary()["washout"]["preview"]
        # A failing predict is counted, and the run goes on (a preview is optional).
        assert p["errors"] == p["missing"] > 0 and r.phase == "running"


def test_the_solver_counters_survive_the_reset_at_neutral(service_tools):
    link = service_tools.InProcessRig()
    cfg = _cfg("mpc")
    cfg = dataclasses.replace(cfg, source=dataclasses.replace(cfg.source, fade_s=0.2))
    with ServiceRunner(cfg, source=WaveSource(), transport=link) as r:
        r.session.request_engage()
        k = 0
        for _ in range(300):
            link.now = k * DT
            r.tick(k * DT, k * DT)
            k += 1
        before = r.washout.stats["solves"]
        assert before > 0
        r.cue_shaper.paused = True  # fade to neutral: the washout is reset there
        for _ in range(60):
            link.now = k * DT
            r.tick(k * DT, k * DT)
            k += 1
        assert r.cue_gain == 0.0 and r.washout.stats["solves"] == 0  # reset
        assert r.summary()["washout"]["solver"]["solves"] >= before  # but counted


def test_the_run_totals_add_the_washouts_counters_and_read_percentiles_within_one_percent():
    from seacue.service.runstats import WashoutRunStats

    rng = np.random.default_rng(3)
    a = rng.lognormal(np.log(2e-3), 0.5, 4000)
    b = rng.lognormal(np.log(1e-3), 0.3, 3000)
    tot = WashoutRunStats()
    assert tot.total(None) is None  # a washout without counters
    tot.absorb({"solves": a.size, "fallbacks": 2, "overruns": 2, "solve_s": list(a)})
    out = tot.total({"solves": b.size, "failures": 1, "violation_max": 0.5, "solve_s": list(b)})
    assert out["solves"] == a.size + b.size and out["fallbacks"] == 2 and out["failures"] == 1
    assert out["violation_max"] == 0.5
    both = np.concatenate([a, b]) * 1e3
    # 1 % bins: the percentile read from the histogram is within 1 % of the exact one.
    assert out["solve_ms_p50"] == pytest.approx(np.percentile(both, 50), rel=0.01)
    assert out["solve_ms_p99"] == pytest.approx(np.percentile(both, 99), rel=0.01)
    assert out["solve_ms_max"] == pytest.approx(both.max(), rel=1e-3)


def test_bounds_and_checks_of_each_washout():
    cfg = ServiceConfig()
    classical, _ = washout_bounds(cfg.washout)
    mpc = MPCParams()
    b, why = washout_bounds(WashoutChoice("mpc", mpc=mpc))
    # The MPC's own constraints, or the fallback's bound where that is larger.
    for i in range(3):
        assert b[i] == max(mpc.position_limit[i], classical[i])
    assert b[5] == max(math.radians(mpc.angle_limit_deg[2]), classical[5])
    assert why[0] == "washout.mpc.position_limit"  # 0.25 m > the ship set's 0.2 m
    assert "(the fallback" in why[3]
    # The optimal washout: a linear filter; no bound without an input bound; with the
    # plausibility ranges, its L1 gain times the largest input.
    b, why = washout_bounds(WashoutChoice("optimal"))
    assert b == [math.inf] * 6 and "no bound" in why[0]
    pl = cfg.source.plausible
    b, _ = washout_bounds(WashoutChoice("optimal"), DT, pl)
    gains = optimal_l1_gains(WashoutChoice().optimal, DT)
    umax = [pl.f_max_mps2, pl.f_max_mps2, pl.f_max_mps2 + G, *[pl.omega_max_rad_s] * 3]
    np.testing.assert_allclose(b, gains @ np.array(umax))
    # The L1 gain is at least the steady-state gain of each entry (|H(1)|: a constant input).
    from seacue.cueing.optimal import OptimalWashout as OW

    wo = OW(None, DT)
    h1 = wo.c_d @ np.linalg.solve(np.eye(wo.a_d.shape[0]) - wo.a_d, wo.b_d) + wo.d_d
    assert np.all(gains >= np.abs(h1) - 1e-9)
    # A preview asked of a source that cannot predict is a warning.
    udp = dataclasses.replace(
        _cfg("mpc", preview=True), source=dataclasses.replace(cfg.source, kind="udp")
    )
    found = [f for f in cross_checks(udp) if "washout.mpc.preview" in f.keys]
    assert len(found) == 1 and found[0].level == "warning"
    assert not [f for f in cross_checks(_cfg("mpc", preview=True)) if "preview" in f.message]


def test_the_mpcs_velocity_box_against_the_rigs_actuator_speed():
    from seacue.platform.kinematics import inverse_kinematics

    cfg = _cfg("mpc")
    v = mpc_actuator_speed(cfg)
    # Against finite differences of the inverse kinematics at neutral along the box's worst
    # corner (the signs of the fastest leg's Jacobian row), to first order.
    p = cfg.washout_mpc
    vmax = np.array([*p.velocity_limit, *np.radians(p.angular_velocity_limit_deg)])
    g = cfg.geometry
    h = 1e-6
    legs = []
    for sign in np.array(np.meshgrid(*[[-1.0, 1.0]] * 6)).reshape(6, -1).T:
        dl = (inverse_kinematics(g, sign * vmax * h) - inverse_kinematics(g, np.zeros(6))) / h
        legs.append(np.max(np.abs(dl)))
    assert v == pytest.approx(max(legs), rel=1e-4)
    found = [f for f in cross_checks(cfg) if "rig.max_velocity" in f.keys]
    assert v > g.max_velocity and len(found) == 1 and found[0].level == "warning"
    slow = dataclasses.replace(
        cfg, washout_mpc=MPCParams(velocity_limit=0.02, angular_velocity_limit_deg=1.0)
    )
    assert not [f for f in cross_checks(slow) if "rig.max_velocity" in f.keys]


def test_config_check_reports_the_algorithm(tmp_path, capsys):
    path = tmp_path / "c.toml"
    path.write_text(EXAMPLE_CONFIG.replace('algorithm = "classical"', 'algorithm = "mpc"'))
    assert main(["config", "check", str(path), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["washout_algorithm"] == "mpc" and res["washout"] == "mpc (fallback ship)"


@pytest.mark.parametrize("algorithm", ["optimal", "mpc"])
def test_washout_plot_of_each_algorithm(tmp_path, capsys, algorithm):
    pytest.importorskip("matplotlib")
    args = ["washout", "plot", "--algorithm", algorithm, "--rate", "25", "--duration", "6"]
    assert main([*args, "--out", str(tmp_path), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["algorithm"] == algorithm and res["step_duration_s"] == 6.0
    names = sorted(p.rsplit("/", 1)[-1] for p in res["files"])
    for p in res["files"]:
        with open(p, "rb") as fh:
            assert fh.read(4) == b"\x89PNG"
    if algorithm == "optimal":
        assert names == ["bode.png", "steps.png", "vestibular.png"]
        assert res["kind"] == "linear" and res["frequency_response"] is None
        yaw = res["at_10s_period"]["angular rate -> angle"]["r -> yaw"]
        # Against the state space evaluated here on its own (z = e^{j w dt}).
        wo = OptimalWashout(None, 1 / 25)
        z = np.exp(1j * 2 * math.pi / 10 * wo.dt)
        h = wo.c_d @ np.linalg.solve(z * np.eye(wo.a_d.shape[0]) - wo.a_d, wo.b_d) + wo.d_d
        assert yaw["gain"] == pytest.approx(abs(h[5, 5]), rel=1e-9)
    else:
        assert names == ["steps.png", "vestibular.png"]  # no Bode: no frequency response
        assert res["kind"] == "nonlinear" and "no frequency response" in res["frequency_response"]
        assert res["at_10s_period"] == {}


def test_omct_runs_the_configs_washout(tmp_path):
    from seacue.tools.omct import load_omct_setup, run_point

    path = tmp_path / "o.toml"
    path.write_text('[washout]\nalgorithm = "optimal"\n[washout.optimal]\naccel_weight = 0.2\n')
    setup = load_omct_setup(path)
    assert setup.preset == "optimal+overrides" and setup.washout is not None
    wo = setup.washout(0.01)
    assert isinstance(wo, OptimalWashout) and wo.params.accel_weight == (0.2, 0.2, 0.2)
    pt = run_point(setup, "roll", 1.0)
    assert 0.1 < pt["outputs"]["roll->roll"]["gain"] < 2.0
    # --preset replaces the config's washout by a classical preset.
    setup = load_omct_setup(path, "flight")
    assert setup.washout is None and setup.params == CLASSICAL_PRESETS["flight"]
    path.write_text('[washout]\nalgorithm = "mpc"\npreset = "flight"\n')
    setup = load_omct_setup(path)
    assert setup.preset == "mpc (fallback flight)"
    wo = setup.washout(0.01)
    assert isinstance(wo, MPCWashout) and wo.fallback.params == CLASSICAL_PRESETS["flight"]
