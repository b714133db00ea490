"""Vehicle-motion input from an external ship simulator: the binary v1 and v2 datagrams and a
JSON line.

Binary v1, 56 bytes, little-endian (see ``docs/protocol.md``)::

    0   4s   magic b"SQM1"
    4   u32  seq
    8   u64  t_us, sender's clock [us] (0: no time stamp)
    16  3f32 specific force at the reference point, body FRD [m/s^2]
    28  3f32 angular velocity, body FRD [rad/s]
    40  3f32 roll, pitch, yaw [rad]
    52  u32  CRC-32 (zlib.crc32) of bytes 0..51

Binary v2, 68 bytes: magic ``b"SQM2"``, bytes 4..51 as in v1, then bytes 52..67 the first 16
bytes of HMAC-SHA256 over bytes 0..51 with the shared key (:mod:`seacue.wire`). With a key
set, the receiver accepts v2 only: v1 frames and JSON lines are refused as ``unkeyed``.

JSON line (one UTF-8 object per datagram, for quick integrations)::

    {"seq": 17, "t": 12.34, "f": [0.1, -0.2, -9.81], "omega": [0.0, 0.01, 0.002],
     "euler": [0.02, -0.01, 1.57]}

``seq`` (integer, wraps at 2^32) and ``t`` (sender's time [s], 0 to :data:`JSON_T_MAX_S`)
are optional; ``f`` [m/s^2], ``omega`` [rad/s] and ``euler`` [rad] are required, three finite
numbers each. Unknown keys are rejected (a misspelt key would otherwise drop data silently).
A line is at most :data:`JSON_MAX_BYTES` long with at most :data:`JSON_MAX_CONTAINERS` arrays
and objects (checked before parsing); an integer has at most :data:`JSON_MAX_DIGITS` digits
and a number must be finite, so no line can exhaust the parser or overflow a conversion.

:class:`MotionInputReceiver` applies the rules of the rig protocol: a datagram of the wrong size
or magic, with a bad CRC or MAC, a non-finite value, or a ``seq`` not newer than the last
accepted one (serial-number arithmetic) is dropped and counted by reason; it never replaces
the last good sample. Given the arrival time, it also forgets the last ``seq`` and time stamp
after ``forget_s`` without an accepted sample (a restarted simulator is heard again) and
refuses a time stamp far from the sender's clock as established by the accepted samples
(reason ``clock``); given a :class:`~seacue.service.plausible.PlausibilityCheck`, it refuses
implausible samples by their reason (``f_range``, ``f_rate``, ...).
"""

from __future__ import annotations

import json
import math
import struct
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import ProtocolError
from seacue.wire import check_frame, check_mac_frame, seal_crc, seal_mac, seq_newer

__all__ = [
    "JSON_MAX_BYTES",
    "JSON_MAX_CONTAINERS",
    "JSON_MAX_DIGITS",
    "JSON_T_MAX_S",
    "MOTION_MAGIC",
    "MOTION_MAGIC_V2",
    "MOTION_SIZE",
    "MOTION_SIZE_V2",
    "MotionInputReceiver",
    "MotionMessage",
    "decode_json_motion",
    "decode_motion",
    "encode_json_motion",
    "encode_motion",
]


MOTION_MAGIC = b"SQM1"
MOTION_MAGIC_V2 = b"SQM2"
MOTION_SIZE = 56
MOTION_SIZE_V2 = 68
_BODY = struct.Struct("<4sIQ9f")
_JSON_KEYS = {"seq", "t", "f", "omega", "euler"}
#: Longest JSON line accepted [bytes] (a full line with 17-digit numbers is about 250).
JSON_MAX_BYTES = 2048
#: Most arrays and objects in one line (a valid line has four): bounds the nesting depth.
JSON_MAX_CONTAINERS = 8
#: Most digits of a JSON integer (2^64 has 20).
JSON_MAX_DIGITS = 20
#: Largest JSON time stamp [s] (about 31 700 years: ``t * 1e6`` fits an unsigned 64-bit int).
JSON_T_MAX_S = 1e12


@dataclass(frozen=True)
class MotionMessage:
    """One vehicle-motion sample.

    ``seq`` is None for a JSON line without one; ``t_us`` is the sender's time [us] (None if
    not given, or 0 in a binary frame); ``f`` [m/s^2], ``omega`` [rad/s], ``euler`` [rad] are
    (3,) arrays.
    """

    seq: int | None
    t_us: int | None
    f: FloatArray
    omega: FloatArray
    euler: FloatArray


def encode_motion(
    seq: int,
    t_us: int,
    f: Iterable[float],
    omega: Iterable[float],
    euler: Iterable[float],
    key: bytes | None = None,
) -> bytes:
    """The binary datagram: v1 (56 bytes, CRC-32), or with ``key`` v2 (68 bytes, HMAC).

    Raises :class:`ProtocolError` on non-finite values.
    """
    vals = [float(v) for part in (f, omega, euler) for v in part]
    if len(vals) != 9 or not all(math.isfinite(v) and abs(v) < 3e38 for v in vals):
        raise ProtocolError(
            f"motion values must be nine finite float32 numbers, got {vals}", reason="values"
        )
    magic = MOTION_MAGIC if key is None else MOTION_MAGIC_V2
    body = _BODY.pack(magic, seq & 0xFFFFFFFF, t_us, *vals)
    return seal_crc(body) if key is None else seal_mac(body, key)


def decode_motion(data: bytes, key: bytes | None = None) -> MotionMessage:
    """Parse a binary datagram, v1 or (with ``key``) v2; the error message starts with the
    reason (``size``, ``magic``, ``crc``, ``mac``, ``unkeyed``, ``nonfinite``)."""
    if key is None:
        if data[0:4] == MOTION_MAGIC_V2:
            raise ProtocolError(
                "magic: a keyed SQM2 frame, but no source.udp.key_file is set to check it",
                reason="magic",
            )
        check_frame(data, MOTION_SIZE, MOTION_MAGIC)
    else:
        if data[0:4] == MOTION_MAGIC:
            raise ProtocolError(
                "unkeyed: an SQM1 frame, but source.udp.key_file requires SQM2", reason="unkeyed"
            )
        check_mac_frame(data, MOTION_SIZE_V2, MOTION_MAGIC_V2, key)
    _, seq, t_us, *v = _BODY.unpack_from(data, 0)
    if not all(math.isfinite(x) for x in v):
        raise ProtocolError(f"nonfinite: values {v}", reason="nonfinite")
    a = np.array(v, dtype=np.float64)
    return MotionMessage(seq, t_us or None, a[0:3], a[3:6], a[6:9])


def encode_json_motion(
    f: Iterable[float],
    omega: Iterable[float],
    euler: Iterable[float],
    seq: int | None = None,
    t: float | None = None,
) -> bytes:
    """One JSON line (for tests and for senders in Python)."""
    obj: dict[str, object] = {
        "f": [float(v) for v in f],
        "omega": [float(v) for v in omega],
        "euler": [float(v) for v in euler],
    }
    if seq is not None:
        obj["seq"] = int(seq)
    if t is not None:
        obj["t"] = float(t)
    return (json.dumps(obj) + "\n").encode()


def _parse_int(text: str) -> int:
    if len(text.lstrip("-")) > JSON_MAX_DIGITS:
        raise ProtocolError(
            f"json: integer with {len(text.lstrip('-'))} digits (at most {JSON_MAX_DIGITS})",
            reason="json",
        )
    return int(text)


def _parse_float(text: str) -> float:
    x = float(text)
    if not math.isfinite(x):
        raise ProtocolError(f"json: number {text[:24]} out of the float range", reason="json")
    return x


def _parse_constant(text: str) -> float:
    raise ProtocolError(f"nonfinite: {text} is not a finite number", reason="nonfinite")


def _triple(obj: dict, key: str) -> FloatArray:
    v = obj.get(key)
    if not isinstance(v, list) or len(v) != 3:
        raise ProtocolError(
            f"json: {key!r} must be a list of three numbers, got {v!r:.60}", reason="json"
        )
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ProtocolError(f"json: {key!r} must hold numbers, got {x!r:.60}", reason="json")
        out.append(float(x))
    a = np.array(out)
    if not np.all(np.isfinite(a)):
        raise ProtocolError(f"nonfinite: {key} {out}", reason="nonfinite")
    return a


def _load_json(data: bytes) -> Any:
    if len(data) > JSON_MAX_BYTES:
        raise ProtocolError(
            f"json: line of {len(data)} bytes (at most {JSON_MAX_BYTES})", reason="json"
        )
    if data.count(b"[") + data.count(b"{") > JSON_MAX_CONTAINERS:
        raise ProtocolError(
            f"json: more than {JSON_MAX_CONTAINERS} arrays and objects (nested too deep?)",
            reason="json",
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProtocolError(
            f"json: not UTF-8 ({exc.reason} at byte {exc.start})", reason="json"
        ) from None
    try:
        return json.loads(
            text, parse_int=_parse_int, parse_float=_parse_float, parse_constant=_parse_constant
        )
    except ProtocolError:
        raise
    except json.JSONDecodeError as exc:
        raise ProtocolError(f"json: not a JSON object ({exc})", reason="json") from None
    except (ValueError, RecursionError, OverflowError, TypeError) as exc:  # defence in depth
        raise ProtocolError(f"json: cannot parse ({type(exc).__name__})", reason="json") from None


def decode_json_motion(data: bytes) -> MotionMessage:
    """Parse a JSON line; errors start with ``json`` or ``nonfinite``. Never raises anything
    but :class:`ProtocolError`."""
    obj = _load_json(data)
    if not isinstance(obj, dict):
        raise ProtocolError("json: expected an object", reason="json")
    unknown = sorted(set(obj) - _JSON_KEYS)
    if unknown:
        raise ProtocolError(
            f"json: unknown key(s) {', '.join(k[:40] for k in unknown)}; "
            f"valid: {', '.join(sorted(_JSON_KEYS))}",
            reason="json",
        )
    seq = obj.get("seq")
    if seq is not None and (isinstance(seq, bool) or not isinstance(seq, int) or seq < 0):
        raise ProtocolError(f"json: seq must be an integer >= 0, got {seq!r:.40}", reason="json")
    t = obj.get("t")
    t_us = None
    if t is not None:
        if (
            isinstance(t, bool)
            or not isinstance(t, int | float)
            or not 0.0 <= float(t) <= JSON_T_MAX_S
        ):
            raise ProtocolError(
                f"json: t must be a time of 0 to {JSON_T_MAX_S:g} s, got {t!r:.40}", reason="json"
            )
        t_us = int(float(t) * 1e6)
    return MotionMessage(
        None if seq is None else seq & 0xFFFFFFFF,
        t_us,
        _triple(obj, "f"),
        _triple(obj, "omega"),
        _triple(obj, "euler"),
    )


class MotionInputReceiver:
    """Validates vehicle-motion datagrams (binary v1/v2 or JSON line); counts what it drops.

    Parameters
    ----------
    key : bytes, optional
        A shared key: only v2 frames (``SQM2``, HMAC) are accepted.
    plausible : PlausibilityCheck, optional
        Physical ranges and rates every accepted sample must pass.
    forget_s : float
        With arrival times given to :meth:`accept`: after this long [s] without an accepted
        sample the last ``seq``, time stamp and clock offset are forgotten, and a time stamp
        further than this from the sender's established clock is refused (``clock``).

    Attributes
    ----------
    rejected : collections.Counter
        Drops by reason: ``size``, ``magic``, ``crc``, ``mac``, ``unkeyed``, ``nonfinite``,
        ``json``, ``stale``, ``clock`` and the plausibility reasons.
    accepted : int
        Samples accepted.
    messages : dict
        The first message of each reason (for the operator's warning).
    """

    def __init__(
        self, key: bytes | None = None, plausible: Any = None, forget_s: float = 2.0
    ) -> None:
        self.key = key
        self.plausible = plausible
        self.forget_s = float(forget_s)
        self.rejected: Counter[str] = Counter()
        self.messages: dict[str, str] = {}
        self.accepted = 0
        self.forgotten = 0
        self.last_accept: float | None = None
        self._last_seq: int | None = None
        self._last_t_us: int | None = None
        self._offset: float | None = None  # arrival - t of the last accepted stamped sample

    def forget(self) -> None:
        """Forget the last ``seq``, time stamp, clock offset and plausibility reference."""
        self._last_seq = None
        self._last_t_us = None
        self._offset = None
        self.last_accept = None
        if self.plausible is not None:
            self.plausible.reset()
        self.forgotten += 1

    def reject(self, reason: str, message: str) -> None:
        """Count one rejection (and keep the first message of its reason)."""
        self.rejected[reason] += 1
        self.messages.setdefault(reason, message)

    def decode(self, data: bytes) -> MotionMessage:
        """Decode one datagram by its first bytes (raises :class:`ProtocolError`)."""
        if data[:1] == b"{":
            if self.key is not None:
                raise ProtocolError(
                    "unkeyed: a JSON line, but source.udp.key_file requires SQM2", reason="unkeyed"
                )
            return decode_json_motion(data)
        return decode_motion(data, self.key)

    def accept(self, data: bytes, now: float | None = None) -> MotionMessage | None:
        """The sample in ``data`` if valid and newer than the last, else ``None``.

        ``now`` is the arrival time [s] (monotonic); without it the forget and clock rules
        are off.
        """
        try:
            msg = self.decode(data)
        except ProtocolError as exc:
            self.reject(exc.reason, str(exc))
            return None
        return self.admit(msg, now)

    def admit(self, msg: MotionMessage, now: float | None = None) -> MotionMessage | None:
        """The ordering, clock and plausibility rules on a decoded message."""
        if (
            now is not None
            and self.last_accept is not None
            and now - self.last_accept > self.forget_s
        ):
            self.forget()
        t_s = None if msg.t_us is None else msg.t_us * 1e-6
        if t_s is not None and now is not None and self._offset is not None:
            lead = now - t_s - self._offset
            if abs(lead) > self.forget_s:
                self.reject(
                    "clock",
                    f"clock: time stamp t = {t_s:.6g} s is {-lead:+.3g} s from the sender's "
                    f"clock as established (more than source.udp.seq_forget_s = "
                    f"{self.forget_s:g} s)",
                )
                return None
        if msg.seq is not None:
            if not seq_newer(msg.seq, self._last_seq):
                self.reject("stale", f"stale: seq {msg.seq} not newer than {self._last_seq}")
                return None
        elif msg.t_us is not None:
            if self._last_t_us is not None and msg.t_us <= self._last_t_us:
                self.reject(
                    "stale", f"stale: t = {t_s:.6g} s not newer than {self._last_t_us * 1e-6} s"
                )
                return None
        if self.plausible is not None:
            t_ref = t_s if t_s is not None else now
            why = self.plausible.check(0.0 if t_ref is None else t_ref, msg.f, msg.omega, msg.euler)
            if why is not None:
                self.reject(why.reason, why)
                return None
        if msg.seq is not None:
            self._last_seq = msg.seq
        if t_s is not None:  # (msg.t_us is not None)
            self._last_t_us = msg.t_us
            if now is not None:
                self._offset = now - t_s
        if now is not None:
            self.last_accept = now
        self.accepted += 1
        return msg

    @property
    def rejected_total(self) -> int:
        """All dropped datagrams."""
        return sum(self.rejected.values())
