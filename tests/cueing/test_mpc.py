"""The model-predictive washout: its prediction model, constraints, preview and fallback."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from scipy.signal import cont2discrete

from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.cueing.mpcmodel import POSE, CondensedModel, discretise, platform_model
from seacue.errors import ConfigError, SeacueError
from seacue.frames import G
from seacue.motion import PlatformPose, VehicleMotion
from seacue.platform.geometry import RigTable, StewartGeometry
from seacue.platform.kinematics import inverse_kinematics
from seacue.platform.workspace import Workspace
from seacue.tools.cases import case_motion, cueing_cases
from seacue.vestibular.models import CanalModel, OtolithModel
from seacue.vestibular.perception import perceived_error

DT = 0.01
REST = np.array([0.0, 0.0, -G])


def _case(name: str, duration_s: float) -> VehicleMotion:
    case = next(c for c in cueing_cases("all") if c.name == name)
    return case_motion(case, 1.0 / DT, duration_s)


@pytest.fixture(scope="module")
def sea() -> VehicleMotion:
    """40 s of a rough beam sea on the bulk carrier (a benchmark case, its first 40 s)."""
    return _case("bulk-160/rough/beam", 40.0)


def test_discretisation_is_the_zero_order_hold() -> None:
    a, b, _ = platform_model()
    ad, bd = discretise(a, b, 0.1)
    ref = cont2discrete((a, b, np.eye(a.shape[0]), np.zeros_like(b)), 0.1, method="zoh")
    # both are matrix exponentials of the same matrix: equal to rounding
    assert np.allclose(ad, ref[0], rtol=0, atol=1e-12)
    assert np.allclose(bd, ref[1], rtol=0, atol=1e-12)


def test_prediction_model_against_the_felt_motion_and_the_vestibular_models() -> None:
    """The linear model's perceived outputs against an independent computation: the poses it
    integrates, felt at the head by PlatformPose.felt_motion (exact rotations, numerical
    derivatives) and run through OtolithModel / CanalModel.perceived."""
    head = (0.0, 0.0, -1.0)
    a, b, c = platform_model(head)
    a1, b1 = discretise(a, b, DT)
    t = np.arange(0.0, 30.0, DT)
    # inputs whose velocities start at rest and stay bounded: v = A sin(w t), a = A w cos(w t),
    # the angles between 0 and 2 A / w = 1 deg
    om = np.array([0.9, 1.3, 0.7, 1.1, 0.6, 0.5])
    amp = np.array([0.2, 0.15, 0.1, *(om[3:] * np.radians(0.5))])
    u = amp * om * np.cos(np.outer(t, om))
    x = np.zeros(a.shape[0])
    poses, model_y = np.empty((t.size, 6)), np.empty((t.size, 6))
    for i in range(t.size):
        poses[i], model_y[i] = x[POSE], c @ x
        x = a1 @ x + b1 @ u[i]
    felt = PlatformPose(t, poses).felt_motion(head)
    y_f = OtolithModel().perceived(t, felt.f_body - REST)
    y_w = CanalModel().perceived(t, felt.omega_body)
    ref = np.hstack([y_f, y_w])
    keep = t > 2.0
    err = np.sqrt(np.mean((model_y[keep] - ref[keep]) ** 2, axis=0))
    scale = np.std(ref[keep], axis=0)
    # The model neglects second-order terms: with 1 deg angles and 0.2 m/s^2 horizontal
    # accelerations, the frame rotation of the acceleration and g (phi^2 + theta^2) / 2 are
    # ~3e-3 m/s^2, 1-1.5 % of the horizontal signals and 5 % of the smaller heave signal
    # (measured); the numerical derivatives of felt_motion add ~1e-4. Tolerances: 3 %, heave 8 %.
    tol = np.array([0.03, 0.03, 0.08, 0.03, 0.03, 0.03])
    assert np.all(err < tol * scale), (err / scale).round(4).tolist()


def test_a_held_tilt_is_felt_as_gravity() -> None:
    """Steady state: a pitch theta is felt as f_x = g theta, a roll phi as f_y = -g phi."""
    a, b, c = platform_model()
    x = np.zeros(a.shape[0])
    x[POSE[4]], x[POSE[3]] = 0.02, 0.01
    a1, _ = discretise(a, b, 1.0)
    for _ in range(200):
        x = a1 @ x
    y = c @ x
    assert y[0] == pytest.approx(G * 0.02, rel=1e-6)  # the otolith's DC gain is K
    assert y[1] == pytest.approx(-G * 0.01, rel=1e-6)


def test_condensed_prediction_equals_the_recursion() -> None:
    m = CondensedModel.build(DT, 0.1, 6, (0.0, 0.0, -1.0))
    rng = np.random.default_rng(1)
    x0 = rng.normal(size=27) * 0.01
    u = rng.normal(size=36)
    stacked = (m.s @ x0 + m.t_u @ u).reshape(6, 27)
    a, b, _ = platform_model()
    x = x0
    for k, h in enumerate(m.h):
        ak, bk = discretise(a, b, float(h))
        x = ak @ x + bk @ u[6 * k : 6 * k + 6]
        assert np.allclose(stacked[k], x, rtol=0, atol=1e-12)


def test_params_check_their_values() -> None:
    with pytest.raises(SeacueError, match="unknown mpc washout parameter"):
        MPCParams.from_dict({"horizon": 2.0})
    with pytest.raises(ConfigError, match="horizon_s"):
        MPCParams(horizon_s=0.0)
    with pytest.raises(SeacueError, match="step_s"):
        MPCParams(horizon_s=1.0, step_s=1.5)
    assert MPCParams.from_dict({"stroke_use_max": 0.5}).stroke_use_max == 0.5
    with pytest.raises(SeacueError, match="dt"):
        MPCWashout(None, 0.0)


def test_default_horizon_is_at_least_one_second() -> None:
    assert MPCWashout(None, DT).horizon_s >= 1.0


def _lengths_use(poses: np.ndarray, geometry: StewartGeometry) -> float:
    ws = Workspace(geometry)
    return float(np.max(ws.stroke_use(inverse_kinematics(geometry, poses))))


@pytest.mark.parametrize(
    "name",
    [
        "bulk-160/rough/beam",
        "bulk-160/zigzag-20",
        pytest.param("kvlcc2/rough/bow-quarter", marks=pytest.mark.soak),
        pytest.param("kvlcc2/turning-35", marks=pytest.mark.soak),
    ],
)
def test_constraints_hold_on_benchmark_cuts(name: str) -> None:
    """30 s cuts of benchmark cases (the roughest seas and manoeuvres; two in CI, the others
    in ``make soak``): the actuator lengths within the allowed stroke use, the pose,
    velocity and acceleration within their bounds."""
    motion = _case(name, 30.0)
    p = MPCParams(time_budget_s=10.0)  # no fallback on a loaded machine: the MPC's own output
    wo = MPCWashout(p, DT)
    poses = wo.run(motion.f_body, motion.omega_body, motion.euler, preview=True)
    assert wo.stats["fallbacks"] == 0
    use = _lengths_use(poses, wo.geometry)
    # the lengths are linearised about the last plan and constrained at the block ends: a
    # few thousandths of the stroke over the bound at most (measured 0.850 against 0.85 on
    # the rough beam sea)
    assert use <= p.stroke_use_max + 0.03, use
    lim = np.array([*p.position_limit, *np.radians(p.angle_limit_deg)])
    assert np.all(np.abs(poses) <= lim * 1.01)
    vel = np.diff(poses, axis=0) / DT
    vlim = np.array([*p.velocity_limit, *np.radians(p.angular_velocity_limit_deg)])
    assert np.all(np.abs(vel) <= vlim * 1.02)
    acc = np.diff(vel, axis=0) / DT
    alim = np.array([*p.accel_limit, *np.radians(p.angular_accel_limit_deg)])
    assert np.all(np.abs(acc) <= alim * 1.02)


def test_without_workspace_constraints_it_tracks_the_perceived_signal(sea: VehicleMotion) -> None:
    """A rig with a 5.8 m stroke, fast actuators and every bound far away: on the rough beam
    sea (preview given) the MPC tracks what the rider perceives in the vehicle nearly
    perfectly (the classical ship set on the default rig: nRMSE 0.60 0.66 0.97 0.08 0.07
    1.00)."""
    big = dataclasses.replace(
        RigTable(), stroke=(0.2, 6.0), home_height=3.0, max_velocity=10.0, max_acceleration=100.0
    ).geometry()
    p = MPCParams(
        position_limit=(10.0, 10.0, 10.0),
        velocity_limit=(10.0, 10.0, 10.0),
        accel_limit=(50.0, 50.0, 50.0),
        angle_limit_deg=(60.0, 60.0, 60.0),
        angular_velocity_limit_deg=(500.0, 500.0, 500.0),
        stroke_use_max=1.0,
        actuator_speed_use_max=1.0,
        error_weight=(1.0, 1.0, 1.0, 10.0, 10.0, 10.0),
        position_weight=(0.01, 0.01, 0.01),
        velocity_weight=(0.01, 0.01, 0.01),
        time_budget_s=10.0,
    )
    wo = MPCWashout(p, DT, geometry=big)
    poses = wo.run(sea.f_body, sea.omega_body, sea.euler, preview=True)
    rep = perceived_error(sea, PlatformPose(sea.t, poses), skip_s=10.0)
    nr = np.array([*rep.specific_force.nrmse, *rep.angular_velocity.nrmse], dtype=float)
    # what is left is the (light) washout, the terminal cost (the platform still returns to
    # neutral) and the small-angle model; measured 0.07 0.12 0.15 0.02 0.02 0.10
    assert np.all(nr < 0.2), nr.round(3).tolist()


def test_run_equals_stacked_steps(sea: VehicleMotion) -> None:
    n = 600
    f, w, e = sea.f_body[:n], sea.omega_body[:n], sea.euler[:n]
    wo = MPCWashout(MPCParams(time_budget_s=10.0), DT)
    ran = wo.run(f, w, e)
    wo.reset()
    stepped = np.array([wo.step(f[i], w[i], e[i]) for i in range(n)])
    # the same arithmetic in the same order, the solver warm-started alike
    assert np.allclose(ran, stepped, rtol=0, atol=1e-12)


def test_run_with_preview_equals_steps_given_the_future(sea: VehicleMotion) -> None:
    n = 300
    t, f, w, e = sea.t, sea.f_body, sea.omega_body, sea.euler
    wo = MPCWashout(MPCParams(time_budget_s=10.0), DT)
    ran = wo.run(f[: n + 400], w[: n + 400], e[: n + 400], preview=True)[:n]
    wo.reset()
    stepped = []
    for i in range(n):
        sl = slice(i, i + 200)
        prev = VehicleMotion(t[sl] - t[i], f[sl], w[sl], e[sl])
        stepped.append(wo.step(f[i], w[i], e[i], preview=prev))
    # interpolation on the index grid against the time grid: rounding only
    assert np.allclose(ran, np.array(stepped), rtol=0, atol=1e-9)


def test_preview_changes_the_cue(sea: VehicleMotion) -> None:
    n = 500
    wo = MPCWashout(MPCParams(time_budget_s=10.0), DT)
    held = wo.run(sea.f_body[:n], sea.omega_body[:n], sea.euler[:n])
    seen = wo.run(sea.f_body[:n], sea.omega_body[:n], sea.euler[:n], preview=True)
    assert np.max(np.abs(held - seen)) > 1e-3


def test_fallback_engages_on_a_solver_failure_without_a_step(sea: VehicleMotion) -> None:
    n = 1500
    f, w, e = sea.f_body[:n], sea.omega_body[:n], sea.euler[:n]
    wo = MPCWashout(MPCParams(time_budget_s=10.0), DT)
    clean = wo.run(f, w, e)
    wo.reset()
    out = []
    for i in range(n):
        if i == 800:
            wo.inject_failures = 100  # one second of failed solves
        out.append(wo.step(f[i], w[i], e[i]))
    poses = np.array(out)
    assert wo.stats["failures"] == 100
    assert wo.stats["fallbacks"] == 100
    # (the solver's hot start carries over between runs: rounding differences only)
    assert np.allclose(poses[:800], clean[:800], rtol=0, atol=1e-9)
    # no step: through the failure and the recovery every actuator moves at most what the
    # rig's speed allows in one sample (0.4 m/s x 10 ms = 4 mm), as in a normal run
    lengths = inverse_kinematics(wo.geometry, poses)
    per_sample = np.max(np.abs(np.diff(lengths, axis=0)))
    assert per_sample <= wo.geometry.max_velocity * DT, per_sample
    # and the MPC is back in charge afterwards
    assert np.max(np.abs(poses[-200:] - clean[-200:])) < 0.05


def test_overrun_counts_and_falls_back(sea: VehicleMotion) -> None:
    wo = MPCWashout(MPCParams(time_budget_s=1e-5), DT)  # every solve is late
    wo.run(sea.f_body[:50], sea.omega_body[:50], sea.euler[:50])
    assert wo.stats["overruns"] == 50
    assert wo.stats["fallbacks"] == 50


def test_construction_prints_nothing_on_stdout() -> None:
    code = (
        "import numpy as np; from seacue.cueing.mpc import MPCWashout; "
        "w = MPCWashout(None, 0.01); w.step(np.array([0.1, 0, -9.8]), np.zeros(3))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout == ""
