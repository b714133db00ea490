"""Read IMU logs of the kinds users bring into one :class:`~seacue.imu.log.ImuLog` in the
sensor's own axes.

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
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.errors import MotionDataError
from seacue.imu import text as imutext
from seacue.imu import ulog, witmotion
from seacue.imu.log import ImuLog, MissingDependencyError

__all__ = [
    "FORMATS",
    "ImuLog",
    "MissingDependencyError",
    "detect_format",
    "imu_info",
    "read_imu_log",
]

log = logging.getLogger(__name__)


# --- format registry --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Format:
    reader: Callable[..., ImuLog]
    options: tuple[str, ...]


def _registry() -> dict[str, _Format]:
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
    if witmotion.looks_like_witmotion_bin(head):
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
