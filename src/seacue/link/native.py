"""seacue's native rig protocol: a command and a feedback datagram, in two versions.

v1 (48 bytes, ``SQC1`` / ``SQF1``) ends in a CRC-32; v2 (60 bytes, ``SQC2`` / ``SQF2``) has the
same layout up to byte 43 and ends in the first 16 bytes of HMAC-SHA256 over bytes 0..43,
with a key both ends share (:func:`seacue.wire.load_key`).

Command (service -> rig), little-endian::

    0   4s   magic b"SQC1" (v2: b"SQC2")
    4   u32  seq, +1 per command, wraps
    8   u64  t_us, sender's monotonic clock [us]
    16  u8   kind: 1 LENGTHS, 2 PARK, 3 HOLD
    17  u8   flags (0)
    18  u16  reserved (0)
    20  6f32 actuator lengths [m], joint to joint
    44  u32  v1: CRC-32 (zlib.crc32) of bytes 0..43
    44  16s  v2: HMAC-SHA256(key, bytes 0..43), first 16 bytes

Feedback (rig -> service)::

    0   4s   magic b"SQF1" (v2: b"SQF2")
    4   u32  seq of the last command applied
    8   u64  t_us, rig's clock [us]
    16  u8   state: 0 PARKED, 1 ENGAGING, 2 ENGAGED, 3 PARKING, 4 FAULT
    17  u8   faults: 1 out of stroke, 2 velocity limit, 4 command timeout, 8 rejected packet
    18  u16  rejected packets (saturating)
    20  6f32 measured lengths [m]
    44  u32  v1: CRC-32 of bytes 0..43
    44  16s  v2: HMAC-SHA256(key, bytes 0..43), first 16 bytes

Every encoder and decoder takes ``key``: None speaks v1, a key speaks v2. A receiver drops and
counts every datagram of the wrong size, magic, CRC or MAC, of the other version (``unkeyed``:
a v1 frame at a receiver with a key; ``keyed``: a v2 frame at a receiver without one), of a
bad kind, with a NaN or infinite length, or (commands) with a ``seq`` not newer than the last
applied one, modulo 2^32.

:class:`~seacue.link.nativecodec.NativeCodec` puts this protocol behind the common
:class:`~seacue.link.codec.RigCodec` interface.
"""

from __future__ import annotations

import hmac
import math
import struct
import zlib
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from enum import IntEnum, IntFlag
from typing import Any

from seacue.errors import ProtocolError
from seacue.wire import MAC_SIZE, MIN_KEY_BYTES, check_frame, check_mac_frame, mac16, seq_newer

__all__ = [
    "COMMAND_MAGIC",
    "COMMAND_MAGIC_V2",
    "FEEDBACK_MAGIC",
    "FEEDBACK_MAGIC_V2",
    "MESSAGE_SIZE",
    "MESSAGE_SIZE_V2",
    "Command",
    "CommandReceiver",
    "Fault",
    "Feedback",
    "Kind",
    "NativeStreamDecoder",
    "RigState",
    "check_frame",
    "checked_key",
    "decode_command",
    "decode_feedback",
    "encode_command",
    "encode_feedback",
    "message_size",
    "seq_newer",
]

COMMAND_MAGIC = b"SQC1"
FEEDBACK_MAGIC = b"SQF1"
COMMAND_MAGIC_V2 = b"SQC2"
FEEDBACK_MAGIC_V2 = b"SQF2"
MESSAGE_SIZE = 48
MESSAGE_SIZE_V2 = 60
_BODY = struct.Struct("<4sIQBBH6f")
_CRC = struct.Struct("<I")
assert _BODY.size + _CRC.size == MESSAGE_SIZE  # layout fixed by the protocol table
assert _BODY.size + MAC_SIZE == MESSAGE_SIZE_V2
#: The magic of each (kind, version): v1 without a key, v2 with one.
_MAGIC = {
    ("command", False): COMMAND_MAGIC,
    ("command", True): COMMAND_MAGIC_V2,
    ("feedback", False): FEEDBACK_MAGIC,
    ("feedback", True): FEEDBACK_MAGIC_V2,
}


def checked_key(key: bytes | None) -> bytes | None:
    """``key`` as bytes (None stays None); refuses a non-bytes or too short key."""
    if key is None:
        return None
    if not isinstance(key, bytes | bytearray):
        raise ProtocolError(f"key must be bytes, got {type(key).__name__}", reason="key")
    if len(key) < MIN_KEY_BYTES:
        raise ProtocolError(
            f"key must have at least {MIN_KEY_BYTES} bytes, got {len(key)}", reason="key"
        )
    return bytes(key)


def message_size(key: bytes | None = None) -> int:
    """The size of a native message [bytes]: 48 (v1, no key) or 60 (v2, with a key)."""
    return MESSAGE_SIZE if key is None else MESSAGE_SIZE_V2


class Kind(IntEnum):
    """Command kinds."""

    LENGTHS = 1
    PARK = 2
    HOLD = 3


class RigState(IntEnum):
    """Rig states reported in feedback."""

    PARKED = 0
    ENGAGING = 1
    ENGAGED = 2
    PARKING = 3
    FAULT = 4


class Fault(IntFlag):
    """Fault bits reported in feedback."""

    NONE = 0
    OUT_OF_STROKE = 1
    VELOCITY_LIMIT = 2
    COMMAND_TIMEOUT = 4
    REJECTED_PACKET = 8


@dataclass(frozen=True)
class Command:
    """A native command. ``lengths`` [m] (six values) are sent for every kind."""

    seq: int
    t_us: int
    kind: Kind
    lengths: tuple[float, ...]
    flags: int = 0


@dataclass(frozen=True)
class Feedback:
    """A native feedback message."""

    seq: int
    t_us: int
    state: RigState
    faults: Fault
    rejected: int
    lengths: tuple[float, ...]


def _finite6(lengths: Iterable[Any], what: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in lengths)
    except (TypeError, ValueError):
        raise ProtocolError(
            f"{what} must be six numbers, got {lengths!r}", reason="shape"
        ) from None
    if len(vals) != 6:
        raise ProtocolError(f"{what} must be six numbers, got {len(vals)}", reason="shape")
    if not all(math.isfinite(v) and abs(v) < 3.0e38 for v in vals):
        raise ProtocolError(f"{what} must be finite float32 values, got {vals}", reason="nonfinite")
    return vals


def _pack(
    magic: bytes,
    seq: int,
    t_us: int,
    b16: int,
    b17: int,
    u18: int,
    lengths: Iterable[Any],
    what: str,
    key: bytes | None,
) -> bytes:
    vals = _finite6(lengths, what)
    if not 0 <= seq < 2**32:
        raise ProtocolError(f"seq must be in [0, 2^32), got {seq}", reason="seq")
    if not 0 <= t_us < 2**64:
        raise ProtocolError(f"t_us must be in [0, 2^64), got {t_us}", reason="t_us")
    body = _BODY.pack(magic, seq, t_us, b16, b17, u18, *vals)
    if key is None:
        return body + _CRC.pack(zlib.crc32(body))
    return body + mac16(key, body)


def encode_command(cmd: Command, key: bytes | None = None) -> bytes:
    """The datagram of ``cmd``: v1 (48 bytes) without ``key``, v2 (60 bytes, MAC) with it;
    raises :class:`ProtocolError` on non-finite lengths."""
    return _pack(
        _MAGIC["command", key is not None],
        cmd.seq,
        cmd.t_us,
        int(Kind(cmd.kind)),
        cmd.flags,
        0,
        cmd.lengths,
        "command lengths",
        key,
    )


def encode_feedback(fb: Feedback, key: bytes | None = None) -> bytes:
    """The datagram of ``fb``: v1 without ``key``, v2 with it."""
    return _pack(
        _MAGIC["feedback", key is not None],
        fb.seq,
        fb.t_us,
        int(RigState(fb.state)),
        int(fb.faults),
        min(int(fb.rejected), 0xFFFF),
        fb.lengths,
        "feedback lengths",
        key,
    )


def _unpack(data: bytes, what: str, key: bytes | None) -> tuple:
    keyed = key is not None
    other = _MAGIC[what, not keyed]
    if bytes(data[0:4]) == other:
        if keyed:
            raise ProtocolError(
                f"unkeyed: a v1 frame ({other.decode()}, no MAC) where a key is configured",
                reason="unkeyed",
            )
        raise ProtocolError(
            f"keyed: a v2 frame ({other.decode()}, with a MAC) where no key is configured",
            reason="keyed",
        )
    if key is not None:
        check_mac_frame(data, MESSAGE_SIZE_V2, _MAGIC[what, True], key)
    else:
        check_frame(data, MESSAGE_SIZE, _MAGIC[what, False])
    fields = _BODY.unpack_from(data, 0)
    if not all(math.isfinite(v) for v in fields[6:12]):
        raise ProtocolError(f"nonfinite: lengths {fields[6:12]}", reason="nonfinite")
    return fields


def decode_command(data: bytes, key: bytes | None = None) -> Command:
    """Parse a command datagram (v1 without ``key``, v2 with it).

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``magic``, ``crc`` (v1), ``mac``
        (v2), ``unkeyed`` (a v1 frame, but ``key`` is given), ``keyed`` (a v2 frame, but no
        ``key``), ``kind`` or ``nonfinite``.
    """
    _, seq, t_us, kind, flags, _, *lengths = _unpack(data, "command", key)
    try:
        k = Kind(kind)
    except ValueError:
        raise ProtocolError(f"kind: unknown command kind {kind}", reason="kind") from None
    return Command(seq, t_us, k, tuple(lengths), flags)


def decode_feedback(data: bytes, key: bytes | None = None) -> Feedback:
    """Parse a feedback datagram (reasons as :func:`decode_command`, ``state`` for a bad
    state byte)."""
    _, seq, t_us, state, faults, rejected, *lengths = _unpack(data, "feedback", key)
    try:
        st = RigState(state)
    except ValueError:
        raise ProtocolError(f"state: unknown rig state {state}", reason="state") from None
    return Feedback(seq, t_us, st, Fault(faults & 0x0F), rejected, tuple(lengths))


class CommandReceiver:
    """Validates incoming command datagrams; counts and drops every bad or stale one.

    Parameters
    ----------
    key : bytes, optional
        The shared key: with it only v2 commands are accepted, without it only v1.

    Attributes
    ----------
    last_seq : int or None
        ``seq`` of the last accepted command.
    rejected : collections.Counter
        Rejections by reason (those of :func:`decode_command`, and ``stale``).
    """

    def __init__(self, key: bytes | None = None) -> None:
        self.key = checked_key(key)
        self.last_seq: int | None = None
        self.rejected: Counter[str] = Counter()
        self.accepted = 0

    @property
    def rejected_total(self) -> int:
        """All rejected datagrams."""
        return sum(self.rejected.values())

    def forget_seq(self) -> None:
        """Accept the next valid command whatever its ``seq`` (a new host session)."""
        self.last_seq = None

    def accept(self, data: bytes) -> Command | None:
        """The command in ``data`` if valid and newer than the last one, else ``None``."""
        try:
            cmd = decode_command(data, self.key)
        except ProtocolError as exc:
            self.rejected[exc.reason] += 1
            return None
        if not seq_newer(cmd.seq, self.last_seq):
            self.rejected["stale"] += 1
            return None
        self.last_seq = cmd.seq
        self.accepted += 1
        return cmd


class NativeStreamDecoder:
    """Splits a byte stream (a serial link) into native messages.

    A message starts at the magic and is 48 bytes long (v1) or 60 (v2, with ``key``); one
    whose CRC or MAC does not match is dropped and the search resumes one byte after its
    magic. The other version's magic is counted (``unkeyed`` or ``keyed``, as by the
    datagram decoders) and skipped the same way, so that a link whose two ends disagree
    about the key says so.

    Parameters
    ----------
    magic : bytes
        The v1 magic of the messages to find (:data:`COMMAND_MAGIC` or
        :data:`FEEDBACK_MAGIC`); with ``key``, its v2 counterpart is searched for.
    key : bytes, optional
        The shared key (v2).

    Attributes
    ----------
    rejected : collections.Counter
        ``sync`` (bytes skipped), ``crc`` or ``mac`` (candidate messages dropped),
        ``unkeyed`` / ``keyed`` (messages of the other version).
    """

    def __init__(self, magic: bytes = COMMAND_MAGIC, key: bytes | None = None) -> None:
        what = "command" if magic in (COMMAND_MAGIC, COMMAND_MAGIC_V2) else "feedback"
        if magic not in (_MAGIC[what, False], _MAGIC[what, True]):
            raise ProtocolError(f"unknown native magic {magic!r}", reason="magic")
        self.key = checked_key(key)
        self.magic = _MAGIC[what, self.key is not None]
        self._other = _MAGIC[what, self.key is None]
        self._other_reason = "unkeyed" if self.key is not None else "keyed"
        self.size = message_size(self.key)
        self.buffer = bytearray()
        self.rejected: Counter[str] = Counter()

    @property
    def dropped(self) -> int:
        """Candidate messages dropped (bad CRC or MAC, other version)."""
        r = self.rejected
        return r["crc"] + r["mac"] + r["unkeyed"] + r["keyed"]

    def _valid(self, buf: bytearray) -> bool:
        body = bytes(buf[0:44])
        if self.key is None:
            (crc,) = _CRC.unpack_from(buf, 44)
            return zlib.crc32(body) == crc
        return hmac.compare_digest(mac16(self.key, body), bytes(buf[44 : self.size]))

    def feed(self, data: bytes) -> list[bytes]:
        """Append ``data``; return the complete, CRC- (or MAC-) valid messages now in the
        buffer."""
        buf = self.buffer
        buf += data
        out: list[bytes] = []
        keep = len(self.magic) - 1
        while True:
            i = buf.find(self.magic)
            j = buf.find(self._other)
            if j >= 0 and (i < 0 or j < i):
                self.rejected["sync"] += j
                del buf[: j + 1]
                self.rejected[self._other_reason] += 1
                continue
            if i < 0:
                drop = max(0, len(buf) - keep)
                self.rejected["sync"] += drop
                del buf[:drop]
                break
            if i:
                self.rejected["sync"] += i
                del buf[:i]
            if len(buf) < self.size:
                break
            if self._valid(buf):
                out.append(bytes(buf[: self.size]))
                del buf[: self.size]
            else:
                self.rejected["crc" if self.key is None else "mac"] += 1
                del buf[:1]
        return out
