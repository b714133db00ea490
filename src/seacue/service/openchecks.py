"""What ``seacue config check`` and ``seacue run`` open at start, checked first.

:func:`open_checks`: every file and port the run opens at start (the replay, its format,
mounting and specific-force settings; the telemetry file; key files; the motion-input port; a
serial device) and the rig codec, built as the run builds it. ``seacue run`` runs these first
and refuses to start on an error, so the two agree. :class:`Finding` is the result of every
check (:mod:`seacue.service.checks` has the others).
"""

from __future__ import annotations

import errno
import os
import socket
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seacue.errors import SeacueError
from seacue.link.registry import rig_protocol
from seacue.service.config import ServiceConfig

__all__ = ["Finding", "open_checks"]


@dataclass(frozen=True)
class Finding:
    """One finding: ``level`` (``"error"`` or ``"warning"``), the config ``keys`` it is
    about (``table.key``; a key of the rig's own file is prefixed with that file) and a
    one-sentence ``message``."""

    level: str
    keys: tuple[str, ...]
    message: str

    def as_dict(self) -> dict[str, Any]:
        """As JSON: ``{"level", "keys", "message"}``."""
        return {"level": self.level, "keys": list(self.keys), "message": self.message}

    def __str__(self) -> str:
        return f"{self.level} [{', '.join(self.keys)}]: {self.message}"


def _err(keys: tuple[str, ...], message: str) -> Finding:
    return Finding("error", keys, message)


def _warn(keys: tuple[str, ...], message: str) -> Finding:
    return Finding("warning", keys, message)


def _replay(cfg: ServiceConfig) -> list[Finding]:
    from seacue.service.sources import load_replay

    s = cfg.source
    path = s.file
    out: list[Finding] = []
    try:
        motion = load_replay(s, cfg.rate_hz)
    except IsADirectoryError:
        return [_err(("source.replay.file",), f"{path} is a folder, not a recording")]
    except OSError as exc:
        return [_err(("source.replay.file",), f"cannot read {path}: {exc.strerror or exc}")]
    except UnicodeDecodeError as exc:
        return [
            _err(
                ("source.replay.file", "source.replay.format"),
                f"{path} is not UTF-8 text (byte {exc.start}: {exc.reason}) and no binary "
                "format was recognised; give source.replay.format (docs/imu.md)",
            )
        ]
    except (SeacueError, ValueError) as exc:
        text = str(exc)
        if text.startswith("source.replay."):
            key = text.split(":", 1)[0]
        elif text.startswith("mounting"):
            key = "source.replay.mounting"
        else:
            key = "source.replay.file"
        if not text.startswith(key) and str(path) not in text:
            text = f"{path}: {text}"
        return [_err((key,), text)]
    n = len(getattr(motion, "t", ()))
    if n < 2:
        out.append(_err(("source.replay.file",), f"{path}: a replay needs at least two samples"))
    if s.mounting is not None and s.format in ("auto", "seacue") and path and _is_seacue_csv(path):
        out.append(
            _warn(
                ("source.replay.mounting",),
                f"{path} is a seacue VehicleMotion CSV (already in vehicle axes): "
                "source.replay.mounting, specific_force and acc_sign are not used",
            )
        )
    return out


def _is_seacue_csv(path: str) -> bool:
    from seacue.errors import MotionDataError
    from seacue.motion import VehicleMotion

    try:
        VehicleMotion.from_csv(path)
    except (MotionDataError, OSError, UnicodeDecodeError, ValueError):
        return False
    return True


def _telemetry(cfg: ServiceConfig) -> list[Finding]:
    te = cfg.telemetry
    if not te.file:
        return []
    out: list[Finding] = []
    p = Path(te.file)
    if te.format == "parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            out.append(
                _err(
                    ("telemetry.format",),
                    'telemetry.format = "parquet" needs pyarrow, which is not installed '
                    '(pip install pyarrow, or format = "csv")',
                )
            )
    if p.is_dir():
        return [*out, _err(("telemetry.file",), f"{p} is a folder; give a file name")]
    existed = p.exists()
    try:
        with p.open("a", encoding="utf-8"):  # append: an existing file is not truncated
            pass
    except OSError as exc:
        why = exc.strerror or str(exc)
        if not p.parent.is_dir():
            why = f"the folder {p.parent} does not exist"
        return [*out, _err(("telemetry.file",), f"cannot write the telemetry file {p}: {why}")]
    if not existed:
        try:
            p.unlink()
        except OSError:  # pragma: no cover - just created
            pass
    return out


def _key_files(cfg: ServiceConfig) -> list[Finding]:
    from seacue.wire import load_key

    out: list[Finding] = []
    for key, path, used, why in (
        ("source.udp.key_file", cfg.source.key_file, cfg.source.kind == "udp", "source.kind"),
        (
            "link.key_file",
            getattr(cfg.link, "key_file", None),
            rig_protocol(cfg.link.protocol).keyed,
            "link.protocol",
        ),
    ):
        if not path:
            continue
        try:
            load_key(path, key)
        except SeacueError as exc:
            out.append(_err((key,), str(exc)))
            continue
        if not used:
            out.append(_warn((key, why), f"{key} is set but not used with this {why}"))
    return out


def _ports(cfg: ServiceConfig) -> list[Finding]:
    from seacue.link.transport import parse_url

    out: list[Finding] = []
    if cfg.source.kind == "udp":
        host, port = cfg.source.listen
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind((host, port))
        except OSError as exc:
            hint = " (is another seacue run using it?)" if exc.errno == errno.EADDRINUSE else ""
            out.append(
                _err(
                    ("source.udp.listen",),
                    f"cannot listen on {host}:{port}: {exc.strerror or exc}{hint}",
                )
            )
        finally:
            sock.close()
    spec = parse_url(cfg.link.url)
    if spec["kind"] == "udp" and spec.get("bind") is not None:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind(tuple(spec["bind"]))
        except OSError as exc:
            bhost, bport = spec["bind"]
            out.append(
                _err(
                    ("link.url",),
                    f"cannot bind the rig link to {bhost}:{bport} (?bind= of {cfg.link.url}): "
                    f"{exc.strerror or exc}",
                )
            )
        finally:
            sock.close()
    if spec["kind"] == "serial" and not spec["port"].startswith("loop://"):
        # Not opened: opening a serial port toggles DTR, which resets many microcontrollers.
        # A warning: a USB adapter appears when it is plugged in.
        if not os.path.exists(spec["port"]):
            out.append(
                _warn(
                    ("link.url",),
                    f"no serial device {spec['port']} (yet): seacue run cannot start until it "
                    "is there (plugged in, with permission to open it)",
                )
            )
    return out


def _codec(cfg: ServiceConfig) -> list[Finding]:
    from seacue.service.runner import make_codec

    try:
        make_codec(cfg)
    except SeacueError as exc:
        return [_err(("link.protocol", cfg.link.protocol), str(exc))]
    return []


def open_checks(cfg: ServiceConfig) -> list[Finding]:
    """The files, ports and codec the run opens at start (see the module docstring).

    Parameters
    ----------
    cfg : ServiceConfig
        A parsed config (command-line overrides applied).

    Returns
    -------
    list of Finding
    """
    out: list[Finding] = []
    if cfg.source.kind == "replay":
        out += _replay(cfg)
    out += _telemetry(cfg)
    out += _key_files(cfg)
    out += _ports(cfg)
    out += _codec(cfg)
    return out
