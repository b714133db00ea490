"""Text IMU logs: each format from a small hand-written sample in tests/data (headers as the
REFERENCE names them), decimal commas, several interleaved Witmotion devices, Xsens NaN cells,
the real-vessel cut, format detection and errors that name file, line and column."""

import math
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest

from seacue.errors import MotionDataError
from seacue.imu import read_imu_log
from seacue.imu.readers import FORMATS, detect_format, imu_info
from seacue.motion import VehicleMotion

DATA = Path(__file__).resolve().parents[1] / "data"
G = 9.80665
D = math.pi / 180.0


@pytest.mark.parametrize(
    ("name", "fmt"),
    [
        ("witmotion_pc.txt", "witmotion-txt"),
        ("witmotion_pc_comma.txt", "witmotion-txt"),
        ("witmotion_sdk.txt", "witmotion-sdk"),
        ("witmotion_app.csv", "witmotion-csv"),
        ("phyphox_raw.csv", "phyphox"),
        ("phyphox_semicolon.csv", "phyphox"),
        ("xsens_export.txt", "xsens"),
        ("canboat_furuno-130842_cut.csv", "canboat-csv"),
    ],
)
def test_detect_format(name, fmt):
    assert detect_format(DATA / name) == fmt


@pytest.mark.parametrize("name", ["witmotion_pc.txt", "witmotion_pc_comma.txt"])
def test_witmotion_pc_log_with_dot_and_decimal_comma(name):
    log = read_imu_log(DATA / name)
    assert log.format == "witmotion-txt" and len(log) == 6
    # values are written with 3-4 decimals and read exactly; only the unit factor rounds
    np.testing.assert_allclose(log.acc[0], np.array([0.01, -0.02, 1.0]) * G, rtol=1e-15)
    np.testing.assert_allclose(log.gyro[:, 0], np.radians(1.5 + np.arange(6)), rtol=1e-15)
    np.testing.assert_allclose(log.euler[3], np.radians([2.5, -1.25, 91.5]), rtol=1e-15)
    # ChipTime with millisecond resolution, including the decimal-comma seconds
    np.testing.assert_allclose(log.t, np.arange(6) * 0.1, atol=1e-9)
    assert log.start_time == datetime(2024, 5, 6, 12, 30, 0)
    assert log.stats["time_source"] == "ChipTime" and log.stats["delimiter"] == "tab"
    np.testing.assert_array_equal(log.extra["quat"][0], [1.0, 0.0, 0.0, 0.0])


def test_witmotion_sdk_recorder():
    log = read_imu_log(DATA / "witmotion_sdk.txt")
    assert log.format == "witmotion-sdk" and len(log) == 5
    np.testing.assert_allclose(log.acc[:, 2], -G, rtol=1e-15)  # upside down: az = -1 g
    np.testing.assert_allclose(log.gyro[:, 1], np.radians(10.0 * np.arange(5)), rtol=1e-15)
    np.testing.assert_allclose(log.euler[0], [math.pi, 0.0, -math.pi / 4], rtol=1e-15)
    np.testing.assert_allclose(log.t, np.arange(5) * 0.05, atol=1e-9)
    np.testing.assert_array_equal(log.extra["quat"][0], [0.0, 1.0, 0.0, 0.0])  # q1..q4


def test_witmotion_app_csv_several_devices():
    p = DATA / "witmotion_app.csv"
    with pytest.raises(
        MotionDataError,
        match=r"witmotion_app.csv: 2 devices are interleaved in this file "
        r"\(WT901BLE67\(e1:2f:3a:44:55:01\), WT901BLE67\(e1:2f:3a:44:55:02\)\); choose one "
        r"with device=NAME",
    ):
        read_imu_log(p)
    log = read_imu_log(p, device="WT901BLE67(e1:2f:3a:44:55:02)")
    assert log.device == "WT901BLE67(e1:2f:3a:44:55:02)" and len(log) == 4
    np.testing.assert_allclose(log.acc[:, 2], 2.0 * G, rtol=1e-15)
    np.testing.assert_allclose(log.gyro[:, 0], np.radians(10.0), rtol=1e-15)  # (°/s)
    np.testing.assert_allclose(log.euler[0], np.radians([10.0, 0.0, 30.0]), rtol=1e-15)
    np.testing.assert_allclose(log.t, np.arange(4) * 0.02, atol=1e-9)  # Chip Time
    first = read_imu_log(p, device=":01")  # a unique part of a name is enough
    np.testing.assert_allclose(first.acc[:, 2], G, rtol=1e-15)
    with pytest.raises(MotionDataError, match=r"device 'WT901' matches several device"):
        read_imu_log(p, device="WT901")
    with pytest.raises(MotionDataError, match=r"device 'nope' matches no device.*55:01"):
        read_imu_log(p, device="nope")


def test_phyphox_comma_export():
    log = read_imu_log(DATA / "phyphox_raw.csv")
    assert log.format == "phyphox" and len(log) == 5
    np.testing.assert_allclose(log.acc[0], [0.01, -0.02, 9.81], rtol=1e-15)
    np.testing.assert_allclose(log.t, np.arange(5) * 0.01, rtol=0, atol=1e-15)
    assert log.has_acc and not log.has_gyro and not log.has_euler
    assert np.isnan(log.gyro).all() and np.isnan(log.euler).all()  # NaN, never zeros


def test_phyphox_semicolon_decimal_comma_with_gyroscope():
    log = read_imu_log(DATA / "phyphox_semicolon.csv")
    assert log.stats["delimiter"] == "semicolon"
    np.testing.assert_allclose(log.acc[2], [0.1, 0.0, 9.80665], rtol=1e-15)
    np.testing.assert_allclose(log.gyro[:, 2], 0.2 * np.arange(5), rtol=1e-15)


def test_phyphox_linear_acceleration_is_not_specific_force(tmp_path):
    p = tmp_path / "Raw Data.csv"
    p.write_text(
        '"Time (s)","Linear Acceleration x (m/s^2)","Linear Acceleration y (m/s^2)",'
        '"Linear Acceleration z (m/s^2)"\n0,0.1,0,0\n0.01,0.2,0,0\n'
    )
    log = read_imu_log(p)
    assert not log.has_acc  # gravity removed: kept apart, never passed off as specific force
    np.testing.assert_array_equal(log.extra["linear_acc"][:, 0], [0.1, 0.2])


def test_xsens_export_with_nan_and_counter_wrap():
    log = read_imu_log(DATA / "xsens_export.txt")
    assert log.format == "xsens" and log.device == "00B42D4F" and log.attitude_frame == "ENU"
    # SampleTimeFine wraps past 2^32 between rows 1 and 2; ticks are 1e-4 s
    np.testing.assert_allclose(log.t, np.arange(6) * 0.01, atol=1e-12)
    assert np.isnan(log.acc[2]).all() and np.isfinite(np.delete(log.acc, 2, axis=0)).all()
    assert np.isnan(log.euler[3, 0]) and np.isfinite(log.euler[3, 1:]).all()
    np.testing.assert_allclose(log.acc[0], [0.012, -0.034, 9.978], rtol=1e-15)  # m/s^2
    np.testing.assert_allclose(log.euler[0], np.radians([1.5, -2.0, 45.0]), rtol=1e-15)
    info = imu_info(log)
    assert info["nan_counts"] == {"acc": 3, "gyro": 0, "euler": 1}


def test_xsens_without_time_needs_a_rate(tmp_path):
    p = tmp_path / "mt.txt"
    p.write_text("// MT Manager version: 4\nAcc_X\tAcc_Y\tAcc_Z\n0\t0\t9.8\n0\t0\t9.8\n")
    with pytest.raises(MotionDataError, match="no SampleTimeFine column and no update rate"):
        read_imu_log(p)
    np.testing.assert_allclose(read_imu_log(p, rate_hz=400.0).t, [0.0, 0.0025], rtol=1e-15)


def test_real_vessel_cut_reads_without_accelerations():
    log = read_imu_log(DATA / "canboat_furuno-130842_cut.csv")
    assert log.format == "canboat-csv" and len(log) == 301
    assert log.has_acc is False and np.isnan(log.acc).all()  # said so, never zeros
    assert log.has_gyro and log.has_euler and log.attitude_frame == "NED"
    assert 9.5 < log.rate_hz < 10.5
    # a steady port turn at about 7 deg/s and 2.4 m/s (values of the capture itself)
    assert np.degrees(np.mean(log.gyro[:, 2])) == pytest.approx(-7.2, abs=0.3)
    assert np.mean(log.speed) == pytest.approx(2.4, abs=0.1)
    assert log.start_time is not None and log.start_time.year == 2026


def test_seacue_csv_round_trip(tmp_path):
    vm = VehicleMotion.at_rest(np.arange(5) * 0.1)
    p = tmp_path / "m.csv"
    vm.to_csv(p)
    log = read_imu_log(p)
    assert log.format == "seacue" and log.attitude_frame == "NED"
    np.testing.assert_array_equal(log.acc, vm.f_body)


# --- errors -----------------------------------------------------------------------------------


def test_bad_cell_names_file_line_and_column(tmp_path):
    text = (DATA / "witmotion_pc.txt").read_text().replace("-0.0200", "-0.0x00", 1)
    p = tmp_path / "bad.txt"
    p.write_text(text)
    with pytest.raises(
        MotionDataError, match=r"bad.txt, line 5, column 'ay\(g\)': not a number: '-0.0x00'"
    ):
        read_imu_log(p)


def test_short_row_names_line(tmp_path):
    p = tmp_path / "Raw Data.csv"
    p.write_text('"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)",'
                 '"Acceleration z (m/s^2)"\n0,1,2,3\n0.01,1,2\n')  # fmt: skip
    with pytest.raises(MotionDataError, match=r"Raw Data.csv, line 3: expected 4 values, got 3"):
        read_imu_log(p)


def test_bad_time_cell_names_line_and_column(tmp_path):
    text = (DATA / "witmotion_sdk.txt").read_text().replace("2024-05-06 12:30:10.100", "soon")
    p = tmp_path / "rec.txt"
    p.write_text(text)
    with pytest.raises(MotionDataError, match=r"rec.txt, line 7, column 'Chiptime': not a time"):
        read_imu_log(p)


def test_time_must_increase(tmp_path):
    p = tmp_path / "Raw Data.csv"
    p.write_text('"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)",'
                 '"Acceleration z (m/s^2)"\n0.02,1,2,3\n0.01,1,2,3\n')  # fmt: skip
    with pytest.raises(
        MotionDataError,
        match=r"Raw Data.csv, line 3, column 'Time \(s\)': time must strictly increase, "
        r"got 0.02 then 0.01 s",
    ):
        read_imu_log(p)


def test_unknown_unit_names_column(tmp_path):
    p = tmp_path / "Raw Data.csv"
    p.write_text('"Time (s)","Acceleration x (ft/s^2)","Acceleration y (m/s^2)",'
                 '"Acceleration z (m/s^2)"\n0,1,2,3\n')  # fmt: skip
    with pytest.raises(MotionDataError, match=r"column 'Acceleration x \(ft/s\^2\)'.*unknown unit"):
        read_imu_log(p)


def test_unknown_format_and_option(tmp_path):
    p = DATA / "phyphox_raw.csv"
    with pytest.raises(MotionDataError, match=r"unknown IMU log format 'csv'; valid formats: auto"):
        read_imu_log(p, format="csv")
    with pytest.raises(
        MotionDataError, match=r"option\(s\) device not used by format phyphox; valid options"
    ):
        read_imu_log(p, device="x")
    q = tmp_path / "notes.txt"
    q.write_text("hello\n")
    with pytest.raises(MotionDataError, match=r"notes.txt: not a known IMU log format"):
        read_imu_log(q)
    with pytest.raises(FileNotFoundError, match="no such file"):
        read_imu_log(tmp_path / "missing.txt")
    assert set(FORMATS) >= {"witmotion-bin", "phyphox", "xsens", "ulog", "canboat-csv"}
