"""The telemetry schema: the columns and their types, the header, the Arrow schema, and the
names of the files a run writes (see :mod:`seacue.service.telemetry`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from seacue.errors import ConfigError
from seacue.link.codec import Phase, StatusState

__all__ = [
    "COLUMNS",
    "FORMAT_VERSION",
    "INPUT_MODES",
    "INT_COLUMNS",
    "NO_FEEDBACK",
    "PARQUET_ROW_GROUP",
    "PHASES",
    "STRING_COLUMNS",
    "arrow_schema",
    "config_error",
    "header_lines",
    "import_pyarrow",
    "staging_path",
]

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
INT_COLUMNS = frozenset({"input_rejected"})

#: Rows per Parquet row group when the Arrow stream is converted.
PARQUET_ROW_GROUP = 65536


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


def config_error(key: str, path: Path, what: str) -> ConfigError:
    """A :class:`~seacue.errors.ConfigError` naming ``telemetry.<key>`` and ``path``."""
    return ConfigError(f"telemetry.{key}: {what} ({path})")


def import_pyarrow() -> Any:
    """``pyarrow`` with its ``ipc`` and ``parquet`` modules loaded.

    Raises
    ------
    ConfigError
        Naming ``telemetry.format`` and the extra to install, if pyarrow is missing.
    """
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


def arrow_schema(pa: Any, header: Sequence[str]) -> Any:
    """The Arrow schema of :data:`COLUMNS`, the header lines in its metadata (key ``seacue``)."""
    fields = []
    for c in COLUMNS:
        if c in STRING_COLUMNS:
            t = pa.string()
        elif c in INT_COLUMNS:
            t = pa.int64()
        else:
            t = pa.float64()
        fields.append(pa.field(c, t))
    return pa.schema(fields, metadata={b"seacue": "\n".join(header).encode()})


def staging_path(path: Path) -> Path:
    """``FILE.arrows``: where a Parquet run's rows stream until it closes."""
    return path.with_name(path.name + ".arrows")
