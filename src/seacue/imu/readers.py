"""Read IMU logs of the kinds users bring into one :class:`ImuLog` in the sensor's own axes.

``read_imu_log(path, format="auto", **options)`` detects the format from the file's first bytes
(or takes it by name) and returns the samples in SI units: ``t`` (n,) [s], ``acc`` (n, 3)
[m/s^2], ``gyro`` (n, 3) [rad/s], ``euler`` (n, 3) [rad], all in the axes and sign conventions
the sensor uses (not yet the vehicle's: :func:`seacue.imu.motion.to_vehicle_motion` does
that). A quantity the log does not carry is NaN, and ``has_acc``/``has_gyro``/``has_euler`` say
so; nothing is ever filled with zeros.

Formats (``format=`` names; details and caveats in docs/imu.md):

============== ==============================================================================
witmotion-bin  Witmotion 11-byte serial frames (0x55, ID, D0..D7, SUM), as WT901SD* loggers
               write them into ``.TXT`` files; timestamps from 0x50 frames or ``rate_hz``
witmotion-txt  older Witmotion PC-software text log (tab-separated, ``Time(s)``, ``AngleX(deg)``)
witmotion-sdk  Witmotion Python-SDK recorder (``Chiptime ax(g) ...``, tab-separated)
witmotion-csv  current WitMotion app CSV (``Device name`` column; ``device=`` selects a sensor)
phyphox        phyphox ``Raw Data.csv`` (acceleration, gyroscope if present)
xsens          Xsens MT Manager text export (``// `` header lines, tab-separated)
ulog           PX4 ULog through the optional package pyulog (``sensor_combined``,
               ``vehicle_attitude``)
canboat-csv    the real-vessel NMEA 2000 captures (rates and attitude, no accelerations)
seacue         seacue's own VehicleMotion CSV (specific force as acc, angular velocity as gyro)
============== ==============================================================================
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError, SeacueError

__all__ = [
    "FORMATS",
    "ImuLog",
    "MissingDependencyError",
    "detect_format",
    "imu_info",
    "read_imu_log",
]

log = logging.getLogger(__name__)


#: Frame names accepted for ``ImuLog.attitude_frame`` and ``sensor_axes``: three letters, the
#: world (N S E W U D) or vehicle (F B L R U D) directions of the x, y, z axes.
AXIS_LETTERS_WORLD = "NSEWUD"


class MissingDependencyError(SeacueError, ImportError):
    """An optional package needed for this input is not installed (the message names it)."""


@dataclass(frozen=True)
class ImuLog:
    """Samples of one IMU log, in SI units and in the sensor's own axes.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time [s], strictly increasing (relative to the log's first sample unless the format
        gives a time origin; ``start_time`` holds the wall-clock time of ``t = 0`` when known).
    acc : array_like, shape (n, 3)
        Accelerometer output [m/s^2] in sensor axes, as the sensor reports it: specific force,
        so a sensor at rest with an axis pointing up reads about +9.81 on that axis. NaN where
        the log has no value; all NaN when it has no accelerometer (``has_acc`` is False).
    gyro : array_like, shape (n, 3)
        Angular velocity [rad/s] in sensor axes. NaN where missing.
    euler : array_like, shape (n, 3)
        The sensor's attitude as ``(roll, pitch, yaw)`` [rad], Euler ZYX of the sensor axes
        relative to the world frame ``attitude_frame``. NaN where missing.
    format : str
        The format name (a key of :data:`FORMATS`).
    source : str
        The file it was read from.
    attitude_frame : str
        World frame of ``euler``, three letters for the directions of its x, y, z axes:
        ``"NWU"`` (z up, x toward the yaw reference; Witmotion), ``"NED"`` (PX4, the vessel
        captures, seacue), ``"ENU"`` (Xsens default). Used by ``to_vehicle_motion``.
    device : str or None
        The device the samples came from, when the log names it.
    start_time : datetime or None
        Wall-clock time of ``t = 0`` (naive, in the sensor's clock), when the log has one.
    extra : mapping of str to ndarray
        Further per-sample series with their leading axis of length n: ``"speed"`` (n,) [m/s]
        (speed over ground, vessel captures), ``"quat"`` (n, 4) ``(w, x, y, z)`` [-],
        ``"mag"`` (n, 3) [raw counts or the log's unit], ``"temperature"`` (n,) [degC].
    stats : mapping of str to int, float or str
        Reader counters: frames read and rejected, bytes skipped, rows read, how the
        timestamps were made (``"time_source"``), and so on; :func:`imu_info` prints them.

    Raises
    ------
    MotionDataError
        On a wrong shape or a time vector that is not finite and strictly increasing.
    """

    t: FloatArray
    acc: FloatArray
    gyro: FloatArray
    euler: FloatArray
    format: str
    source: str = ""
    attitude_frame: str = "NWU"
    device: str | None = None
    start_time: datetime | None = None
    extra: Mapping[str, FloatArray] = field(default_factory=dict)
    stats: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64)
        where = f"{self.source}: " if self.source else ""
        if t.ndim != 1 or t.size == 0:
            raise MotionDataError(f"{where}t must have shape (n,) with n >= 1, got {t.shape}")
        if not np.all(np.isfinite(t)):
            i = int(np.flatnonzero(~np.isfinite(t))[0])
            raise MotionDataError(f"{where}t must be finite, got {t[i]} at sample {i}")
        d = np.diff(t)
        if np.any(d <= 0.0):
            i = int(np.flatnonzero(d <= 0.0)[0])
            raise MotionDataError(
                f"{where}time must strictly increase, got {float(t[i])!r} then "
                f"{float(t[i + 1])!r} s at sample {i + 1}"
            )
        n = t.size
        t.setflags(write=False)
        object.__setattr__(self, "t", t)
        for name in ("acc", "gyro", "euler"):
            a = np.array(getattr(self, name), dtype=np.float64)
            if a.shape != (n, 3):
                raise MotionDataError(f"{where}{name} must have shape ({n}, 3), got {a.shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        extra = {}
        for k, v in self.extra.items():
            a = np.array(v, dtype=np.float64)
            if a.ndim == 0 or a.shape[0] != n:
                raise MotionDataError(f"{where}extra[{k!r}] must have {n} rows, got {a.shape}")
            a.setflags(write=False)
            extra[k] = a
        object.__setattr__(self, "extra", extra)
        object.__setattr__(self, "stats", dict(self.stats))
        frame = self.attitude_frame.upper()
        if len(frame) != 3 or any(c not in AXIS_LETTERS_WORLD for c in frame):
            raise MotionDataError(
                f"{where}attitude_frame must be three of the letters {AXIS_LETTERS_WORLD}, "
                f"got {self.attitude_frame!r}"
            )
        object.__setattr__(self, "attitude_frame", frame)

    def __len__(self) -> int:
        return int(self.t.size)

    @property
    def has_acc(self) -> bool:
        """True if any accelerometer value is present (False for the vessel captures)."""
        return bool(np.isfinite(self.acc).any())

    @property
    def has_gyro(self) -> bool:
        """True if any angular-rate value is present."""
        return bool(np.isfinite(self.gyro).any())

    @property
    def has_euler(self) -> bool:
        """True if any attitude value is present."""
        return bool(np.isfinite(self.euler).any())

    @property
    def speed(self) -> FloatArray | None:
        """Speed [m/s] per sample if the log has one (``extra["speed"]``), else None."""
        return self.extra.get("speed")

    @property
    def duration(self) -> float:
        """``t[-1] - t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def rate_hz(self) -> float:
        """Median sample rate [Hz] (``nan`` for a single sample)."""
        return float(1.0 / np.median(np.diff(self.t))) if self.t.size > 1 else float("nan")


# --- format registry --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Format:
    reader: Callable[..., ImuLog]
    options: tuple[str, ...]


def _registry() -> dict[str, _Format]:
    from seacue.imu import text as imutext
    from seacue.imu import ulog, witmotion

    return {
        "witmotion-bin": _Format(witmotion.read_witmotion_bin, ("rate_hz",)),
        "witmotion-txt": _Format(witmotion.read_witmotion_txt, ("rate_hz",)),
        "witmotion-sdk": _Format(witmotion.read_witmotion_sdk, ("rate_hz",)),
        "witmotion-csv": _Format(witmotion.read_witmotion_csv, ("device",)),
        "phyphox": _Format(imutext.read_phyphox, ()),
        "xsens": _Format(imutext.read_xsens, ("rate_hz",)),
        "ulog": _Format(ulog.read_ulog, ("instance",)),
        "canboat-csv": _Format(imutext.read_canboat_csv, ()),
        "seacue": _Format(imutext.read_seacue_csv, ()),
    }


#: Format names accepted by :func:`read_imu_log`, with a one-line description each.
FORMATS: dict[str, str] = {
    "witmotion-bin": "Witmotion binary frames (SD .TXT)",
    "witmotion-txt": "Witmotion PC-software text log",
    "witmotion-sdk": "Witmotion Python-SDK recorder",
    "witmotion-csv": "WitMotion app CSV (several devices)",
    "phyphox": "phyphox Raw Data.csv",
    "xsens": "Xsens MT Manager text export",
    "ulog": "PX4 ULog (needs pyulog)",
    "canboat-csv": "NMEA 2000 vessel capture CSV",
    "seacue": "seacue VehicleMotion CSV",
}

_ULOG_MAGIC = b"ULog\x01\x12\x35"


def detect_format(path: str | Path) -> str:
    """The format name of the file at ``path``, from its first 64 KiB.

    Raises
    ------
    MotionDataError
        If no known format matches (the message lists the formats).
    FileNotFoundError
        If ``path`` does not exist.
    """
    p = Path(path)
    with p.open("rb") as fh:
        head = fh.read(65536)
    if not head:
        raise MotionDataError(f"{p}: empty file")
    if head.startswith(_ULOG_MAGIC):
        return "ulog"
    from seacue.imu.witmotion import looks_like_witmotion_bin

    if looks_like_witmotion_bin(head):
        return "witmotion-bin"
    text = head.decode("utf-8-sig", errors="replace")
    # '#' lines are comments in every text format here (hand-made files carry a source note).
    first = next((ln for ln in text.splitlines() if ln.strip() and ln[0] != "#"), "")
    header = next(
        (ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith(("#", "//"))),
        "",
    )
    flat = header.replace('"', "")
    if first.startswith("//") and ("Acc_" in text or "PacketCounter" in text or "Gyr_" in text):
        return "xsens"
    if "Device name" in flat and "Acceleration X" in flat:
        return "witmotion-csv"
    if "Time(s)" in flat and "AngleX(deg)" in flat:
        return "witmotion-txt"
    if flat.lower().startswith("chiptime") and "ax(g)" in flat:
        return "witmotion-sdk"
    if "Time (s)" in flat and (
        "Acceleration x" in flat or "Gyroscope x" in flat or "Linear Acceleration x" in flat
    ):
        return "phyphox"
    cols = {c.strip() for c in flat.split(",")}
    if {"t_s", "gyro_x", "roll", "pitch", "yaw"} <= cols:
        return "canboat-csv"
    if {"t", "f_x", "omega_x", "roll"} <= cols:
        return "seacue"
    raise MotionDataError(
        f"{p}: not a known IMU log format (first line {first[:60]!r}); name the format "
        f"(format= or --format), one of {', '.join(FORMATS)}"
    )


def read_imu_log(path: str | Path, format: str = "auto", **options: Any) -> ImuLog:  # noqa: A002
    """Read an IMU log into an :class:`ImuLog` (SI units, sensor axes).

    Parameters
    ----------
    path : str or Path
        The log file.
    format : str
        ``"auto"`` (detect from the content) or one of :data:`FORMATS`.
    **options
        Options of the format's reader:

        - ``rate_hz`` (witmotion-bin, -txt, -sdk, xsens): the sample rate [Hz] to use when the
          log carries no timestamps (Witmotion frames without 0x50 time frames, text logs
          without a time column). Never guessed: a log without timestamps and without
          ``rate_hz`` raises.
        - ``device`` (witmotion-csv): the ``Device name`` to keep when the file holds several
          interleaved sensors (an exact name, or a part of exactly one name).
        - ``instance`` (ulog): the multi-instance index of the topics (default 0).

    Returns
    -------
    ImuLog

    Raises
    ------
    MotionDataError
        On an unknown format or option, or malformed content; the message names the file and
        the line (text) or byte offset (binary) and the column.
    MissingDependencyError
        For ``ulog`` when pyulog is not installed (``pip install 'seacue[ulog]'``).
    FileNotFoundError
        If ``path`` does not exist.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no such file")
    name = detect_format(p) if format == "auto" else format
    formats = _registry()
    if name not in formats:
        raise MotionDataError(
            f"unknown IMU log format {name!r}; valid formats: auto, {', '.join(formats)}"
        )
    fmt = formats[name]
    bad = sorted(set(options) - set(fmt.options))
    if bad:
        valid = ", ".join(fmt.options) if fmt.options else "none"
        raise MotionDataError(
            f"{p}: option(s) {', '.join(bad)} not used by format {name}; valid options: {valid}"
        )
    result = fmt.reader(p, **options)
    log.info("%s: read %d samples as %s", p, len(result), name)
    return result


# --- summaries --------------------------------------------------------------------------------


def _nan_count(a: ArrayLike) -> int:
    return int(np.isnan(np.asarray(a, dtype=np.float64)).sum())


def imu_info(log_: ImuLog) -> dict[str, Any]:
    """A JSON-ready summary: format, duration, rate, sample and NaN counts, reader counters.

    Keys: ``file``, ``format``, ``device``, ``samples``, ``duration_s``, ``rate_hz`` (median),
    ``dt_min_s``, ``dt_max_s``, ``start_time`` (ISO text or None), ``has_acc``, ``has_gyro``,
    ``has_euler``, ``nan_counts`` (values per quantity, over all three axes), ``extra`` (names
    of extra series), ``attitude_frame`` and ``stats`` (the reader's counters, e.g.
    ``rejected_frames`` for Witmotion binary logs).
    """
    dt = np.diff(log_.t)
    nan = {k: _nan_count(getattr(log_, k)) for k in ("acc", "gyro", "euler")}
    nan.update({k: _nan_count(v) for k, v in log_.extra.items()})
    return {
        "file": log_.source,
        "format": log_.format,
        "device": log_.device,
        "samples": len(log_),
        "duration_s": log_.duration,
        "rate_hz": log_.rate_hz if dt.size else None,
        "dt_min_s": float(dt.min()) if dt.size else None,
        "dt_max_s": float(dt.max()) if dt.size else None,
        "start_time": log_.start_time.isoformat() if log_.start_time else None,
        "has_acc": log_.has_acc,
        "has_gyro": log_.has_gyro,
        "has_euler": log_.has_euler,
        "nan_counts": nan,
        "extra": sorted(log_.extra),
        "attitude_frame": log_.attitude_frame,
        "stats": dict(log_.stats),
    }
