"""Delimited-text IMU logs: a small table reader (delimiter sniffing, decimal comma, units from
column names, errors naming file, line and column) and the phyphox, Xsens, vessel-capture and
seacue readers. The Witmotion text formats use the same table reader (``witmotion.py``).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import G
from seacue.imu.log import ImuLog, check_rate, euler_from_quat
from seacue.motion import VehicleMotion, read_columns_csv

__all__ = [
    "TextTable",
    "parse_clock",
    "read_canboat_csv",
    "read_phyphox",
    "read_seacue_csv",
    "read_table",
    "read_xsens",
    "unit_scale",
]


_DEG = math.pi / 180.0

#: Unit text (normalised: lower case, ``°`` -> ``deg``, non-ASCII dropped, no spaces) to the
#: factor that turns it into SI, per kind of quantity.
_UNITS = {
    "acc": {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "g": G},
    "gyro": {"rad/s": 1.0, "deg/s": _DEG, "dps": _DEG},
    "angle": {"rad": 1.0, "deg": _DEG},
    "time": {"s": 1.0, "ms": 1e-3},
}


def _norm_unit(u: str) -> str:
    u = u.replace("°", "deg").replace("²", "^2")
    return "".join(c for c in u if c.isascii()).replace(" ", "").lower()


def unit_scale(kind: str, unit: str, where: str) -> float:
    """Factor from ``unit`` (as a log's column name writes it) to SI for ``kind``.

    ``kind`` is ``"acc"`` (m/s^2, g), ``"gyro"`` (rad/s, deg/s), ``"angle"`` (rad, deg) or
    ``"time"`` (s, ms). Raises :class:`MotionDataError` naming ``where`` for an unknown unit.
    """
    table = _UNITS[kind]
    u = _norm_unit(unit)
    if u in table:
        return table[u]
    raise MotionDataError(
        f"{where}: unknown unit {unit!r} for {kind}; expected one of {', '.join(table)}"
    )


def _split_name(name: str) -> tuple[str, str]:
    """``"Acceleration x (m/s^2)"`` -> (``"accelerationx"``, ``"m/s^2"``)."""
    m = re.match(r"^(.*?)\s*\(([^()]*)\)\s*(\(\))?\s*$", name)
    base, unit = (m.group(1), m.group(2)) if m else (name, "")
    return re.sub(r"[\s_]+", "", base).lower(), unit.strip()


@dataclass
class TextTable:
    """A delimited text table: column names, the cells of each row and their line numbers."""

    path: Path
    names: list[str]
    rows: list[list[str]]
    lines: list[int]
    delimiter: str
    preamble: list[str] = field(default_factory=list)

    @property
    def delimiter_name(self) -> str:
        """``"tab"``, ``"semicolon"``, ``"comma"`` or the character itself."""
        return {"\t": "tab", ";": "semicolon", ",": "comma"}.get(self.delimiter, self.delimiter)

    @property
    def decimal_comma(self) -> bool:
        """True if numbers may use a decimal comma (any delimiter but the comma)."""
        return self.delimiter != ","

    def find(self, *bases: str) -> int | None:
        """Index of the first column whose name (before any ``(unit)``) matches one of
        ``bases`` (compared without case, spaces and underscores), or None."""
        keys = [_split_name(n)[0] for n in self.names]
        for b in bases:
            k = re.sub(r"[\s_]+", "", b).lower()
            if k in keys:
                return keys.index(k)
        return None

    def unit(self, j: int) -> str:
        """The unit written in column ``j``'s name, ``""`` if none."""
        return _split_name(self.names[j])[1]

    def where(self, row: int | None = None, col: int | None = None) -> str:
        """``"file, line L, column 'C'"`` for error messages."""
        s = str(self.path)
        if row is not None:
            s += f", line {self.lines[row]}"
        if col is not None:
            s += f", column {self.names[col]!r}"
        return s

    def check_increasing(self, t: FloatArray, j: int | None) -> None:
        """Raise naming the line (and time column ``j``) where ``t`` fails to increase."""
        d = np.diff(t)
        bad = np.flatnonzero(~(d > 0.0))
        if bad.size:
            i = int(bad[0]) + 1
            raise MotionDataError(
                f"{self.where(i, j)}: time must strictly increase, got {float(t[i - 1])!r} "
                f"then {float(t[i])!r} s"
            )

    def strings(self, j: int) -> list[str]:
        """Column ``j`` as text cells."""
        return [r[j] if j < len(r) else "" for r in self.rows]

    def floats(self, j: int, scale: float = 1.0) -> FloatArray:
        """Column ``j`` as float64 times ``scale``; empty cells and ``NaN`` give NaN.

        Raises :class:`MotionDataError` naming the file, line and column of a cell that is not
        a number.
        """
        cells = self.strings(j)
        fixed = [c.replace(",", ".") if self.decimal_comma else c for c in cells]
        fixed = [c if c else "nan" for c in fixed]
        try:
            out = np.array(fixed, dtype=np.str_).astype(np.float64)
        except ValueError:
            for i, c in enumerate(fixed):
                try:
                    float(c)
                except ValueError:
                    raise MotionDataError(
                        f"{self.where(i, j)}: not a number: {cells[i]!r}"
                    ) from None
            raise  # pragma: no cover - numpy and float() disagree
        return out * scale if scale != 1.0 else out


def read_table(
    path: str | Path,
    comment: Sequence[str] = ("#",),
    is_header: Callable[[list[str]], bool] | None = None,
    delimiter: str | None = None,
) -> TextTable:
    """Read a delimited text file with a header row.

    Lines starting with one of ``comment`` before the header are kept as ``preamble``; later
    ones are skipped, as are blank lines. The header is the first other line (or the first one
    for which ``is_header(cells)`` is true). The delimiter is sniffed from the header (tab,
    then semicolon, then comma) unless given. Cells are stripped of spaces and quotes; a row
    may end with extra empty cells but must not have fewer or more values than the header.

    Raises
    ------
    MotionDataError
        If there is no header or a row has the wrong number of values (naming file and line).
    """
    p = Path(path)
    raw = p.read_bytes()
    text = raw.decode("utf-8-sig", errors="replace")
    lines = text.splitlines()
    preamble: list[str] = []
    i = 0
    names: list[str] | None = None
    delim = delimiter
    while i < len(lines):
        ln = lines[i]
        i += 1
        if not ln.strip():
            continue
        if ln.lstrip().startswith(tuple(comment)):
            preamble.append(ln.strip())
            continue
        d = delim or ("\t" if "\t" in ln else ";" if ";" in ln else ",")
        cells = [c.strip().strip('"').strip() for c in next(csv.reader([ln], delimiter=d))]
        if is_header is not None and not is_header(cells):
            preamble.append(ln.strip())
            continue
        names, delim = cells, d
        break
    if names is None or delim is None:
        raise MotionDataError(f"{p}: no header row found")
    while names and not names[-1]:
        names.pop()
    rows: list[list[str]] = []
    numbers: list[int] = []
    reader = csv.reader(lines[i:], delimiter=delim)
    for k, cells in enumerate(reader, start=i + 1):
        if not cells or not "".join(cells).strip():
            continue
        if cells[0].lstrip().startswith(tuple(comment)):
            continue
        cells = [c.strip().strip('"').strip() for c in cells]
        while len(cells) > len(names) and not cells[-1]:
            cells.pop()
        if len(cells) != len(names):
            raise MotionDataError(f"{p}, line {k}: expected {len(names)} values, got {len(cells)}")
        rows.append(cells)
        numbers.append(k)
    if not rows:
        raise MotionDataError(f"{p}: no data rows after the header")
    return TextTable(p, names, rows, numbers, delim, preamble)


_CLOCK = re.compile(
    r"^\s*(?:(\d{2,4})-(\d{1,2})-(\d{1,2})[ T]+)?(\d{1,2}):(\d{1,2}):(\d{1,2}(?:[.,]\d+)?)\s*$"
)


def parse_clock(table: TextTable, j: int) -> tuple[FloatArray, datetime | None]:
    """Column ``j`` of date-times (``YYYY-MM-DD HH:MM:SS.fff``) or clock times
    (``HH:MM:SS.fff``) as seconds since the first row, and the first row's date-time.

    Clock times without a date that step back by more than 12 h are taken to have passed
    midnight. Raises :class:`MotionDataError` naming line and column of a bad cell.
    """
    cells = table.strings(j)
    out = np.empty(len(cells))
    first: datetime | None = None
    has_date = False
    for i, c in enumerate(cells):
        m = _CLOCK.match(c)
        if m is None:
            raise MotionDataError(
                f"{table.where(i, j)}: not a time (YYYY-MM-DD HH:MM:SS.fff or HH:MM:SS.fff): {c!r}"
            )
        y, mo, d, hh, mm, ss = m.groups()
        sec = float(ss.replace(",", "."))
        try:
            if y is not None:
                year = int(y) + (2000 if len(y) == 2 else 0)
                base = datetime(year, int(mo), int(d), int(hh), int(mm))
                has_date = True
            else:
                base = datetime(2000, 1, 1, int(hh), int(mm))
        except ValueError as exc:
            raise MotionDataError(f"{table.where(i, j)}: invalid time {c!r}: {exc}") from None
        stamp = base + timedelta(seconds=sec)
        if first is None:
            first = stamp
        out[i] = (stamp - first).total_seconds()
    if not has_date and out.size > 1:
        back = np.diff(out) < -43200.0
        out += 86400.0 * np.concatenate([[0], np.cumsum(back)])
    return out, (first if has_date else None)


def _vector(table: TextTable, bases: Sequence[Sequence[str]], kind: str) -> FloatArray | None:
    """Three columns (x, y, z) found by their base names, scaled to SI from the units in
    their names; None if the first is absent. Missing y or z raise."""
    cols = [table.find(*b) for b in bases]
    if cols[0] is None:
        return None
    n = len(table.rows)
    out = np.empty((n, 3))
    for k, j in enumerate(cols):
        if j is None:
            raise MotionDataError(
                f"{table.path}: column {bases[k][0]!r} is missing (found {', '.join(table.names)})"
            )
        unit = table.unit(j)
        scale = unit_scale(kind, unit, table.where(col=j)) if unit else 1.0
        out[:, k] = table.floats(j, scale)
    return out


def _nan3(n: int) -> FloatArray:
    return np.full((n, 3), np.nan)


# --- phyphox ----------------------------------------------------------------------------------


def read_phyphox(path: str | Path) -> ImuLog:
    """phyphox ``Raw Data.csv`` (comma, tab or semicolon delimited; decimal comma allowed).

    ``Time (s)`` is the time since the experiment started. ``Acceleration x/y/z (m/s^2)``
    (gravity included, i.e. specific force) becomes ``acc``; ``Linear Acceleration x/y/z``
    (gravity removed by the phone) is **not** specific force, so it goes to
    ``extra["linear_acc"]`` and leaves ``acc`` NaN. ``Gyroscope x/y/z (rad/s)`` becomes
    ``gyro``. phyphox logs have no attitude (``euler`` is NaN). Axes are the phone's: x to the
    right of the screen, y to its top, z out of the screen.
    """
    table = read_table(path)
    jt = table.find("Time")
    if jt is None:
        raise MotionDataError(f"{path}: no 'Time (s)' column (found {', '.join(table.names)})")
    t = table.floats(jt, unit_scale("time", table.unit(jt) or "s", table.where(col=jt)))
    table.check_increasing(t, jt)
    n = t.size
    acc = _vector(table, [["Acceleration x"], ["Acceleration y"], ["Acceleration z"]], "acc")
    lin = _vector(
        table,
        [["Linear Acceleration x"], ["Linear Acceleration y"], ["Linear Acceleration z"]],
        "acc",
    )
    gyro = _vector(table, [["Gyroscope x"], ["Gyroscope y"], ["Gyroscope z"]], "gyro")
    if acc is None and lin is None and gyro is None:
        raise MotionDataError(
            f"{path}: no acceleration or gyroscope columns (found {', '.join(table.names)})"
        )
    extra = {"linear_acc": lin} if lin is not None else {}
    return ImuLog(
        t,
        acc if acc is not None else _nan3(n),
        gyro if gyro is not None else _nan3(n),
        _nan3(n),
        "phyphox",
        str(path),
        extra=extra,
        stats={"rows": n, "delimiter": table.delimiter_name, "time_source": "Time (s)"},
    )


# --- Xsens ------------------------------------------------------------------------------------


def read_xsens(path: str | Path, rate_hz: float | None = None) -> ImuLog:
    """Xsens MT Manager text export: ``// `` header lines, then tab-separated columns.

    Time: ``SampleTimeFine`` ticks of 1e-4 s (unverified; the 32-bit counter's wrap is
    undone); else ``PacketCounter`` (16-bit, wrap undone) over the rate from the
    ``// Update Rate: ... Hz`` header line or ``rate_hz``; else the row index over ``rate_hz``.
    ``Acc_X/Y/Z`` [m/s^2], ``Gyr_X/Y/Z`` [rad/s, unverified], ``Roll/Pitch/Yaw`` [deg] (or,
    without them, ``Quat_q0..q3``) relative to the frame of the ``// Coordinate system:`` line
    (ENU when absent). ``NaN`` cells stay NaN.
    """
    table = read_table(path, comment=("//", "#"))
    head = "\n".join(table.preamble)
    m = re.search(r"update\s*rate\s*:\s*([0-9.]+)\s*hz", head, re.IGNORECASE)
    header_rate = float(m.group(1)) if m else None
    m = re.search(r"coordinate\s*system\s*:\s*([A-Za-z]{3})", head, re.IGNORECASE)
    frame = m.group(1).upper() if m else "ENU"
    m = re.search(r"device\s*id\s*:\s*(\S+)", head, re.IGNORECASE)
    device = m.group(1) if m else None
    n = len(table.rows)
    stats: dict[str, object] = {"rows": n}
    j_fine, j_count = table.find("SampleTimeFine"), table.find("PacketCounter")
    rate = rate_hz if rate_hz is not None else header_rate
    if j_fine is not None:
        ticks = np.unwrap(table.floats(j_fine), period=2.0**32)
        t = (ticks - ticks[0]) * 1e-4
        stats["time_source"] = "SampleTimeFine"
    elif j_count is not None and rate is not None:
        c = np.unwrap(table.floats(j_count), period=65536.0)
        t = (c - c[0]) / check_rate(rate, path)
        stats["time_source"] = "PacketCounter"
    elif rate is not None:
        t = np.arange(n) / check_rate(rate, path)
        stats["time_source"] = "rate_hz"
    else:
        raise MotionDataError(
            f"{path}: no SampleTimeFine column and no update rate; pass rate_hz= (samples/s)"
        )
    acc = _vector(table, [["Acc_X"], ["Acc_Y"], ["Acc_Z"]], "acc")
    gyro = _vector(table, [["Gyr_X"], ["Gyr_Y"], ["Gyr_Z"]], "gyro")
    j_roll = table.find("Roll")
    extra = {}
    jq = [table.find(f"Quat_q{k}") for k in range(4)]
    if all(j is not None for j in jq):
        extra["quat"] = np.column_stack([table.floats(j) for j in jq if j is not None])
    euler = _nan3(n)
    if j_roll is not None:
        rpy = _vector(table, [["Roll"], ["Pitch"], ["Yaw"]], "angle")
        if rpy is not None:  # (always: its first column, Roll, is there)
            euler = rpy if table.unit(j_roll) else rpy * _DEG
    elif "quat" in extra:
        euler = euler_from_quat(extra["quat"])
    return ImuLog(
        t,
        acc if acc is not None else _nan3(n),
        gyro if gyro is not None else _nan3(n),
        euler,
        "xsens",
        str(path),
        attitude_frame=frame,
        device=device,
        extra=extra,
        stats=stats,
    )


# --- the vessel captures and seacue's own CSV -------------------------------------------------

_CANBOAT_COLUMNS = ("t_s", "acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z")


def read_canboat_csv(path: str | Path) -> ImuLog:
    """The NMEA 2000 vessel captures (CSV with a ``#`` header; see their README).

    ``t_s`` [s], ``gyro_x/y/z`` [rad/s] (roll, pitch, yaw rate, FRD), ``roll``, ``pitch``,
    ``yaw`` (heading) [rad] relative to NED, ``sog_mps`` (speed over ground) [m/s] as
    ``extra["speed"]``. The ``acc_*`` columns are NaN in these captures, so ``has_acc`` is
    False: to use them as vehicle motion, ``to_vehicle_motion`` must be asked explicitly to
    build specific force from the attitude (and speed).
    """
    cols = read_columns_csv(path, (*_CANBOAT_COLUMNS, "roll", "pitch", "yaw"))
    stack = np.column_stack
    extra = {}
    if "sog_mps" in cols:
        extra["speed"] = cols["sog_mps"]
    start = None
    if "t_unix_s" in cols and np.isfinite(cols["t_unix_s"][0]):
        t0 = float(cols["t_unix_s"][0] - cols["t_s"][0])
        start = datetime.fromtimestamp(t0, UTC).replace(tzinfo=None)
    return ImuLog(
        cols["t_s"],
        stack([cols["acc_x"], cols["acc_y"], cols["acc_z"]]),
        stack([cols["gyro_x"], cols["gyro_y"], cols["gyro_z"]]),
        stack([cols["roll"], cols["pitch"], cols["yaw"]]),
        "canboat-csv",
        str(path),
        attitude_frame="NED",
        start_time=start,
        extra=extra,
        stats={"rows": int(cols["t_s"].size), "time_source": "t_s"},
    )


def read_seacue_csv(path: str | Path) -> ImuLog:
    """seacue's VehicleMotion CSV: ``f_*`` as ``acc``, ``omega_*`` as ``gyro`` (body FRD),
    ``roll/pitch/yaw`` relative to NED."""
    vm = VehicleMotion.from_csv(path)
    return ImuLog(
        vm.t,
        vm.f_body,
        vm.omega_body,
        vm.euler,
        "seacue",
        str(path),
        attitude_frame="NED",
        stats={"rows": len(vm), "time_source": "t"},
    )
