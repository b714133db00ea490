"""Witmotion WT901-family logs: the 11-byte binary serial frames (as WT901SD* loggers write them
into ``.TXT`` files, or a raw serial capture) and the three text formats of Witmotion's tools.

Binary frame: ``0x55, ID, D0..D7, SUM`` with ``SUM = (0x55 + ID + D0 + ... + D7) & 0xFF``; the
data are four little-endian int16 values for the IDs used here:

====  ============  ==================================================================
ID    content       scaling
====  ============  ==================================================================
0x50  time          YY MM DD hh mm ss (u8), ms (u16); year = 2000 + YY
0x51  acceleration  a = raw / 32768 * 16 g; temperature raw / 100 degC
0x52  angular rate  w = raw / 32768 * 2000 deg/s
0x53  angle         roll, pitch, yaw = raw / 32768 * 180 deg
0x54  magnetometer  raw counts
0x59  quaternion    q0..q3 = raw / 32768 (q0 the scalar part)
====  ============  ==================================================================

The parser follows Witmotion's own: at a byte that does not start a valid frame (header or
checksum wrong) it slides one byte on (resync), and counts what it skipped.

References
----------
WITMOTION, *WitStandardProtocol_JY901* (``wit_c_sdk.c``, the reference C parser).
Elettra Sincrotrone Trieste, *witmotion_IMU_QT*, ``doc/protocol.md`` (frame table).
A. Eddy, *telemetry-parser*, ``src/witmotion`` (SD-card detection by a leading 0x50 frame,
the PC-software text log).
"""

from __future__ import annotations

import logging
import math
from datetime import datetime
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import G
from seacue.imu.log import ImuLog, check_rate, euler_from_quat
from seacue.imu.text import TextTable, parse_clock, read_table, unit_scale

__all__ = [
    "FRAME_IDS",
    "FrameScan",
    "looks_like_witmotion_bin",
    "parse_frames",
    "read_witmotion_bin",
    "read_witmotion_csv",
    "read_witmotion_sdk",
    "read_witmotion_txt",
    "witmotion_samples",
]

log = logging.getLogger(__name__)


#: Frame IDs a WT901-family sensor sends (0x50 time ... 0x5A GPS accuracy; 0x5F register).
FRAME_IDS = frozenset(range(0x50, 0x60))
FRAME_LEN = 11
ACC_SCALE = 16.0 * G / 32768.0  # [m/s^2 per count]
GYRO_SCALE = math.radians(2000.0) / 32768.0  # [rad/s per count]
ANGLE_SCALE = math.pi / 32768.0  # 180 deg / 32768 [rad per count]


class FrameScan:
    """The valid frames found in a byte buffer, and what was rejected.

    Attributes
    ----------
    offsets : ndarray of int64, shape (k,)
        Byte offset of each accepted frame.
    ids : ndarray of uint8, shape (k,)
        Frame IDs.
    data : ndarray of uint8, shape (k, 8)
        The eight data bytes of each frame.
    rejected_frames : int
        Frame headers (0x55 and a known ID) inside skipped bytes whose checksum was wrong or
        that were cut off at the end of the buffer.
    skipped_bytes : int
        Bytes that are part of no accepted frame.
    resyncs : int
        Runs of skipped bytes (each is one loss of frame alignment).
    truncated_bytes : int
        Bytes of an incomplete frame at the end of the buffer (counted in ``skipped_bytes``).
    """

    def __init__(self, buf: bytes) -> None:
        a = np.frombuffer(buf, dtype=np.uint8)
        n = a.size
        m = n - FRAME_LEN + 1
        if m > 0:
            head = (a[:m] == 0x55) & (a[1 : m + 1] >= 0x50) & (a[1 : m + 1] <= 0x5F)
            cs = np.concatenate([[0], np.cumsum(a, dtype=np.int64)])
            sums = (cs[10 : m + 10] - cs[:m]) & 0xFF
            ok = head & (sums == a[10 : m + 10])
            cand = np.flatnonzero(ok)
        else:
            cand = np.zeros(0, dtype=np.int64)
        # Greedy left-to-right choice, as a sliding parser would make: a candidate is taken
        # if it starts at or after the end of the last taken frame.
        taken = []
        end = 0
        for p in cand.tolist():
            if p >= end:
                taken.append(p)
                end = p + FRAME_LEN
        off = np.array(taken, dtype=np.int64)
        covered = np.zeros(n, dtype=bool)
        if off.size:
            covered[(off[:, None] + np.arange(FRAME_LEN)).ravel()] = True
        self.offsets = off
        self.ids = a[off + 1] if off.size else np.zeros(0, dtype=np.uint8)
        self.data = a[(off[:, None] + np.arange(2, 10))] if off.size else np.zeros((0, 8), np.uint8)
        skipped = ~covered
        self.skipped_bytes = int(skipped.sum())
        starts = skipped & ~np.concatenate([[False], skipped[:-1]]) if n else skipped
        self.resyncs = int(starts.sum())
        hdr_all = np.zeros(n, dtype=bool)
        if n >= 2:
            hdr_all[:-1] = (a[:-1] == 0x55) & (a[1:] >= 0x50) & (a[1:] <= 0x5F)
        self.rejected_frames = int((hdr_all & skipped).sum())
        last = int(off[-1]) + FRAME_LEN if off.size else 0
        tail = n - last
        self.truncated_bytes = tail if 0 < tail < FRAME_LEN and a[last] == 0x55 else 0

    def __len__(self) -> int:
        return int(self.offsets.size)

    def int16(self) -> NDArray[np.int16]:
        """The data of every frame as four little-endian int16 values, shape (k, 4)."""
        return np.ascontiguousarray(self.data).view("<i2").reshape(-1, 4)

    def counts(self) -> dict[str, int]:
        """Frames per ID (``"0x51": 1200``) plus the rejection counters."""
        ids, num = np.unique(self.ids, return_counts=True)
        out = {f"0x{int(i):02X}": int(c) for i, c in zip(ids, num, strict=True)}
        out.update(
            frames=len(self),
            rejected_frames=self.rejected_frames,
            skipped_bytes=self.skipped_bytes,
            resyncs=self.resyncs,
            truncated_bytes=self.truncated_bytes,
        )
        return out


def parse_frames(buf: bytes) -> FrameScan:
    """Scan ``buf`` for valid Witmotion frames (header 0x55 + ID 0x50..0x5F, checksum).

    Never raises on content: garbage, bad checksums and a cut-off last frame are skipped and
    counted (see :class:`FrameScan`).
    """
    return FrameScan(bytes(buf))


def looks_like_witmotion_bin(head: bytes) -> bool:
    """True if ``head`` starts like a Witmotion binary log: a 0x50 time frame followed by
    another frame (the SD-card signature), or at least three valid frames in its first 256
    bytes (a serial capture without time frames)."""
    if len(head) > FRAME_LEN and head[0] == 0x55 and head[1] == 0x50 and head[11] == 0x55:
        return True
    scan = parse_frames(head[:256])
    return len(scan) >= 3 and scan.skipped_bytes <= 2 * FRAME_LEN


def _time_frames(scan: FrameScan, rows: NDArray[np.int64], nrows: int, path: str):
    """Seconds since the first valid time frame for each row that has one (NaN otherwise),
    the first frame's date-time and the number of time frames with impossible dates."""
    sel = np.flatnonzero(scan.ids == 0x50)
    t = np.full(nrows, np.nan)
    first: datetime | None = None
    bad = 0
    stamps: list[tuple[int, float, int]] = []
    for k in sel.tolist():
        d = scan.data[k]
        ms = int(d[6]) | (int(d[7]) << 8)
        try:
            if ms > 999:
                raise ValueError("millisecond field above 999")
            dt = datetime(2000 + int(d[0]), int(d[1]), int(d[2]), int(d[3]), int(d[4]), int(d[5]))
        except ValueError:
            bad += 1
            continue
        if first is None:
            first = dt
        stamps.append((int(rows[k]), (dt - first).total_seconds() + ms * 1e-3, k))
    for r, s, k in stamps:
        if math.isfinite(t[r]) and t[r] != s:
            raise MotionDataError(
                f"{path}: byte offset {int(scan.offsets[k])}: second time frame in one sample"
            )
        t[r] = s
    return t, first, bad, stamps


def witmotion_samples(scan: FrameScan, rate_hz: float | None = None, source: str = "") -> ImuLog:
    """Group frames into samples and scale them (see the module table).

    A sample collects one frame of each ID. A 0x50 time frame always starts a new sample
    (Witmotion sends it first in each burst, and an SD log begins with one), and so does any
    frame whose ID the current sample already has (so a burst without time frames may come in
    any fixed order, a lost time frame does not shift the next time onto the wrong data, and a
    log that starts mid-burst gives a first sample with NaN in the quantities it lacks).
    Timestamps come from the 0x50 frames: samples without one get a time interpolated on the
    sample index between timed samples (extrapolated with the median step at the ends).
    Without two valid 0x50 frames, ``t = index / rate_hz``, and ``rate_hz`` is required.
    """
    where = source or "witmotion frames"
    ids = scan.ids.tolist()
    rows = np.empty(len(ids), dtype=np.int64)
    row, mask = 0, 0
    for j, fid in enumerate(ids):
        bit = 1 << (fid - 0x50)
        if mask & bit or (fid == 0x50 and mask):
            row += 1
            mask = 0
        mask |= bit
        rows[j] = row
    n = row + 1 if ids else 0
    if n == 0:
        raise MotionDataError(f"{where}: no valid Witmotion frames ({scan.skipped_bytes} bytes)")
    vals = scan.int16().astype(np.float64)
    acc, gyro, euler = (np.full((n, 3), np.nan) for _ in range(3))
    extra: dict[str, FloatArray] = {}
    for fid, dest, scale in ((0x51, acc, ACC_SCALE), (0x52, gyro, GYRO_SCALE)):
        k = scan.ids == fid
        dest[rows[k]] = vals[k, :3] * scale
    k = scan.ids == 0x53
    euler[rows[k]] = vals[k, :3] * ANGLE_SCALE
    for fid, name, cols, scale in ((0x54, "mag", 3, 1.0), (0x59, "quat", 4, 1.0 / 32768.0)):
        k = scan.ids == fid
        if k.any():
            e = np.full((n, cols), np.nan)
            e[rows[k]] = vals[k, :cols] * scale
            extra[name] = e
    k = scan.ids == 0x51
    if k.any():
        temp = np.full(n, np.nan)
        temp[rows[k]] = vals[k, 3] / 100.0
        extra["temperature"] = temp
    if not (scan.ids == 0x53).any() and "quat" in extra:
        euler = euler_from_quat(extra["quat"])
    stats: dict[str, object] = dict(scan.counts())
    t, first, bad_time, stamps = _time_frames(scan, rows, n, where)
    stats["bad_time_frames"] = bad_time
    timed = np.flatnonzero(np.isfinite(t))
    if timed.size >= 2:
        stats["time_source"] = "0x50 frames"
        step = float(np.median(np.diff(t[timed]) / np.diff(timed)))
        idx = np.arange(n, dtype=np.float64)
        inner = np.interp(idx, timed, t[timed])
        inner[: timed[0]] = t[timed[0]] - step * (timed[0] - idx[: timed[0]])
        inner[timed[-1] + 1 :] = t[timed[-1]] + step * (idx[timed[-1] + 1 :] - timed[-1])
        stats["untimed_samples"] = int(n - timed.size)
        d = np.diff(t[timed])
        if np.any(d <= 0.0):
            i = int(np.flatnonzero(d <= 0.0)[0])
            off = next(int(scan.offsets[k]) for r, _, k in stamps if r == timed[i + 1])
            raise MotionDataError(
                f"{where}: byte offset {off}: time frame does not advance "
                f"({t[timed[i]]:.3f} s then {t[timed[i + 1]]:.3f} s after the first)"
            )
        t = inner - inner[0]
        if first is not None and timed[0] > 0:
            first = None  # t = 0 is an extrapolated sample; no exact wall-clock origin
    elif rate_hz is not None:
        rate = check_rate(rate_hz, where)
        stats["time_source"] = f"rate_hz={rate:g}"
        t = np.arange(n) / rate
        first = None
    else:
        raise MotionDataError(
            f"{where}: {timed.size} valid 0x50 time frame(s), too few for timestamps; pass "
            "rate_hz= (the sensor's output rate, register 0x03) to time the samples"
        )
    if scan.rejected_frames or scan.skipped_bytes:
        log.info(
            "%s: %d frames rejected, %d bytes skipped",
            where,
            scan.rejected_frames,
            scan.skipped_bytes,
        )
    return ImuLog(
        t, acc, gyro, euler, "witmotion-bin", source, attitude_frame="NWU", start_time=first,
        extra=extra, stats=stats,
    )  # fmt: skip


def read_witmotion_bin(path: str | Path, rate_hz: float | None = None) -> ImuLog:
    """A file of Witmotion binary frames (WT901SD* ``.TXT``, or a raw serial capture).

    Parameters
    ----------
    path : str or Path
        The file.
    rate_hz : float, optional
        Output rate [Hz] used for timestamps only when the file has fewer than two valid 0x50
        time frames (a sensor whose time output is off). Witmotion tools disagree on a default
        (20 Hz in one converter, 200 Hz in another), so none is assumed.

    Returns
    -------
    ImuLog
        In the sensor's axes (x, y, z as printed on the case); ``attitude_frame`` ``"NWU"``
        (z up; yaw relative to the sensor's zero, magnetic north only on 9-axis units with a
        calibrated magnetometer). ``stats`` has the frame counts per ID, ``rejected_frames``,
        ``skipped_bytes``, ``resyncs``, ``truncated_bytes`` and ``time_source``.

    Raises
    ------
    MotionDataError
        If the file holds no valid frame, or needs ``rate_hz``, or its time frames go back
        (the message gives the byte offset).
    """
    p = Path(path)
    return witmotion_samples(parse_frames(p.read_bytes()), rate_hz, str(p))


# --- text formats -----------------------------------------------------------------------------


def _text_log(
    table: TextTable,
    fmt: str,
    time_cols: tuple[str, ...],
    acc: tuple[str, str, str],
    gyro: tuple[str, str, str],
    angle: tuple[str, str, str],
    quat: tuple[str, str, str, str],
    rate_hz: float | None,
    device: str | None = None,
) -> ImuLog:
    n = len(table.rows)
    stats: dict[str, object] = {"rows": n, "delimiter": table.delimiter_name}
    t = None
    first = None
    for name in time_cols:
        j = table.find(name)
        if j is None or not any(table.strings(j)):
            continue
        cells = table.strings(j)
        if all(_is_number(c) for c in cells[:5]):
            t = table.floats(j)
            t = t - t[0]
        else:
            t, first = parse_clock(table, j)
        stats["time_source"] = table.names[j]
        table.check_increasing(t, j)
        break
    if t is None:
        if rate_hz is None:
            raise MotionDataError(
                f"{table.path}: no time column ({' or '.join(time_cols)}); pass rate_hz= "
                "(samples/s) to time the rows"
            )
        rate = check_rate(rate_hz, table.path)
        t = np.arange(n) / rate
        stats["time_source"] = f"rate_hz={rate:g}"

    def vec(names: tuple[str, ...], kind: str, default_unit: str) -> FloatArray:
        cols = [table.find(c) for c in names]
        if all(j is None for j in cols):
            return np.full((n, len(names)), np.nan)
        out = np.empty((n, len(names)))
        for k, j in enumerate(cols):
            if j is None:
                raise MotionDataError(
                    f"{table.path}: column {names[k]!r} is missing (found {', '.join(table.names)})"
                )
            unit = table.unit(j) or default_unit
            scale = unit_scale(kind, unit, table.where(col=j)) if kind else 1.0
            out[:, k] = table.floats(j, scale)
        return out

    q = vec(quat, "", "")
    extra = {"quat": q} if np.isfinite(q).any() else {}
    e = vec(angle, "angle", "deg")
    if not np.isfinite(e).any() and extra:
        e = euler_from_quat(q)
    return ImuLog(
        t,
        vec(acc, "acc", "g"),
        vec(gyro, "gyro", "deg/s"),
        e,
        fmt,
        str(table.path),
        attitude_frame="NWU",
        device=device,
        start_time=first,
        extra=extra,
        stats=stats,
    )


def _is_number(s: str) -> bool:
    try:
        float(s.replace(",", "."))
    except ValueError:
        return False
    return True


def read_witmotion_txt(path: str | Path, rate_hz: float | None = None) -> ImuLog:
    """The older Witmotion PC-software text log (tab-separated; detected by ``Time(s)`` and
    ``AngleX(deg)``; a decimal comma is accepted).

    Columns: ``ax(g) ay(g) az(g)``, ``wx(deg/s) ...``, ``AngleX(deg) ...``, ``q0..q3``; the
    timestamp is ``ChipTime`` (``YYYY-MM-DD HH:MM:SS.fff``), else ``Time(s)`` (seconds or a
    clock time), else ``rate_hz``. Axes and attitude frame as for the binary frames.
    """
    table = read_table(path, is_header=lambda cells: "AngleX(deg)" in cells or len(cells) > 3)
    return _text_log(
        table, "witmotion-txt", ("ChipTime", "Time"),
        ("ax", "ay", "az"), ("wx", "wy", "wz"), ("AngleX", "AngleY", "AngleZ"),
        ("q0", "q1", "q2", "q3"), rate_hz,
    )  # fmt: skip


def read_witmotion_sdk(path: str | Path, rate_hz: float | None = None) -> ImuLog:
    """The Witmotion Python-SDK recorder (``YYYYmmddHHMMSS.txt``, tab-separated, CRLF).

    Header ``Chiptime ax(g) ay(g) az(g) wx(deg/s) ... AngleX(deg) ... T(°) magx magy magz lon
    lat Yaw Speed q1 q2 q3 q4``; ``q1`` is taken as the scalar part (unverified). Timestamps
    from ``Chiptime`` (a date-time or clock time), else ``rate_hz``.
    """
    table = read_table(path)
    return _text_log(
        table, "witmotion-sdk", ("Chiptime",),
        ("ax", "ay", "az"), ("wx", "wy", "wz"), ("AngleX", "AngleY", "AngleZ"),
        ("q1", "q2", "q3", "q4"), rate_hz,
    )  # fmt: skip


def read_witmotion_csv(path: str | Path, device: str | None = None) -> ImuLog:
    """The current WitMotion app's CSV (UTF-8 with BOM; one row per sample and device).

    Columns ``Time`` (``HH:MM:SS.fff``), ``Device name``, ``Chip Time()``
    (``YYYY-MM-DD HH:MM:SS.fff``), ``Acceleration X(g)``, ``Angular velocity X(°/s)``,
    ``Angle X(°)``, ``Quaternions 0()`` ... (units read from the names; mojibake in them is
    tolerated). With several sensors the rows are interleaved; ``device`` selects one.

    Raises
    ------
    MotionDataError
        If the file holds several devices and ``device`` is None, or ``device`` matches none
        or several of them (the message lists the devices present).
    """
    table = read_table(path)
    jd = table.find("Device name")
    chosen = None
    if jd is not None:
        names = table.strings(jd)
        present = list(dict.fromkeys(names))
        if device is None:
            if len(present) > 1:
                raise MotionDataError(
                    f"{path}: {len(present)} devices are interleaved in this file "
                    f"({', '.join(present)}); choose one with device=NAME"
                )
            chosen = present[0]
        else:
            hits = [d for d in present if d == device] or [d for d in present if device in d]
            if len(hits) != 1:
                what = "matches no" if not hits else "matches several"
                raise MotionDataError(
                    f"{path}: device {device!r} {what} device in the file; devices present: "
                    f"{', '.join(present)}"
                )
            chosen = hits[0]
        keep = [i for i, d in enumerate(names) if d == chosen]
        table = TextTable(
            table.path,
            table.names,
            [table.rows[i] for i in keep],
            [table.lines[i] for i in keep],
            table.delimiter,
            table.preamble,
        )
    elif device is not None:
        raise MotionDataError(f"{path}: no 'Device name' column, cannot select {device!r}")
    out = _text_log(
        table, "witmotion-csv", ("Chip Time", "Time"),
        ("Acceleration X", "Acceleration Y", "Acceleration Z"),
        ("Angular velocity X", "Angular velocity Y", "Angular velocity Z"),
        ("Angle X", "Angle Y", "Angle Z"),
        ("Quaternions 0", "Quaternions 1", "Quaternions 2", "Quaternions 3"), None, chosen,
    )  # fmt: skip
    return out
