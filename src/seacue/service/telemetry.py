"""Per-tick telemetry, streamed to a CSV file or (through an Arrow IPC stream) to Parquet.

Columns (:data:`COLUMNS`, in this order): ``t`` [s] since start; vehicle ``f_x f_y f_z``
[m/s^2], ``omega_x omega_y omega_z`` [rad/s], ``roll pitch yaw`` [rad] (the last sample the
washout used, NaN before the first); ``source_age`` [s]; ``cue_gain`` [0-1] (1 = full cue,
0 = faded to neutral); the limited pose ``pose_x pose_y pose_z`` [m], ``pose_roll pose_pitch
pose_yaw`` [rad] (before the actuator rate limiter, whose output is the lengths); ``phase``
(one of :data:`PHASES`); commanded lengths ``cmd_l1..cmd_l6`` [m]; from the newest rig
feedback ``fb_l1..fb_l6`` [m] (NaN before the first) and ``rig_state`` (a
:class:`~seacue.link.codec.StatusState` name, ``"NONE"`` before the first feedback);
``compute_us`` [us], the previous tick's compute time; ``input_age`` [s], the age of the
newest accepted input sample; ``input_mode`` (one of :data:`INPUT_MODES`); ``gate`` (the last
gate's interventions this tick, reasons joined by ``+``, ``""`` if none); ``refusal`` (the
codec's refusal reason this tick, ``""`` if none); ``input_rejected`` (rejected input samples
so far).

Streaming (:class:`TelemetryWriter`): the file is opened, and its header written, when the
writer is made, so that a bad path or a missing dependency is found before the rig is driven.
Each tick's row goes into a small buffer (:attr:`TelemetryWriter.max_rows` rows); the buffer
is written to the file and flushed whenever ``flush_s`` [s] of tick time have passed since the
last write, or when it is full. Memory does not grow with the run's length.

- CSV: ``#`` header lines, the column names, then one line per tick; floats as Python's
  shortest round-trip repr (``nan`` for missing values). After a kill -9 the file holds every
  row up to the last write (no fsync is needed for that: written data is in the kernel's page
  cache once ``write`` returns; only a power loss before the kernel writes it back could lose
  it, and :meth:`TelemetryWriter.close` fsyncs). A line cut by the kill is skipped by
  :func:`read_telemetry`. :meth:`~TelemetryWriter.close` appends ``# end of telemetry``.
- Parquet: a Parquet file is readable only once its footer is written, so during the run the
  rows stream to ``FILE.arrows``, an Arrow IPC stream (one record batch per write; readable up
  to the last complete batch after a kill), and :meth:`~TelemetryWriter.close` converts it to
  ``FILE`` (row groups of up to :data:`PARQUET_ROW_GROUP` rows, read batch by batch, so the
  conversion's memory is bounded too) and removes ``FILE.arrows``. After a kill,
  :func:`read_telemetry` reads ``FILE.arrows`` when ``FILE`` is missing, and
  ``python -m seacue.service.recover FILE`` (:func:`recover_parquet`) converts it.
  A run refuses to start while ``FILE.arrows`` holds rows of an earlier run.

The header (``#`` lines for CSV; key ``seacue`` of the schema metadata for Arrow and Parquet)
holds the format version, the units and string values, and the whole config the run used, so
a telemetry file says how it was made.
"""

from __future__ import annotations

import logging
import math
import os
import queue
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from seacue.arrays import FloatArray
from seacue.errors import ConfigError, SeacueError
from seacue.link.codec import Phase, StatusState
from seacue.service.config import ServiceConfig, TelemetrySettings

__all__ = [
    "COLUMNS",
    "FORMAT_VERSION",
    "INPUT_MODES",
    "NO_FEEDBACK",
    "PHASES",
    "STRING_COLUMNS",
    "TelemetryWriter",
    "check_telemetry",
    "open_telemetry",
    "plot_telemetry",
    "read_telemetry",
    "read_telemetry_header",
    "recover_parquet",
]

log = logging.getLogger(__name__)

FORMAT_VERSION = "seacue telemetry v3"

#: The values of the ``phase`` column.
PHASES = tuple(p.value for p in Phase)
#: The values of the ``input_mode`` column.
INPUT_MODES = ("interpolate", "extrapolate", "hold", "ship", "replay")
#: ``rig_state`` before the first feedback (the other values are StatusState names).
NO_FEEDBACK = "NONE"

COLUMNS: tuple[str, ...] = (
    *("t", "f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z", "roll", "pitch", "yaw"),
    *("source_age", "cue_gain"),
    *("pose_x", "pose_y", "pose_z", "pose_roll", "pose_pitch", "pose_yaw", "phase"),
    *(f"cmd_l{i}" for i in range(1, 7)),
    *(f"fb_l{i}" for i in range(1, 7)),
    *("rig_state", "compute_us"),
    *("input_age", "input_mode", "gate", "refusal", "input_rejected"),
)
#: Columns holding strings (the others are float64, ``input_rejected`` int64).
STRING_COLUMNS = frozenset({"phase", "rig_state", "input_mode", "gate", "refusal"})
_INT_COLUMNS = frozenset({"input_rejected"})

#: Rows per Parquet row group when the Arrow stream is converted.
PARQUET_ROW_GROUP = 65536

_NAN6 = (math.nan,) * 6
_NAN3 = (math.nan,) * 3
#: Characters that would break a CSV line, and what they become in a string value.
_UNSAFE = str.maketrans({",": ";", "\n": " ", "\r": " ", '"': "'"})
_CSV_FMT = (
    ",".join(
        "%s" if c in STRING_COLUMNS else ("%d" if c in _INT_COLUMNS else "%r") for c in COLUMNS
    )
    + "\n"
)


def header_lines(origin: str = "", config_text: str = "") -> list[str]:
    """The telemetry header: format version, units, string values, the config."""
    lines = [
        FORMAT_VERSION,
        "units: SI (t, source_age, input_age [s]; f_* [m/s^2]; omega_* [rad/s]; roll pitch yaw "
        "pose_roll pose_pitch pose_yaw [rad]; pose_x pose_y pose_z cmd_l* fb_l* [m]; "
        "compute_us [us]; cue_gain [0-1]; input_rejected [count, cumulative]); nan = none yet",
        "strings: phase " + "|".join(PHASES) + "; rig_state " + NO_FEEDBACK + " (no feedback "
        "yet)|"
        + "|".join(s.name for s in StatusState)
        + "; input_mode "
        + "|".join(INPUT_MODES)
        + "; gate (reasons joined by +) and refusal: '' = none",
    ]
    if origin or config_text:
        lines.append(f"config {origin}:")
        lines += [f"  {ln}" for ln in config_text.splitlines()]
    return lines


class _Sink(Protocol):
    held: int

    def add(self, row: tuple[Any, ...]) -> None: ...
    def write(self) -> None: ...
    def take(self) -> Callable[[], None]: ...
    def discard(self) -> None: ...
    def close(self, rows: int) -> None: ...


def _config_error(key: str, path: Path, what: str) -> ConfigError:
    return ConfigError(f"telemetry.{key}: {what} ({path})")


def _import_pyarrow() -> Any:
    try:
        import pyarrow as pa
        import pyarrow.ipc
        import pyarrow.parquet
    except ImportError:
        raise ConfigError(
            "telemetry.format = 'parquet' needs pyarrow, which is not installed: "
            "pip install 'seacue[parquet]' (or use format = 'csv')"
        ) from None
    return pa


class _CsvSink:
    """CSV: each row is formatted when it is added (one C-level ``%`` per tick, a steady cost
    instead of a burst at the write); a write is one ``write`` of the joined lines."""

    def __init__(self, path: Path, header: Sequence[str]) -> None:
        try:
            self.fh = open(path, "w", encoding="utf-8", newline="")
        except OSError as exc:
            raise _config_error("file", path, f"cannot write the telemetry file: {exc}") from None
        self.fh.write("".join(f"# {ln}\n" for ln in header) + ",".join(COLUMNS) + "\n")
        self.fh.flush()
        self._lines: list[str] = []
        self.held = 0

    def add(self, row: tuple[Any, ...]) -> None:
        try:
            self._lines.append(_CSV_FMT % row)
        except (TypeError, ValueError):  # a value of the wrong type: coerce it
            self._lines.append(_csv_line(row))
        self.held += 1

    def write(self) -> None:
        self.take()()

    def take(self) -> Callable[[], None]:
        """The buffered rows as one write to run (here or on the writer thread)."""
        text = "".join(self._lines)
        self.discard()
        fh = self.fh

        def write() -> None:
            fh.write(text)
            fh.flush()

        return write

    def discard(self) -> None:
        self._lines = []
        self.held = 0

    def close(self, rows: int) -> None:
        self.fh.write(f"# end of telemetry: {rows} rows\n")
        self.fh.flush()
        os.fsync(self.fh.fileno())
        self.fh.close()


def _csv_line(row: Sequence[Any]) -> str:
    """One CSV line from ``row``, coercing each value to its column's type."""
    cells = []
    for name, v in zip(COLUMNS, row, strict=True):
        if name in STRING_COLUMNS:
            cells.append(str(v).translate(_UNSAFE))
        elif name in _INT_COLUMNS:
            try:
                cells.append(str(int(v)))
            except (TypeError, ValueError, OverflowError):
                cells.append("-1")
        else:
            try:
                cells.append(repr(float(v)))
            except (TypeError, ValueError):
                cells.append("nan")
    return ",".join(cells) + "\n"


def _arrow_schema(pa: Any, header: Sequence[str]) -> Any:
    fields = []
    for c in COLUMNS:
        if c in STRING_COLUMNS:
            t = pa.string()
        elif c in _INT_COLUMNS:
            t = pa.int64()
        else:
            t = pa.float64()
        fields.append(pa.field(c, t))
    return pa.schema(fields, metadata={b"seacue": "\n".join(header).encode()})


def _staging(path: Path) -> Path:
    return path.with_name(path.name + ".arrows")


class _ArrowSink:
    """Arrow IPC stream to ``FILE.arrows``, converted to Parquet ``FILE`` at close."""

    def __init__(self, path: Path, header: Sequence[str]) -> None:
        self.pa = pa = _import_pyarrow()
        self.path = path
        self.staging = _staging(path)
        if _stream_rows(self.staging) > 0:
            raise _config_error(
                "file",
                self.staging,
                "holds the rows of an earlier run that did not finish: convert it with "
                f"`python -m seacue.service.recover {path}` or delete it",
            )
        if path.is_dir():
            raise _config_error("file", path, "is a directory")
        self.schema = _arrow_schema(pa, header)
        self._types = [f.type for f in self.schema]
        try:
            self.fh = pa.OSFile(str(self.staging), "wb")
        except OSError as exc:
            raise _config_error("file", path, f"cannot write the telemetry file: {exc}") from None
        self.writer = pa.ipc.new_stream(self.fh, self.schema)
        self.fh.flush()
        self._pending: list[tuple[Any, ...]] = []
        self.held = 0

    def add(self, row: tuple[Any, ...]) -> None:
        self._pending.append(row)
        self.held += 1

    def _batch(self, rows: list[tuple[Any, ...]]) -> Any:
        """``rows`` as one record batch (at the write: the cost is mostly per column, about
        10 us each here, so converting fewer rows at a time would cost more)."""
        pa = self.pa
        try:
            cols = list(zip(*rows, strict=True))
            arrays = [pa.array(c, type=t) for c, t in zip(cols, self._types, strict=True)]
        except (TypeError, ValueError, pa.ArrowException):  # a value of the wrong type
            cols = list(zip(*[_coerce(r) for r in rows], strict=True))
            arrays = [pa.array(c, type=t) for c, t in zip(cols, self._types, strict=True)]
        return pa.RecordBatch.from_arrays(arrays, schema=self.schema)

    def write(self) -> None:
        self.take()()

    def take(self) -> Callable[[], None]:
        """The buffered rows as one write to run (here or on the writer thread): the
        conversion to Arrow is part of it, so the tick only hands the rows over."""
        rows = self._pending
        self.discard()

        def write() -> None:
            if rows:
                self.writer.write_batch(self._batch(rows))  # one message per write
                self.fh.flush()

        return write

    def discard(self) -> None:
        self._pending = []
        self.held = 0

    def close(self, rows: int) -> None:
        self.writer.close()
        self.fh.close()
        recover_parquet(self.path)


def _floats(values: Any, n: int) -> list[float]:
    """``n`` floats from ``values`` (``nan`` where a value is missing or not a number)."""
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        return [math.nan] * n
    return (out + [math.nan] * n)[:n]


def _int(value: Any) -> int:
    try:
        return int(value)
    except (TypeError, ValueError, OverflowError):
        return -1


def _coerce(row: Sequence[Any]) -> tuple[Any, ...]:
    out: list[Any] = []
    for name, v in zip(COLUMNS, row, strict=True):
        if name in STRING_COLUMNS:
            out.append(str(v))
        elif name in _INT_COLUMNS:
            try:
                out.append(int(v))
            except (TypeError, ValueError, OverflowError):
                out.append(-1)
        else:
            try:
                out.append(float(v))
            except (TypeError, ValueError):
                out.append(math.nan)
    return tuple(out)


class TelemetryWriter:
    """Streams telemetry rows to a file (see the module notes).

    Parameters
    ----------
    path : str or Path
        The telemetry file.
    fmt : str
        ``"csv"`` or ``"parquet"``.
    header : sequence of str
        Header lines (:func:`header_lines`).
    flush_s : float
        Rows are written and flushed at least every ``flush_s`` [s] of tick time.
    max_rows : int
        Rows buffered at most; a full buffer is written at once.
    background : bool
        Write on a thread of its own (the service's tick then only hands the rows over: a
        write that waits for the disk cannot make it miss its deadline); False writes in the
        caller, as tests that read the file after each write need.

    Raises
    ------
    ConfigError
        Naming ``telemetry.file`` and the path if the file cannot be written, or
        ``telemetry.format`` if the format is unknown or needs pyarrow and it is missing.
    """

    def __init__(
        self,
        path: str | Path,
        fmt: str = "csv",
        header: Sequence[str] = (),
        flush_s: float = 1.0,
        max_rows: int = 256,
        background: bool = False,
    ) -> None:
        self.path = Path(path)
        self.format = fmt
        if fmt == "csv":
            self._sink: _Sink = _CsvSink(self.path, header)
        elif fmt == "parquet":
            self._sink = _ArrowSink(self.path, header)
        else:
            raise ConfigError(f"telemetry.format: {fmt!r} is not one of csv, parquet")
        self.flush_s = float(flush_s)
        self.max_rows = max(1, int(max_rows))
        self._next_flush = -math.inf
        #: rows written to the file
        self.rows = 0
        #: rows that could not be written (after a write error); kept for the summary
        self.overflow = 0
        #: the write error that stopped the telemetry, if any
        self.error: str | None = None
        self.closed = False
        self._coerced = False
        self._queue: queue.SimpleQueue[tuple[Callable[[], None], int] | None] | None = None
        self._thread: threading.Thread | None = None
        if background:
            self._queue = queue.SimpleQueue()
            self._thread = threading.Thread(
                target=self._write_loop, name="seacue-telemetry", daemon=True
            )
            self._thread.start()

    def _write_loop(self) -> None:
        q = self._queue
        assert q is not None
        while True:
            item = q.get()
            if item is None:
                return
            write, n = item
            if self.error is not None:
                self.overflow += n
                continue
            try:
                write()
                self.rows += n
            except Exception as exc:  # a full disk must not stop the loop: count what is lost
                self._fail(exc, n, discard=False)  # (the tick owns the buffer)

    @property
    def buffered(self) -> int:
        """Rows held in memory, not yet written."""
        return self._sink.held

    def add(self, row: tuple[Any, ...]) -> None:
        """Append one row: values in :data:`COLUMNS` order, Python floats, ints and strings
        (``row[0]`` is the tick time [s])."""
        if self.error is not None or self.closed:
            self.overflow += 1
            return
        sink = self._sink
        held = sink.held
        try:
            sink.add(row)
        except Exception as exc:  # never into the real-time loop: count what is lost
            self._fail(exc, held + 1)
            return
        if row[0] >= self._next_flush or sink.held >= self.max_rows:
            self.flush()
            self._next_flush = row[0] + self.flush_s

    def _fail(self, exc: Exception, lost: int, discard: bool = True) -> None:
        self.error = f"{type(exc).__name__}: {exc}"
        self.overflow += lost
        if discard:
            self._sink.discard()
        log.error(
            "telemetry %s: writing failed (%s); later rows are counted, not written",
            self.path,
            self.error,
        )

    def record(
        self,
        t: float,
        sample: tuple[FloatArray, FloatArray, FloatArray] | None,
        source_age: float,
        cue_gain: float,
        pose: FloatArray,
        phase: str,
        lengths: FloatArray,
        fb_lengths: FloatArray | None,
        rig_state: str,
        compute_us: float,
        input_age: float,
        input_mode: str,
        gate: str,
        refusal: str,
        input_rejected: int,
    ) -> None:
        """Record one tick (units as in :data:`COLUMNS`; arrays are copied as floats). Never
        raises: a value of the wrong kind is recorded as ``nan`` (``""`` for a string, -1
        for the count) and logged once."""
        try:
            if sample is None:
                s: tuple[float, ...] = _NAN3 * 3
            else:
                s = (*sample[0].tolist(), *sample[1].tolist(), *sample[2].tolist())
            if gate and ("," in gate or "\n" in gate or '"' in gate):
                gate = gate.translate(_UNSAFE)
            if refusal and ("," in refusal or "\n" in refusal or '"' in refusal):
                refusal = refusal.translate(_UNSAFE)
            row = (
                float(t),
                *s,
                float(source_age),
                float(cue_gain),
                *pose.tolist(),
                phase,
                *lengths.tolist(),
                *(_NAN6 if fb_lengths is None else fb_lengths.tolist()),
                rig_state,
                float(compute_us),
                float(input_age),
                input_mode,
                gate,
                refusal,
                int(input_rejected),
            )
        except Exception as exc:
            if not self._coerced:
                log.warning("telemetry: a value of the wrong kind (%s): recorded as nan", exc)
                self._coerced = True
            f = _floats
            samp = (None, None, None) if sample is None else tuple(sample)
            row = (
                *f((t,), 1),
                *f(samp[0], 3),
                *f(samp[1], 3),
                *f(samp[2], 3),
                *f((source_age, cue_gain), 2),
                *f(pose, 6),
                str(phase),
                *f(lengths, 6),
                *f(fb_lengths, 6),
                str(rig_state),
                *f((compute_us, input_age), 2),
                str(input_mode),
                str(gate).translate(_UNSAFE),
                str(refusal).translate(_UNSAFE),
                _int(input_rejected),
            )
        self.add(row)

    def flush(self) -> None:
        """Write the buffered rows and flush the file (with ``background``: hand them to the
        writer thread)."""
        n = self._sink.held
        if n == 0 or self.closed:
            return
        if self.error is not None:  # (a write on the thread failed: count, do not write)
            self.overflow += n
            self._sink.discard()
            return
        try:
            write = self._sink.take()
        except Exception as exc:
            self._fail(exc, n)
            return
        if self._queue is not None:
            self._queue.put((write, n))
            return
        try:
            write()
            self.rows += n
        except Exception as exc:  # a full disk must not stop the loop: count what is lost
            self._fail(exc, n)

    def close(self) -> None:
        """Write what is buffered and close the file (Parquet: convert the stream). Idempotent."""
        if self.closed:
            return
        self.flush()
        if self._queue is not None and self._thread is not None:
            self._queue.put(None)  # after every write handed over
            self._thread.join()
        self.closed = True
        try:
            self._sink.close(self.rows)
        except Exception as exc:
            self.error = self.error or f"{type(exc).__name__}: {exc}"
            log.error("telemetry %s: closing failed: %s", self.path, exc)


def open_telemetry(cfg: ServiceConfig) -> TelemetryWriter | None:
    """The writer of a :class:`~seacue.service.config.ServiceConfig`'s ``[telemetry]`` (None
    when ``file`` is unset); the header holds the config's origin and text."""
    te = cfg.telemetry
    if not te.file:
        return None
    header = header_lines(str(cfg.origin), str(cfg.text))
    rate = float(cfg.rate_hz)
    # A buffer of one flush period, at most 256 rows (0.128 s at 2000 Hz): each write stays
    # short inside the tick that makes it.
    max_rows = max(1, min(256, math.ceil(te.flush_s * rate) + 1))
    return TelemetryWriter(te.file, te.format, header, te.flush_s, max_rows, background=True)


def check_telemetry(settings: TelemetrySettings) -> None:
    """Check ``[telemetry]`` without touching an existing file: the format's dependency, the
    directory exists and is writable, the path is not a directory.

    Raises
    ------
    ConfigError
        Naming ``telemetry.format`` or ``telemetry.file`` and the path.
    """
    if not settings.file:
        return
    if settings.format == "parquet":
        _import_pyarrow()
    elif settings.format != "csv":
        raise ConfigError(f"telemetry.format: {settings.format!r} is not one of csv, parquet")
    p = Path(settings.file)
    d = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise _config_error("file", p, "is a directory")
    if not d.is_dir():
        raise _config_error("file", p, f"directory {d} does not exist")
    if not os.access(d, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise _config_error("file", p, "not writable")


# -- reading ---------------------------------------------------------------------------------


def _stream_rows(path: Path) -> int:
    """Rows in an Arrow IPC stream file (0 if it is missing or has no complete batch)."""
    if not path.exists():
        return 0
    try:
        import pyarrow as pa
    except ImportError:
        return 1 if path.stat().st_size > 0 else 0  # cannot look: assume it holds rows
    n = 0
    try:
        with pa.OSFile(str(path), "rb") as fh:
            reader = pa.ipc.open_stream(fh)
            for batch in reader:
                n += batch.num_rows
    except (pa.ArrowException, OSError):
        pass
    return n


def _read_stream(path: Path) -> tuple[list[str], dict[str, NDArray[Any]]]:
    import pyarrow as pa

    batches = []
    with pa.OSFile(str(path), "rb") as fh:
        try:
            reader = pa.ipc.open_stream(fh)
        except pa.ArrowException as exc:
            raise SeacueError(f"{path}: not a telemetry stream: {exc}") from None
        schema = reader.schema
        try:
            for b in reader:
                batches.append(b)
        except (pa.ArrowException, OSError):
            log.warning("%s: the last batch is incomplete (the run was cut): skipped", path)
    table = pa.Table.from_batches(batches, schema=schema)
    return _meta_header(schema), _table_columns(table)


def _meta_header(schema: Any) -> list[str]:
    meta = schema.metadata or {}
    return meta.get(b"seacue", b"").decode().splitlines()


def _table_columns(table: Any) -> dict[str, NDArray[Any]]:
    out: dict[str, NDArray[Any]] = {}
    for name in table.column_names:
        col = table.column(name)
        if name in STRING_COLUMNS:
            out[name] = np.array(col.to_pylist(), dtype=object)
        else:
            out[name] = col.to_numpy()
    return out


def _read_csv(path: Path) -> tuple[list[str], dict[str, NDArray[Any]]]:
    with open(path, encoding="utf-8", newline="") as fh:
        text = fh.read()
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    elif lines:  # the last line has no newline: cut by a kill during the write
        log.warning("%s: the last line is incomplete (the run was cut): skipped", path)
        lines.pop()
    header: list[str] = []
    k = 0
    while k < len(lines) and lines[k].startswith("#"):
        header.append(lines[k][2:] if lines[k].startswith("# ") else lines[k][1:])
        k += 1
    if k == len(lines):
        raise SeacueError(f"{path}: no column row found")
    names = lines[k].split(",")
    rows = [ln.split(",") for ln in lines[k + 1 :] if ln and not ln.startswith("#")]
    for i, r in enumerate(rows):
        if len(r) != len(names):
            raise SeacueError(
                f"{path}: a row has {len(r)} values, not {len(names)} (data row {i + 1})"
            )
    cols = list(zip(*rows, strict=True)) if rows else [()] * len(names)
    out: dict[str, NDArray[Any]] = {}
    for name, c in zip(names, cols, strict=True):
        try:
            if name in STRING_COLUMNS:
                out[name] = np.array(c, dtype=object)
            elif name in _INT_COLUMNS:
                out[name] = np.array([int(v) for v in c], dtype=np.int64)
            else:
                out[name] = np.array([float(v) for v in c], dtype=np.float64)
        except ValueError as exc:
            raise SeacueError(f"{path}, column {name!r}: {exc}") from None
    return header, out


def _read(path: str | Path) -> tuple[list[str], dict[str, NDArray[Any]]]:
    p = Path(path)
    if not p.exists() and _staging(p).exists():
        p = _staging(p)  # a Parquet run that was cut: its stream
    if not p.exists():
        raise SeacueError(f"{p}: no such telemetry file")
    with open(p, "rb") as fh:
        magic = fh.read(8)
    if magic[:4] == b"PAR1":
        try:
            import pyarrow.parquet as pq
        except ImportError:
            raise SeacueError(f"{p}: reading Parquet needs pyarrow") from None
        pf = pq.ParquetFile(str(p))
        return _meta_header(pf.schema_arrow), _table_columns(pf.read())
    if magic[:4] in (b"\xff\xff\xff\xff",) or p.suffix == ".arrows":
        return _read_stream(p)
    return _read_csv(p)


def read_telemetry(path: str | Path) -> dict[str, NDArray[Any]]:
    """The columns of a telemetry file (CSV, Parquet, or the Arrow stream of a cut Parquet
    run): float64 arrays, ``input_rejected`` int64, the string columns object arrays.

    Raises
    ------
    SeacueError
        If the file is missing or malformed (naming it).
    """
    return _read(path)[1]


def read_telemetry_header(path: str | Path) -> list[str]:
    """The header lines of a telemetry file (without ``#``)."""
    return _read(path)[0]


def recover_parquet(path: str | Path) -> int:
    """Convert ``FILE.arrows`` (the Arrow stream of a Parquet run) to the Parquet ``FILE``,
    batch by batch, and remove the stream. Returns the number of rows."""
    pa = _import_pyarrow()
    import pyarrow.parquet as pq

    p = Path(path)
    src = _staging(p)
    tmp = p.with_name(p.name + ".tmp")
    n = 0
    if not src.exists():
        raise SeacueError(f"{src}: no such file (nothing to recover)")
    with pa.OSFile(str(src), "rb") as fh:
        try:
            reader = pa.ipc.open_stream(fh)
        except pa.ArrowException as exc:
            raise SeacueError(f"{src}: no telemetry stream to recover: {exc}") from None
        pending: list[Any] = []
        size = 0
        with pq.ParquetWriter(str(tmp), reader.schema) as out:
            try:
                for b in reader:
                    pending.append(b)
                    size += b.num_rows
                    if size >= PARQUET_ROW_GROUP:
                        out.write_table(pa.Table.from_batches(pending, schema=reader.schema))
                        n += size
                        pending, size = [], 0
            except (pa.ArrowException, OSError):
                log.warning("%s: the last batch is incomplete (the run was cut): skipped", src)
            if pending or n == 0:
                out.write_table(pa.Table.from_batches(pending, schema=reader.schema))
                n += size
    os.replace(tmp, p)
    src.unlink()
    return n


# -- plotting --------------------------------------------------------------------------------

#: Colours of the phases shaded behind the cue gain.
_PHASE_COLORS = {
    "connecting": "0.85",
    "ready": "0.75",
    "engaging": "tab:olive",
    "soft_start": "tab:green",
    "park_fade": "tab:purple",
    "parking": "tab:brown",
    "parked": "0.6",
    "fault": "tab:red",
}


def _phase_spans(t: FloatArray, phase: NDArray[Any]) -> list[tuple[str, float, float]]:
    spans: list[tuple[str, float, float]] = []
    if t.size == 0:
        return spans
    start = 0
    for k in range(1, t.size + 1):
        if k == t.size or phase[k] != phase[start]:
            end = t[k] if k < t.size else t[-1]
            spans.append((str(phase[start]), float(t[start]), float(end)))
            start = k
    return spans


def plot_telemetry(
    columns: dict[str, NDArray[Any]],
    stroke: tuple[float, float],
    path: str | Path,
    title: str = "seacue run",
) -> Any:
    """PNG of a run: ship and platform attitude [deg]; the cue gain [0-1] with the phases;
    platform position [m]; commanded and measured actuator lengths against the stroke [m].

    Returns the matplotlib Figure (closed: for inspection).

    Raises
    ------
    SeacueError
        If matplotlib is not installed (``pip install seacue[plot]``).
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - matplotlib is in the dev extra
        raise SeacueError("plots need matplotlib: pip install 'seacue[plot]'") from None
    t = np.asarray(columns["t"], dtype=float)
    fig, axes = plt.subplots(
        4,
        1,
        figsize=(13, 11),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [3, 1.4, 2, 3]},
    )
    fig.suptitle(f"{title}: telemetry over {t[-1] - t[0] if t.size else 0.0:.1f} s")
    outside = {"loc": "upper left", "bbox_to_anchor": (1.005, 1.0), "fontsize": "small"}
    ax = axes[0]
    for name, color in (("roll", "tab:blue"), ("pitch", "tab:orange")):
        ax.plot(t, np.degrees(columns[name]), color=color, label=f"ship {name}")
        ax.plot(
            t, np.degrees(columns[f"pose_{name}"]), color=color, ls="--", label=f"platform {name}"
        )
    ax.set_ylabel("angle [deg]")
    ax.set_title("Ship attitude (solid) and platform attitude (dashed)")
    ax.legend(**outside)
    ax = axes[1]
    phase = columns.get("phase")
    if phase is not None and phase.dtype == object:
        seen: set[str] = set()
        for name, a, b in _phase_spans(t, phase):
            if name == "running" or name not in _PHASE_COLORS:
                continue
            ax.axvspan(
                a,
                b,
                color=_PHASE_COLORS[name],
                alpha=0.3,
                lw=0,
                label=None if name in seen else f"phase {name}",
            )
            seen.add(name)
    ax.plot(t, columns["cue_gain"], color="k", lw=1.2, label="cue gain")
    ax.set_ylim(-0.05, 1.1)
    ax.set_ylabel("cue gain [0-1]")
    ax.set_title("Cue gain (1 = full cue, 0 = neutral); shaded: the phases other than running")
    ax.legend(**outside)
    ax = axes[2]
    for name in ("pose_x", "pose_y", "pose_z"):
        ax.plot(t, columns[name], label=name.replace("pose_", "platform "))
    ax.set_ylabel("position [m]")
    ax.set_title("Platform position (limited pose)")
    ax.legend(**outside)
    ax = axes[3]
    for i in range(1, 7):
        line = ax.plot(t, columns[f"cmd_l{i}"], lw=1.0, label=f"l{i} commanded")[0]
        ax.plot(t, columns[f"fb_l{i}"], lw=1.0, ls=":", color=line.get_color())
    ax.plot([], [], color="0.3", ls=":", lw=1.0, label="measured (same colour)")
    for k, v in enumerate(stroke):
        ax.axhline(v, color="k", lw=1.5, label="stroke limits" if k == 0 else None)
    ax.set_ylabel("actuator length [m]")
    ax.set_xlabel("time [s]")
    ax.set_title("Commanded (solid) and measured (dotted) actuator lengths")
    ax.legend(**outside)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return fig
