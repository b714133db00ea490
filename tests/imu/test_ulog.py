"""PX4 ULog: a clear error naming the package when pyulog is missing, and the topic mapping
(sensor_combined, vehicle_attitude) checked through a stand-in pyulog module with the same
API (``ULog(path, topics).get_dataset(name, instance).data``); a real file when pyulog is
installed."""

import math
import struct
import sys
import types

import numpy as np
import pytest

from seacue.errors import MotionDataError, SeacueError
from seacue.imu.readers import MissingDependencyError, detect_format, read_imu_log

MAGIC = b"ULog\x01\x12\x35\x01" + bytes(8)


@pytest.fixture
def ulg(tmp_path):
    p = tmp_path / "flight.ulg"
    p.write_bytes(MAGIC)
    return p


def test_missing_pyulog_names_the_package(ulg, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyulog", None)  # makes `import pyulog` fail
    assert detect_format(ulg) == "ulog"
    with pytest.raises(MissingDependencyError, match=r"needs the optional package pyulog.*"
                       r"pip install 'seacue\[ulog\]'") as exc:  # fmt: skip
        read_imu_log(ulg)
    assert isinstance(exc.value, SeacueError) and isinstance(exc.value, ImportError)


def fake_pyulog(datasets):
    class Dataset:
        def __init__(self, data):
            self.data = data

    class ULog:
        def __init__(self, path, topics=None):
            self.path, self.topics = path, topics

        def get_dataset(self, name, multi_instance=0):
            if (name, multi_instance) not in datasets:
                raise IndexError(name)  # what pyulog raises for a topic not in the log
            return Dataset(datasets[(name, multi_instance)])

    return types.SimpleNamespace(ULog=ULog)


def test_topics_mapped_onto_imulog(ulg, monkeypatch):
    ts = np.array([1_000_000, 1_004_000, 1_008_000, 1_012_000], dtype=np.uint64)
    sc = {"timestamp": ts, "accelerometer_timestamp_relative": np.array([0, 0, 0x7FFFFFFF, 0])}
    for i in range(3):
        sc[f"gyro_rad[{i}]"] = np.full(4, 0.1 * (i + 1), dtype=np.float32)
        sc[f"accelerometer_m_s2[{i}]"] = np.array([0, 0, -9.81][i] * np.ones(4), np.float32)
    yaw = math.radians(30.0)
    att = {"timestamp": np.array([1_000_000, 1_012_000], dtype=np.uint64)}
    q = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]  # w, x, y, z
    for i in range(4):
        att[f"q[{i}]"] = np.full(2, q[i], dtype=np.float32)
    mod = fake_pyulog({("sensor_combined", 0): sc, ("vehicle_attitude", 0): att})
    monkeypatch.setitem(sys.modules, "pyulog", mod)
    log = read_imu_log(ulg)
    np.testing.assert_allclose(log.t, [0.0, 0.004, 0.008, 0.012], rtol=0, atol=1e-12)
    assert np.isnan(log.acc[2]).all() and log.stats["invalid_acc_samples"] == 1
    np.testing.assert_allclose(log.acc[0], [0, 0, -9.81], rtol=1e-7)  # float32 input
    np.testing.assert_allclose(log.gyro[1], [0.1, 0.2, 0.3], rtol=1e-7)
    np.testing.assert_allclose(log.euler[:, 2], yaw, rtol=1e-6)  # float32 quaternion
    assert log.attitude_frame == "NED"
    with pytest.raises(MotionDataError, match=r"no sensor_combined topic \(instance 1\)"):
        read_imu_log(ulg, instance=1)


def _msg(kind: str, payload: bytes) -> bytes:
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def write_ulog(path, rows, attitude):
    """A minimal ULog file written from the PX4 "ULog file format" spec: header, flag bits,
    format definitions, add-logged-message and data messages (little-endian)."""
    sc_fmt = (
        b"sensor_combined:uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;"
        b"int32_t accelerometer_timestamp_relative;float[3] accelerometer_m_s2;"
        b"uint32_t accelerometer_integral_dt;"
    )
    att_fmt = b"vehicle_attitude:uint64_t timestamp;float[4] q;"
    out = b"ULog\x01\x12\x35\x01" + struct.pack("<Q", 0)
    out += _msg("B", bytes(16) + bytes(24))
    out += _msg("F", sc_fmt) + _msg("F", att_fmt)
    out += _msg("A", struct.pack("<BH", 0, 0) + b"sensor_combined")
    out += _msg("A", struct.pack("<BH", 0, 1) + b"vehicle_attitude")
    for ts, gyro, rel, acc in rows:
        body = struct.pack("<Q3fIi3fI", ts, *gyro, 4000, rel, *acc, 4000)
        out += _msg("D", struct.pack("<H", 0) + body)
    for ts, q in attitude:
        out += _msg("D", struct.pack("<H", 1) + struct.pack("<Q4f", ts, *q))
    path.write_bytes(out)


def test_real_ulog_file_when_pyulog_is_installed(tmp_path):
    pytest.importorskip("pyulog")
    p = tmp_path / "flight.ulg"
    rows = [(2_000_000 + 5000 * k, (0.0, 0.0, 0.5), 0, (0.0, 0.0, -9.81)) for k in range(10)]
    yaw = math.radians(-60.0)
    q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
    write_ulog(p, rows, [(2_000_000, q), (2_050_000, q)])
    log = read_imu_log(p)
    assert log.format == "ulog" and len(log) == 10
    np.testing.assert_allclose(log.t, np.arange(10) * 0.005, atol=1e-12)
    np.testing.assert_allclose(log.gyro[:, 2], 0.5, rtol=1e-7)  # float32 in the file
    np.testing.assert_allclose(log.acc[:, 2], -9.81, rtol=1e-7)
    np.testing.assert_allclose(log.euler[:, 2], yaw, rtol=1e-6)
    bad = tmp_path / "broken.ulg"
    bad.write_bytes(MAGIC + b"\x00\x05")
    with pytest.raises(MotionDataError, match=r"broken\.ulg"):
        read_imu_log(bad)
