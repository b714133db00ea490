"""Witmotion binary frames: byte-exact frames built by hand from the protocol table (REFERENCE
section D), scaling, resync after garbage and bad checksums, truncated files, timestamps from
0x50 frames and the fallback rate, and a property-based fuzz of the frame parser."""

import math
import struct
from datetime import datetime

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seacue.errors import MotionDataError
from seacue.imu.readers import detect_format, read_imu_log
from seacue.imu.witmotion import parse_frames, witmotion_samples

G = 9.80665


def frame(fid: int, d: bytes) -> bytes:
    """0x55, ID, D0..D7, SUM with SUM = (0x55 + ID + D0 + ... + D7) & 0xFF (built by hand)."""
    assert len(d) == 8
    body = bytes([0x55, fid]) + d
    return body + bytes([sum(body) & 0xFF])


def i16(*v: int) -> bytes:
    return struct.pack("<4h", *v)


def time_frame(yy, mo, dd, hh, mi, ss, ms) -> bytes:
    return frame(0x50, bytes([yy, mo, dd, hh, mi, ss]) + struct.pack("<H", ms))


def burst(k: int, acc=(0, 0, 2048), gyro=(0, 0, 0), angle=(0, 0, 0), step_ms=100) -> bytes:
    ms = k * step_ms
    return (
        time_frame(24, 5, 6, 12, 30 + ms // 60000, (ms // 1000) % 60, ms % 1000)
        + frame(0x51, i16(*acc, 2512))
        + frame(0x52, i16(*gyro, 0))
        + frame(0x53, i16(*angle, 0x1234))
    )


def test_frame_bytes_and_checksum_by_hand():
    # acc frame with raw (1, 2, 3) and T = 2512: 55 51 01 00 02 00 03 00 D0 09, sum by hand
    f = frame(0x51, i16(1, 2, 3, 2512))
    assert f.hex(" ") == "55 51 01 00 02 00 03 00 d0 09 85"
    assert (0x55 + 0x51 + 1 + 2 + 3 + 0xD0 + 0x09) & 0xFF == 0x85
    scan = parse_frames(f)
    assert len(scan) == 1 and scan.rejected_frames == 0 and scan.skipped_bytes == 0


def test_scaling_of_acc_gyro_angle_quaternion(tmp_path):
    # acc raw/32768*16 g; gyro raw/32768*2000 deg/s; angle raw/32768*180 deg; quat raw/32768
    data = b"".join(
        burst(k, acc=(16384, -2048, 2048), gyro=(16384, -1638, 0), angle=(8192, -4096, 16384))
        + frame(0x59, i16(16384, 0, 0, 16384))
        for k in range(3)
    )
    p = tmp_path / "LOG.TXT"
    p.write_bytes(data)
    assert detect_format(p) == "witmotion-bin"
    log = read_imu_log(p)
    # exact binary fractions: only the final float multiplications round (1 ulp)
    np.testing.assert_allclose(log.acc[0], [8.0 * G, -1.0 * G, 1.0 * G], rtol=1e-15)
    np.testing.assert_allclose(
        log.gyro[0], np.radians([1000.0, -1638 / 32768 * 2000, 0.0]), rtol=1e-14, atol=0
    )
    np.testing.assert_allclose(log.euler[0], np.radians([45.0, -22.5, 90.0]), rtol=1e-15)
    np.testing.assert_allclose(log.extra["quat"][0], [0.5, 0.0, 0.0, 0.5], rtol=0)
    np.testing.assert_allclose(log.extra["temperature"], 25.12, rtol=1e-15)
    assert log.stats["0x59"] == 3 and log.stats["frames"] == 15
    assert log.attitude_frame == "NWU"


def test_timestamps_from_time_frames_and_start_time(tmp_path):
    p = tmp_path / "LOG.TXT"
    p.write_bytes(b"".join(burst(k, step_ms=5) for k in range(400)))  # 200 Hz for 2 s
    log = read_imu_log(p)
    np.testing.assert_allclose(log.t, np.arange(400) * 0.005, atol=1e-9)  # ms resolution
    assert log.start_time == datetime(2024, 5, 6, 12, 30, 0)
    assert log.stats["time_source"] == "0x50 frames"
    assert log.rate_hz == pytest.approx(200.0, rel=1e-9)


def test_resync_after_garbage_and_bad_checksum(tmp_path):
    good = [burst(k) for k in range(10)]
    bad = bytearray(good[4])
    bad[11 + 5] ^= 0xFF  # corrupt a data byte of the 0x51 frame: checksum now wrong
    garbage = b"\x00\x13\x55\x51\x55"
    p = tmp_path / "LOG.TXT"
    # starts with a time frame (the SD signature), then garbage, then a bad frame
    p.write_bytes(good[0] + garbage + b"".join(good[1:4]) + bytes(bad) + b"".join(good[5:]))
    assert detect_format(p) == "witmotion-bin"
    log = read_imu_log(p)
    s = log.stats
    # one bad-checksum 0x51 frame; the garbage holds two pseudo-headers: 55 51 and 55 55 (its
    # last byte and the next frame's first; 0x55 is the port-status ID)
    assert s["rejected_frames"] == 3
    assert s["skipped_bytes"] == 5 + 11 and s["resyncs"] == 2
    assert len(log) == 10
    # the sample whose acc frame was lost has NaN acc but valid gyro and angle, and its time
    k = 4
    assert np.all(np.isnan(log.acc[k])) and np.all(np.isfinite(log.gyro[k]))
    assert np.isfinite(log.acc).all(axis=1).sum() == 9
    np.testing.assert_allclose(log.t[k] - log.t[k - 1], 0.1, atol=1e-9)


def test_lost_time_frame_does_not_shift_later_times(tmp_path):
    good = [bytearray(burst(k)) for k in range(5)]
    good[2][10] ^= 0x01  # bad checksum on the time frame of burst 2
    p = tmp_path / "LOG.TXT"
    p.write_bytes(b"".join(bytes(b) for b in good))
    log = read_imu_log(p)
    assert len(log) == 5 and log.stats["untimed_samples"] == 1
    np.testing.assert_allclose(log.t, [0.0, 0.1, 0.2, 0.3, 0.4], atol=1e-9)


def test_truncated_file(tmp_path):
    data = b"".join(burst(k) for k in range(5))
    p = tmp_path / "LOG.TXT"
    p.write_bytes(data[:-4])  # the last angle frame is cut off after 7 of its 11 bytes
    log = read_imu_log(p)
    assert log.stats["truncated_bytes"] == 7 and log.stats["rejected_frames"] == 1
    assert len(log) == 5 and np.all(np.isnan(log.euler[-1])) and np.isfinite(log.acc[-1]).all()


def test_fallback_rate_without_time_frames(tmp_path):
    data = b"".join(
        frame(0x51, i16(0, 0, 2048, 0)) + frame(0x52, i16(0, 0, 0, 0)) for _ in range(8)
    )
    p = tmp_path / "SERIAL.BIN"
    p.write_bytes(data)
    assert detect_format(p) == "witmotion-bin"
    with pytest.raises(MotionDataError, match=r"SERIAL.BIN: 0 valid 0x50 time frame.*rate_hz="):
        read_imu_log(p)
    log = read_imu_log(p, rate_hz=50.0)
    np.testing.assert_allclose(log.t, np.arange(8) / 50.0, rtol=0, atol=1e-12)
    assert log.stats["time_source"] == "rate_hz=50" and log.start_time is None
    assert not log.has_euler and log.has_acc and log.has_gyro
    with pytest.raises(MotionDataError, match="rate_hz must be a positive number"):
        read_imu_log(p, rate_hz=-1.0)


def test_time_going_back_names_byte_offset(tmp_path):
    data = burst(0) + burst(1) + burst(0)
    p = tmp_path / "LOG.TXT"
    p.write_bytes(data)
    with pytest.raises(MotionDataError, match=r"LOG.TXT: byte offset 88: time frame does not"):
        read_imu_log(p)


def test_impossible_date_is_counted_not_used(tmp_path):
    bad_time = frame(0x50, bytes([24, 13, 6, 12, 30, 0]) + struct.pack("<H", 0))  # month 13
    data = burst(0) + bad_time + frame(0x51, i16(0, 0, 2048, 0)) + burst(2)
    p = tmp_path / "LOG.TXT"
    p.write_bytes(data)
    log = read_imu_log(p)
    assert log.stats["bad_time_frames"] == 1
    np.testing.assert_allclose(log.t, [0.0, 0.1, 0.2], atol=1e-9)


def test_no_frames_at_all_is_an_error(tmp_path):
    p = tmp_path / "EMPTY.TXT"
    p.write_bytes(bytes(range(7)) * 10)
    with pytest.raises(MotionDataError, match="no valid Witmotion frames"):
        read_imu_log(p, format="witmotion-bin", rate_hz=10.0)


# --- property-based fuzzing -------------------------------------------------------------------

FUZZ = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SOAK = settings(max_examples=5000, deadline=None, suppress_health_check=list(HealthCheck))

values = st.tuples(*[st.integers(-32768, 32767)] * 3)


@st.composite
def streams(draw):
    """Valid bursts (time, acc, gyro) with increasing times, garbage between some of them,
    and random byte flips; returns the bytes and the acc values of the intact acc frames."""
    n = draw(st.integers(1, 12))
    out = bytearray()
    expected = []
    for k in range(n):
        if draw(st.booleans()):
            out += draw(st.binary(max_size=15))
        acc = draw(values)
        b = bytearray(burst(k, acc=acc, gyro=draw(values)))
        flip = draw(st.sampled_from([None, None, None, *range(len(b))]))
        if flip is not None:
            b[flip] ^= draw(st.integers(1, 255))
        if flip is None or not (11 <= flip < 22):
            expected.append(acc)
        out += b
    return bytes(out), expected


@FUZZ
@given(st.binary(max_size=400))
def test_fuzz_random_bytes_never_raise_past_documented_errors(buf):
    scan = parse_frames(buf)
    assert scan.skipped_bytes + 11 * len(scan) == len(buf)
    try:
        log = witmotion_samples(scan, rate_hz=100.0)
    except MotionDataError:
        return  # the documented error (no frames, time not advancing, ...)
    assert np.isfinite(log.t).all() and len(log) >= 1


@FUZZ
@given(streams())
def test_fuzz_valid_frames_are_all_returned_without_nan(case):
    buf, expected = case
    scan = parse_frames(buf)
    try:
        log = witmotion_samples(scan, rate_hz=10.0)
    except MotionDataError:
        # only a corrupted stream that still checksums can make time go back; rare, but legal
        return
    got = log.acc[np.isfinite(log.acc).all(axis=1)] / (16 * G / 32768)
    # Every intact acc frame is in the output, in order, with its value (a garbage run can
    # add a chance frame with a valid checksum, so the output may hold more, never fewer).
    it = iter(np.rint(got).astype(int).tolist())
    for e in expected:
        assert any(list(e) == g for g in it), f"acc frame {e} lost"
    # NaN never replaces a value of a frame that was valid
    valid_acc = int((scan.ids == 0x51).sum())
    assert np.isfinite(log.acc).all(axis=1).sum() == valid_acc
    assert not math.isnan(float(log.t[-1]))


@pytest.mark.soak
@SOAK
@given(streams())
def test_soak_valid_frames_are_all_returned_without_nan(case):
    test_fuzz_valid_frames_are_all_returned_without_nan.hypothesis.inner_test(case)
