"""to_vehicle_motion: mounting and accelerometer sign (a level sensor at rest gives
f = (0, 0, -9.80665) in FRD), attitude conversion against a forward model, resampling against
analytic signals with explicit error bounds, NaN gaps, the real-vessel cut with specific force
synthesised from attitude and speed, and attitude integrated from rates."""

import math
from pathlib import Path

import numpy as np
import pytest

from seacue.errors import MotionDataError
from seacue.frames import euler_to_matrix
from seacue.imu import ImuLog, Mounting, read_imu_log, to_vehicle_motion
from seacue.imu.motion import (
    axis_matrix,
    resample_uniform,
    to_vehicle_motion_with_report,
    world_matrix,
)
from seacue.motion import VehicleMotion

DATA = Path(__file__).resolve().parents[1] / "data"
G = 9.80665


def make_log(t, acc=None, gyro=None, euler=None, frame="NWU", **kw):
    n = len(t)
    nan = np.full((n, 3), np.nan)
    return ImuLog(
        np.asarray(t, dtype=float),
        nan if acc is None else acc,
        nan if gyro is None else gyro,
        nan if euler is None else euler,
        "test",
        "synthetic",
        attitude_frame=frame,
        **kw,
    )


def test_level_sensor_at_rest_gives_seacue_specific_force():
    # A Witmotion-style sensor (x forward, y left, z up) at rest reads +1 g on z: specific
    # force, +g upward. In FRD (z down) that is (0, 0, -g), seacue's convention.
    t = np.arange(50) * 0.01
    acc = np.tile([0.0, 0.0, G], (50, 1))
    log = make_log(t, acc, np.zeros((50, 3)), np.zeros((50, 3)))
    vm, rep = to_vehicle_motion_with_report(log, mounting="FLU")
    np.testing.assert_allclose(vm.f_body, np.tile([0.0, 0.0, -G], (50, 1)), rtol=0, atol=1e-15)
    np.testing.assert_allclose(vm.euler, 0.0, atol=1e-15)
    assert rep["gravity_cosine"] == pytest.approx(1.0, abs=1e-12)
    # the same sensor mounted FRD-aligned would read -1 g on its z (down) axis
    log2 = make_log(t, -acc, np.zeros((50, 3)), np.zeros((50, 3)), frame="NED")
    np.testing.assert_allclose(to_vehicle_motion(log2, mounting="FRD").f_body[:, 2], -G)


def test_one_return_type_and_the_deprecated_report_flag():
    # to_vehicle_motion returns the motion only; the report comes from its sibling, and the
    # old return_report=True still gives (motion, report) with a DeprecationWarning.
    t = np.arange(50) * 0.01
    log = make_log(t, np.tile([0.0, 0.0, G], (50, 1)), np.zeros((50, 3)), np.zeros((50, 3)))
    vm = to_vehicle_motion(log, mounting="FLU")
    vm2, rep = to_vehicle_motion_with_report(log, mounting="FLU")
    assert isinstance(vm, VehicleMotion) and isinstance(rep, dict)
    with pytest.warns(DeprecationWarning, match=r"to_vehicle_motion_with_report"):
        vm3, rep3 = to_vehicle_motion(log, mounting="FLU", return_report=True)
    for other in (vm2, vm3):
        for name in ("t", "f_body", "omega_body", "euler"):
            np.testing.assert_array_equal(getattr(other, name), getattr(vm, name))
    assert rep3 == rep and rep["samples_out"] == 50 and rep["rate_hz"] == pytest.approx(100.0)


def test_acc_sign_for_sensors_reporting_gravity_direction():
    # iOS-style output: -1 g on the up axis at rest. acc_sign=-1 makes it specific force;
    # leaving it at +1 gives a force against gravity, which warns.
    t = np.arange(20) * 0.05
    acc = np.tile([0.0, 0.0, -G], (20, 1))
    log = make_log(t, acc, np.zeros((20, 3)), np.zeros((20, 3)))
    vm = to_vehicle_motion(log, mounting="FLU", acc_sign=-1.0)
    np.testing.assert_allclose(vm.f_body[:, 2], -G, rtol=0, atol=1e-15)
    against = r"against gravity.*mean cosine -1.00.*acc_sign"
    for convert in (to_vehicle_motion, to_vehicle_motion_with_report):
        with pytest.warns(UserWarning, match=against) as rec:
            convert(log, mounting="FLU")
        assert rec[0].filename == __file__  # the warning points at the caller
    with pytest.raises(MotionDataError, match="acc_sign must be"):
        to_vehicle_motion(log, mounting="FLU", acc_sign=2.0)


def test_axis_maps():
    np.testing.assert_array_equal(axis_matrix("FLU"), np.diag([1.0, -1.0, -1.0]))
    np.testing.assert_array_equal(axis_matrix("frd"), np.eye(3))
    # phone flat, top to the bow: sensor x (right) -> body y, y (top) -> body x, z (out) -> up
    np.testing.assert_array_equal(axis_matrix("RFU"), [[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    np.testing.assert_array_equal(world_matrix("ENU"), [[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    with pytest.raises(MotionDataError, match=r"mounting axes 'FFD' repeats an axis"):
        axis_matrix("FFD")
    with pytest.raises(MotionDataError, match=r"mounting axes 'FLD' is left-handed"):
        axis_matrix("FLD")
    with pytest.raises(MotionDataError, match=r"three of the letters FBRLDU.*'XYZ'"):
        axis_matrix("XYZ")


def test_flu_to_frd_keeps_roll_and_negates_pitch_and_yaw():
    t = np.arange(3) * 0.1
    e = np.tile(np.radians([10.0, 5.0, 30.0]), (3, 1))
    log = make_log(t, np.tile([0, 0, G], (3, 1)), np.tile([0.1, 0.2, 0.3], (3, 1)), e)
    vm = to_vehicle_motion(log, mounting="FLU", specific_force="gravity")
    np.testing.assert_allclose(vm.euler, np.tile(np.radians([10.0, -5.0, -30.0]), (3, 1)),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(vm.omega_body, np.tile([0.1, -0.2, -0.3], (3, 1)), atol=1e-15)


@pytest.mark.parametrize(
    "mounting",
    ["FLU", "RFU", "LBU", Mounting("FLU", (0.02, -0.03, 0.5)), (0.3, -0.2, 1.0)],
)
def test_round_trip_through_a_forward_sensor_model(mounting):
    # Forward model: a vehicle with known f, omega and attitude; the sensor reports
    # acc = M^T f, gyro = M^T omega and attitude R_s = C^T R M relative to NWU.
    rng = np.random.default_rng(1)
    n = 40
    t = np.arange(n) * 0.1
    e_body = np.column_stack(
        [0.1 * np.sin(t), 0.05 * np.cos(0.7 * t), 0.3 + 0.02 * t]
    )  # roll, pitch, yaw [rad]
    f_body = rng.normal(0.0, 0.5, (n, 3)) + np.array([0.0, 0.0, -G])
    w_body = rng.normal(0.0, 0.1, (n, 3))
    if isinstance(mounting, str):
        m = axis_matrix(mounting)
    elif isinstance(mounting, Mounting):
        m = mounting.matrix
    else:
        m = euler_to_matrix(np.array(mounting))
    c = world_matrix("NWU")
    r_s = c.T @ euler_to_matrix(e_body) @ m
    from seacue.frames import euler_from_matrix

    log = make_log(t, f_body @ m, w_body @ m, euler_from_matrix(r_s))  # rows: M^T v
    vm = to_vehicle_motion(log, mounting=mounting)
    # float64 rotations composed three times: a few ulp
    np.testing.assert_allclose(vm.f_body, f_body, rtol=0, atol=1e-12)
    np.testing.assert_allclose(vm.omega_body, w_body, rtol=0, atol=1e-14)
    np.testing.assert_allclose(vm.euler, e_body, rtol=0, atol=1e-12)


def test_mounting_misalignment_yaw():
    # sensor frame turned 90 deg to starboard: its x axis is the body's y axis
    t = np.arange(3) * 0.1
    log = make_log(t, np.tile([0, 0, -G], (3, 1)), np.tile([1.0, 0, 0], (3, 1)), np.zeros((3, 3)),
                   frame="NED")  # fmt: skip
    vm = to_vehicle_motion(log, mounting=Mounting("FRD", (0.0, 0.0, math.pi / 2)))
    np.testing.assert_allclose(vm.omega_body, np.tile([0.0, 1.0, 0.0], (3, 1)), atol=1e-15)
    with pytest.raises(MotionDataError, match="mounting must be an axis map"):
        to_vehicle_motion(log, mounting=(1.0, 2.0))


# --- resampling -------------------------------------------------------------------------------


def test_resampling_against_an_analytic_signal():
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.08, 0.12, 200))  # jittered 10 Hz
    w = 2 * np.pi * 0.5
    x = np.column_stack([np.sin(w * t), np.cos(w * t)])
    tn, xn = resample_uniform(t, x, 50.0)
    np.testing.assert_allclose(np.diff(tn), 0.02, rtol=0, atol=1e-12)
    # linear interpolation error bound: max|x''| h^2 / 8 with h the largest source step
    bound = w**2 * np.diff(t).max() ** 2 / 8
    err = np.abs(xn - np.column_stack([np.sin(w * tn), np.cos(w * tn)])).max()
    assert err <= bound and bound < 0.02


def test_downsampling_removes_what_would_alias():
    t = np.arange(4000) / 200.0  # 20 s at 200 Hz
    slow = np.sin(2 * np.pi * 1.0 * t)
    x = slow + 0.5 * np.sin(2 * np.pi * 35.0 * t)  # 35 Hz folds to 5 Hz at 20 Hz
    tn, xn = resample_uniform(t, x, 20.0)
    ref = np.sin(2 * np.pi * 1.0 * tn)
    inner = slice(20, -20)  # sosfiltfilt edge transients, 1 s at each end
    # 4th-order Butterworth at 8 Hz, applied twice: 35 Hz down by (35/8)^8 ~ 1.3e5; 1 Hz
    # passes with a gain of 1 - 3e-8; the linear interpolation onto 20 Hz adds nothing
    # (the grid is a subset of the source grid)
    np.testing.assert_allclose(xn[inner], ref[inner], rtol=0, atol=1e-4)
    _, raw = resample_uniform(t, x, 20.0, anti_alias=False)
    assert np.abs(raw[inner] - ref[inner]).max() > 0.1  # without it, the 35 Hz aliases


# --- gaps -------------------------------------------------------------------------------------


def ramp_log(n=50, dt=0.1):
    t = np.arange(n) * dt
    gyro = np.column_stack([0.01 * t, np.zeros(n), np.zeros(n)])
    return t, gyro


def test_short_gaps_are_interpolated_and_counted():
    t, gyro = ramp_log()
    gyro[10:13] = np.nan  # 3 samples: 0.4 s between the valid neighbours
    gyro[30, 1] = np.nan
    log = make_log(t, np.tile([0, 0, G], (50, 1)), gyro, np.zeros((50, 3)))
    vm, rep = to_vehicle_motion_with_report(log, mounting="FLU", max_gap_s=0.5)
    assert rep["gaps_filled"]["gyro"] == 2 and rep["samples_filled"]["gyro"] == 4
    np.testing.assert_allclose(vm.omega_body[:, 0], 0.01 * vm.t, rtol=0, atol=1e-15)


def test_long_gap_raises_with_its_time_range():
    t, gyro = ramp_log()
    gyro[10:20] = np.nan
    log = make_log(t, np.tile([0, 0, G], (50, 1)), gyro, np.zeros((50, 3)))
    with pytest.raises(
        MotionDataError,
        match=r"synthetic: gyro is missing for 1.100 s, from t = 0.900 s to 2.000 s "
        r"\(max_gap_s = 0.5 s\)",
    ):
        to_vehicle_motion(log, mounting="FLU")
    # cutting the log around it works
    vm = to_vehicle_motion(log, mounting="FLU", t_start=2.0)
    assert vm.t[0] == pytest.approx(2.0)


def test_missing_rows_raise_and_edges_are_trimmed():
    t, gyro = ramp_log()
    t = np.concatenate([t[:20], t[20:] + 2.0])
    log = make_log(t, np.tile([0, 0, G], (50, 1)), gyro, np.zeros((50, 3)))
    with pytest.raises(MotionDataError, match=r"no samples for 2.100 s, from t = 1.900 s"):
        to_vehicle_motion(log, mounting="FLU")
    t, gyro = ramp_log()
    acc = np.tile([0, 0, G], (50, 1))
    acc[:2] = np.nan  # a Witmotion log that starts mid-burst
    log = make_log(t, acc, gyro, np.zeros((50, 3)))
    vm, rep = to_vehicle_motion_with_report(log, mounting="FLU")
    assert rep["trimmed_start_s"] == pytest.approx(0.2) and vm.t[0] == pytest.approx(0.2)


# --- the real-vessel cut ----------------------------------------------------------------------


def test_real_vessel_cut_needs_an_explicit_choice():
    log = read_imu_log(DATA / "canboat_furuno-130842_cut.csv")
    with pytest.raises(MotionDataError, match=r"no accelerations.*specific_force='gravity'"):
        to_vehicle_motion(log, mounting="FRD")


def test_real_vessel_cut_converted_with_gravity_and_centripetal_terms():
    log = read_imu_log(DATA / "canboat_furuno-130842_cut.csv")
    grav, rep = to_vehicle_motion_with_report(
        log, mounting="FRD", specific_force="gravity", rate_hz=10.0
    )
    assert rep["samples_in"] == 301 and len(grav) >= 290
    np.testing.assert_allclose(np.diff(grav.t), 0.1, rtol=0, atol=1e-12)  # uniform grid
    # gravity only: |f| = g and f = g (sin pitch, -cos pitch sin roll, -cos pitch cos roll)
    np.testing.assert_allclose(np.linalg.norm(grav.f_body, axis=1), G, rtol=1e-14)
    r, p = grav.euler[:, 0], grav.euler[:, 1]
    np.testing.assert_allclose(grav.f_body[:, 1], -G * np.cos(p) * np.sin(r), rtol=1e-12)
    cent = to_vehicle_motion(log, mounting="FRD", specific_force="gravity+centripetal",
                             rate_hz=10.0)  # fmt: skip
    # the centripetal term in body axes is R^T Rz(yaw) (0, a, 0) = (0, a cos roll, -a sin roll)
    # with a = U dpsi/dt and dpsi/dt = (sin roll q + cos roll r) / cos pitch
    q, rr = cent.omega_body[:, 1], cent.omega_body[:, 2]
    u = np.interp(cent.t, log.t, log.speed)
    a = u * (np.sin(r) * q + np.cos(r) * rr) / np.cos(p)
    diff = cent.f_body - grav.f_body
    np.testing.assert_allclose(diff[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(diff[:, 1], a * np.cos(r), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(diff[:, 2], -a * np.sin(r), rtol=1e-9, atol=1e-12)
    # a steady port turn: about 2.4 m/s * -0.126 rad/s = -0.3 m/s^2 toward port
    assert np.mean(a) == pytest.approx(-0.30, abs=0.03)


# --- attitude from rates ----------------------------------------------------------------------


def test_attitude_integrated_from_rates():
    n = 201
    t = np.arange(n) * 0.05
    roll0 = 0.1
    f = np.tile([0.0, -G * math.sin(roll0), -G * math.cos(roll0)], (n, 1))  # FRD sensor
    log = make_log(t, f, np.zeros((n, 3)), None, frame="NED")
    with pytest.raises(MotionDataError, match=r"no attitude.*attitude='integrate'"):
        to_vehicle_motion(log, mounting="FRD")
    vm = to_vehicle_motion(log, mounting="FRD", attitude="integrate")
    np.testing.assert_allclose(vm.euler, np.tile([roll0, 0, 0], (n, 1)), atol=1e-15)
    # level, constant yaw rate: Heun's method integrates it exactly (rounding only)
    level = make_log(t, np.tile([0, 0, -G], (n, 1)), np.tile([0, 0, 0.1], (n, 1)), None,
                     frame="NED")  # fmt: skip
    vm = to_vehicle_motion(level, mounting="FRD", attitude="integrate")
    np.testing.assert_allclose(vm.euler[:, 2], 0.1 * t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(vm.euler[:, :2], 0.0, atol=1e-15)


def test_bad_options_raise():
    t, gyro = ramp_log()
    log = make_log(t, np.tile([0, 0, G], (50, 1)), gyro, np.zeros((50, 3)))
    with pytest.raises(MotionDataError, match="specific_force must be one of measured"):
        to_vehicle_motion(log, mounting="FLU", specific_force="magic")
    with pytest.raises(MotionDataError, match=r"needs a speed series.*use 'gravity'"):
        to_vehicle_motion(log, mounting="FLU", specific_force="gravity+centripetal")
    with pytest.raises(TypeError):
        to_vehicle_motion(log)  # mounting is required  # type: ignore[call-arg]


def test_real_vessel_cut_runs_through_the_classical_washout():
    # the converted capture is what the washout takes: uniform grid, FRD, f = (0, 0, -g)-like
    from seacue.cueing import ClassicalWashout

    log = read_imu_log(DATA / "canboat_furuno-130842_cut.csv")
    vm = to_vehicle_motion(log, mounting="FRD", specific_force="gravity+centripetal")
    pose = ClassicalWashout(None, vm.dt).run(vm.f_body, vm.omega_body, euler=vm.euler)
    assert pose.shape == (len(vm), 6) and np.isfinite(pose).all()
    # the ship heels about 4.6 deg in this turn; the default set's attitude channel reproduces
    # roll one to one, washed out over 50 s, so after 30 s the platform shows most of it on the
    # same side (4.0 deg when this was written); a wrong roll sign would give the opposite
    ratio = np.mean(pose[-50:, 3]) / np.mean(vm.euler[-50:, 0])
    assert 0.5 < ratio < 1.2
