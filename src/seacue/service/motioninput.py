"""Vehicle-motion input from an external ship simulator: the binary v1 datagram and a JSON line.

Binary, 56 bytes, little-endian (see ``docs/protocol.md``)::

    0   4s   magic b"SQM1"
    4   u32  seq
    8   u64  t_us, sender's clock [us]
    16  3f32 specific force at the reference point, body FRD [m/s^2]
    28  3f32 angular velocity, body FRD [rad/s]
    40  3f32 roll, pitch, yaw [rad]
    52  u32  CRC-32 (zlib.crc32) of bytes 0..51

JSON line (one UTF-8 object per datagram, for quick integrations)::

    {"seq": 17, "t": 12.34, "f": [0.1, -0.2, -9.81], "omega": [0.0, 0.01, 0.002],
     "euler": [0.02, -0.01, 1.57]}

``seq`` (integer, wraps at 2^32) and ``t`` (sender's time [s]) are optional; ``f`` [m/s^2],
``omega`` [rad/s] and ``euler`` [rad] are required, three finite numbers each. Unknown keys are
rejected (a misspelt key would otherwise drop data silently).

:class:`MotionInputReceiver` applies the rules of the rig protocol: a datagram of the wrong size
or magic, with a bad CRC, a non-finite value, or a ``seq`` not newer than the last accepted one
(serial-number arithmetic) is dropped and counted by reason; it never replaces the last good
sample.
"""

from __future__ import annotations

import json
import math
import struct
import zlib
from collections import Counter
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from seacue.errors import ProtocolError
from seacue.wire import check_frame, seq_newer

__all__ = [
    "MOTION_MAGIC",
    "MOTION_SIZE",
    "MotionInputReceiver",
    "MotionMessage",
    "decode_json_motion",
    "decode_motion",
    "encode_json_motion",
    "encode_motion",
]

FloatArray = NDArray[np.float64]

MOTION_MAGIC = b"SQM1"
MOTION_SIZE = 56
_BODY = struct.Struct("<4sIQ9f")
_CRC = struct.Struct("<I")
_JSON_KEYS = {"seq", "t", "f", "omega", "euler"}


@dataclass(frozen=True)
class MotionMessage:
    """One vehicle-motion sample.

    ``seq`` is None for a JSON line without one; ``t_us`` is the sender's time [us] (None if
    not given); ``f`` [m/s^2], ``omega`` [rad/s], ``euler`` [rad] are (3,) arrays.
    """

    seq: int | None
    t_us: int | None
    f: FloatArray
    omega: FloatArray
    euler: FloatArray


def encode_motion(seq: int, t_us: int, f: object, omega: object, euler: object) -> bytes:
    """The 56-byte binary datagram (raises :class:`ProtocolError` on non-finite values)."""
    vals = [float(v) for part in (f, omega, euler) for v in part]  # type: ignore[attr-defined]
    if len(vals) != 9 or not all(math.isfinite(v) and abs(v) < 3e38 for v in vals):
        raise ProtocolError(f"motion values must be nine finite float32 numbers, got {vals}")
    body = _BODY.pack(MOTION_MAGIC, seq & 0xFFFFFFFF, t_us, *vals)
    return body + _CRC.pack(zlib.crc32(body))


def decode_motion(data: bytes) -> MotionMessage:
    """Parse a binary datagram; the error message starts with the reason (``size``,
    ``magic``, ``crc``, ``nonfinite``)."""
    check_frame(data, MOTION_SIZE, MOTION_MAGIC)
    _, seq, t_us, *v = _BODY.unpack_from(data, 0)
    if not all(math.isfinite(x) for x in v):
        raise ProtocolError(f"nonfinite: values {v}")
    a = np.array(v, dtype=np.float64)
    return MotionMessage(seq, t_us, a[0:3], a[3:6], a[6:9])


def encode_json_motion(
    f: object, omega: object, euler: object, seq: int | None = None, t: float | None = None
) -> bytes:
    """One JSON line (for tests and for senders in Python)."""
    obj: dict[str, object] = {
        "f": [float(v) for v in f],  # type: ignore[attr-defined]
        "omega": [float(v) for v in omega],  # type: ignore[attr-defined]
        "euler": [float(v) for v in euler],  # type: ignore[attr-defined]
    }
    if seq is not None:
        obj["seq"] = int(seq)
    if t is not None:
        obj["t"] = float(t)
    return (json.dumps(obj) + "\n").encode()


def _triple(obj: dict, key: str) -> FloatArray:
    v = obj.get(key)
    if not isinstance(v, list) or len(v) != 3:
        raise ProtocolError(f"json: {key!r} must be a list of three numbers, got {v!r}")
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ProtocolError(f"json: {key!r} must hold numbers, got {x!r}")
        out.append(float(x))
    a = np.array(out)
    if not np.all(np.isfinite(a)):
        raise ProtocolError(f"nonfinite: {key} {out}")
    return a


def decode_json_motion(data: bytes) -> MotionMessage:
    """Parse a JSON line; errors start with ``json`` or ``nonfinite``."""
    try:
        obj = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ProtocolError(f"json: not a JSON object ({exc})") from None
    if not isinstance(obj, dict):
        raise ProtocolError("json: expected an object")
    unknown = sorted(set(obj) - _JSON_KEYS)
    if unknown:
        raise ProtocolError(
            f"json: unknown key(s) {', '.join(unknown)}; valid: {', '.join(sorted(_JSON_KEYS))}"
        )
    seq = obj.get("seq")
    if seq is not None and (isinstance(seq, bool) or not isinstance(seq, int) or seq < 0):
        raise ProtocolError(f"json: seq must be an integer >= 0, got {seq!r}")
    t = obj.get("t")
    t_us = None
    if t is not None:
        if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t) or t < 0:
            raise ProtocolError(f"json: t must be a finite time >= 0 s, got {t!r}")
        t_us = int(t * 1e6)
    return MotionMessage(
        None if seq is None else seq & 0xFFFFFFFF,
        t_us,
        _triple(obj, "f"),
        _triple(obj, "omega"),
        _triple(obj, "euler"),
    )


class MotionInputReceiver:
    """Validates vehicle-motion datagrams (binary v1 or JSON line); counts what it drops.

    Attributes
    ----------
    rejected : collections.Counter
        Drops by reason: ``size``, ``magic``, ``crc``, ``nonfinite``, ``json``, ``stale``.
    accepted : int
        Samples accepted.
    """

    def __init__(self) -> None:
        self.rejected: Counter[str] = Counter()
        self.accepted = 0
        self._last_seq: int | None = None
        self._last_t_us: int | None = None

    def accept(self, data: bytes) -> MotionMessage | None:
        """The sample in ``data`` if valid and newer than the last, else ``None``."""
        try:
            if data[:1] == b"{":
                msg = decode_json_motion(data)
            else:
                msg = decode_motion(data)
        except ProtocolError as exc:
            self.rejected[str(exc).split(":", 1)[0]] += 1
            return None
        if msg.seq is not None:
            if not seq_newer(msg.seq, self._last_seq):
                self.rejected["stale"] += 1
                return None
            self._last_seq = msg.seq
        elif msg.t_us is not None:
            if self._last_t_us is not None and msg.t_us <= self._last_t_us:
                self.rejected["stale"] += 1
                return None
            self._last_t_us = msg.t_us
        self.accepted += 1
        return msg

    @property
    def rejected_total(self) -> int:
        """All dropped datagrams."""
        return sum(self.rejected.values())
