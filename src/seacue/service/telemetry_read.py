"""Reading telemetry files back (CSV, Parquet, or the Arrow stream of a cut Parquet run) and
converting a cut run's stream to Parquet (see :mod:`seacue.service.telemetry`)."""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seacue.errors import SeacueError
from seacue.service.telemetry_schema import (
    INT_COLUMNS,
    PARQUET_ROW_GROUP,
    STRING_COLUMNS,
    import_pyarrow,
    staging_path,
)

__all__ = ["read_telemetry", "read_telemetry_header", "recover_parquet", "stream_rows"]

log = logging.getLogger(__name__)


def stream_rows(path: Path) -> int:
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
            elif name in INT_COLUMNS:
                out[name] = np.array([int(v) for v in c], dtype=np.int64)
            else:
                out[name] = np.array([float(v) for v in c], dtype=np.float64)
        except ValueError as exc:
            raise SeacueError(f"{path}, column {name!r}: {exc}") from None
    return header, out


def _read(path: str | Path) -> tuple[list[str], dict[str, NDArray[Any]]]:
    p = Path(path)
    if not p.exists() and staging_path(p).exists():
        p = staging_path(p)  # a Parquet run that was cut: its stream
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
    pa = import_pyarrow()
    import pyarrow.parquet as pq

    p = Path(path)
    src = staging_path(p)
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
