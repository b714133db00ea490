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

This module writes; the columns and the header are in :mod:`seacue.service.telemetry_schema`,
reading and recovery in :mod:`seacue.service.telemetry_read`, the plot in
:mod:`seacue.service.telemetry_plot`. Their public names are importable from here too.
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

from seacue.arrays import FloatArray
from seacue.errors import ConfigError
from seacue.service.config import ServiceConfig, TelemetrySettings
from seacue.service.telemetry_plot import plot_telemetry
from seacue.service.telemetry_read import (
    read_telemetry,
    read_telemetry_header,
    recover_parquet,
    stream_rows,
)
from seacue.service.telemetry_schema import (
    COLUMNS,
    FORMAT_VERSION,
    INPUT_MODES,
    INT_COLUMNS,
    NO_FEEDBACK,
    PARQUET_ROW_GROUP,
    PHASES,
    STRING_COLUMNS,
    arrow_schema,
    config_error,
    header_lines,
    import_pyarrow,
    staging_path,
)

__all__ = [
    "COLUMNS",
    "FORMAT_VERSION",
    "INPUT_MODES",
    "NO_FEEDBACK",
    "PARQUET_ROW_GROUP",
    "PHASES",
    "STRING_COLUMNS",
    "TelemetryWriter",
    "check_telemetry",
    "header_lines",
    "open_telemetry",
    "plot_telemetry",
    "read_telemetry",
    "read_telemetry_header",
    "recover_parquet",
]

log = logging.getLogger(__name__)

_NAN6 = (math.nan,) * 6
_NAN3 = (math.nan,) * 3
#: Characters that would break a CSV line, and what they become in a string value.
_UNSAFE = str.maketrans({",": ";", "\n": " ", "\r": " ", '"': "'"})
_CSV_FMT = (
    ",".join("%s" if c in STRING_COLUMNS else ("%d" if c in INT_COLUMNS else "%r") for c in COLUMNS)
    + "\n"
)


class _Sink(Protocol):
    held: int

    def add(self, row: tuple[Any, ...]) -> None: ...
    def write(self) -> None: ...
    def take(self) -> Callable[[], None]: ...
    def discard(self) -> None: ...
    def close(self, rows: int) -> None: ...


class _CsvSink:
    """CSV: each row is formatted when it is added (one C-level ``%`` per tick, a steady cost
    instead of a burst at the write); a write is one ``write`` of the joined lines."""

    def __init__(self, path: Path, header: Sequence[str]) -> None:
        try:
            self.fh = open(path, "w", encoding="utf-8", newline="")
        except OSError as exc:
            raise config_error("file", path, f"cannot write the telemetry file: {exc}") from None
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
        elif name in INT_COLUMNS:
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


class _ArrowSink:
    """Arrow IPC stream to ``FILE.arrows``, converted to Parquet ``FILE`` at close."""

    def __init__(self, path: Path, header: Sequence[str]) -> None:
        self.pa = pa = import_pyarrow()
        self.path = path
        self.staging = staging_path(path)
        if stream_rows(self.staging) > 0:
            raise config_error(
                "file",
                self.staging,
                "holds the rows of an earlier run that did not finish: convert it with "
                f"`python -m seacue.service.recover {path}` or delete it",
            )
        if path.is_dir():
            raise config_error("file", path, "is a directory")
        self.schema = arrow_schema(pa, header)
        self._types = [f.type for f in self.schema]
        try:
            self.fh = pa.OSFile(str(self.staging), "wb")
        except OSError as exc:
            raise config_error("file", path, f"cannot write the telemetry file: {exc}") from None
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
        elif name in INT_COLUMNS:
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
        import_pyarrow()
    elif settings.format != "csv":
        raise ConfigError(f"telemetry.format: {settings.format!r} is not one of csv, parquet")
    p = Path(settings.file)
    d = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise config_error("file", p, "is a directory")
    if not d.is_dir():
        raise config_error("file", p, f"directory {d} does not exist")
    if not os.access(d, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise config_error("file", p, "not writable")
