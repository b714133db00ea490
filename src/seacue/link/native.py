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

:class:`NativeCodec` puts this protocol behind the common
:class:`~seacue.link.codec.RigCodec` interface.
"""

from __future__ import annotations

import hmac
import logging
import math
import secrets
import struct
import time
import zlib
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from enum import IntEnum, IntFlag
from typing import Any

import numpy as np

from seacue.errors import ProtocolError
from seacue.link.codec import (
    PoseTracker,
    RigStatus,
    Setpoint,
    StatusState,
    flag_names,
    float32_within,
)
from seacue.platform.geometry import StewartGeometry
from seacue.wire import MAC_SIZE, MIN_KEY_BYTES, check_frame, check_mac_frame, mac16, seq_newer

__all__ = [
    "COMMAND_MAGIC",
    "COMMAND_MAGIC_V2",
    "FEEDBACK_MAGIC",
    "FEEDBACK_MAGIC_V2",
    "MESSAGE_SIZE",
    "MESSAGE_SIZE_V2",
    "RESTART_JUMP_US",
    "Command",
    "CommandReceiver",
    "Fault",
    "Feedback",
    "Kind",
    "NativeCodec",
    "NativeStreamDecoder",
    "RigState",
    "check_frame",
    "decode_command",
    "decode_feedback",
    "encode_command",
    "encode_feedback",
    "message_size",
    "seq_newer",
]

log = logging.getLogger(__name__)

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


def _key(key: bytes | None) -> bytes | None:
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
        self.key = _key(key)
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


_STATUS_OF = {
    RigState.PARKED: StatusState.PARKED,
    RigState.ENGAGING: StatusState.ENGAGING,
    RigState.ENGAGED: StatusState.ENGAGED,
    RigState.PARKING: StatusState.PARKING,
    RigState.FAULT: StatusState.FAULT,
}


#: A feedback ``t_us`` more than this far behind the last one is a restarted rig [us].
RESTART_JUMP_US = 1_000_000


class NativeCodec:
    """The native protocol behind the :class:`~seacue.link.codec.RigCodec` interface:
    v1 without a key, v2 (HMAC-SHA256) with one.

    Commands carry lengths and a sequence number (+1 per command, wrapping) that starts at a
    random 32-bit value (:func:`secrets.randbits`) in every instance, so that two hosts (or
    two runs of one) never count alike; with a stroke (given, or the geometry's) every
    command is refused, with :class:`~seacue.errors.ProtocolError`, when a length lies
    outside it as the rig reads it, i.e. after rounding to float32
    (:func:`~seacue.link.codec.float32_within`; a length exactly on ``l_max`` is sent as
    the float32 just below it).

    Feedback is accepted only when it is valid and newer than the last accepted one by the
    rig's clock ``t_us``, or, at the same ``t_us``, by ``seq``:

    - an exact repeat (same ``t_us`` and ``seq``) counts as ``duplicate`` (it must not
      refresh the session's watchdog);
    - an older ``t_us`` counts as ``stale`` (a reordered datagram), unless it is more than
      :data:`RESTART_JUMP_US` (1 s) behind: then the rig has restarted (its clock began again
      near 0), which is logged as a warning and counted in ``restarts``, and the ordering
      starts again from that message. A datagram reordered by more than a second is not
      plausible on a rig's link; a rig that restarted is (it reports PARKED, which latches a
      running session's FAULT).

    **Another host.** The codec remembers the range of ``seq`` it has sent
    (:meth:`sent_seq`). A status is marked ``foreign`` (and counted in ``foreign``) when its
    applied ``seq`` is not one this codec sent and either a ``seq`` it sent has been applied
    before (since the last :meth:`reset` or rig restart), or the rig reports ENGAGING or
    ENGAGED: then another host commands the rig. Before any of its commands is applied, a
    parked rig reporting another ``seq`` (0 at power-up, a previous host's last) is not
    foreign.

    :meth:`reset` forgets the feedback ordering and whether one of this codec's commands was
    applied (:meth:`RigSession.reset` calls it); it keeps the range sent, since the rig may
    still report a command sent before the reset, and numbering goes on from there.

    Parameters
    ----------
    geometry : StewartGeometry, optional
        With it, each status also carries the pose by forward kinematics (warm-started from
        the previous one; a failed solve leaves ``pose`` None and counts ``fk``), and the
        stroke defaults to the geometry's.
    clock_us : callable, optional
        Time stamp source for ``t_us`` [us]; default the monotonic clock.
    stroke : (float, float), optional
        ``(l_min, l_max)`` [m] that every command's lengths must lie in; default the
        geometry's stroke, or no check without a geometry.
    key : bytes, optional
        The shared key (:func:`seacue.wire.load_key`): with it the codec speaks v2 only
        (commands with a MAC; v1 feedback is rejected as ``unkeyed``, a bad MAC as ``mac``);
        without it v1 only (v2 feedback is rejected as ``keyed``).

    Attributes
    ----------
    seq : int
        The last ``seq`` sent (before the first command: the one before it).
    rejected : collections.Counter
        Feedback rejected, by reason.
    accepted, restarts, foreign : int
        Feedback accepted; rig restarts seen; accepted statuses marked foreign.
    """

    name = "native"
    has_feedback = True

    def __init__(
        self,
        geometry: StewartGeometry | None = None,
        clock_us: Callable[[], int] | None = None,
        stroke: tuple[float, float] | None = None,
        key: bytes | None = None,
    ) -> None:
        self.geometry = geometry
        self.clock_us = clock_us or (lambda: time.monotonic_ns() // 1000)
        if stroke is None and geometry is not None:
            stroke = geometry.stroke
        if stroke is not None:
            lo, hi = (float(v) for v in stroke)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
                raise ProtocolError(
                    f"stroke must satisfy 0 < l_min < l_max, got {stroke}", reason="stroke"
                )
            stroke = (lo, hi)
        self.stroke = stroke
        self.key = _key(key)
        self.seq = secrets.randbits(32)
        self._first_seq = (self.seq + 1) & 0xFFFFFFFF
        self._n_sent = 0
        self._ours_applied = False
        self.rejected: Counter[str] = Counter()
        self.accepted = 0
        self.restarts = 0
        self.foreign = 0
        self._last_fb: tuple[int, int] | None = None
        self._pose = None if geometry is None else PoseTracker(geometry, self.rejected)

    @property
    def version(self) -> int:
        """The protocol version spoken: 1 without a key, 2 with one."""
        return 1 if self.key is None else 2

    def sent_seq(self, seq: int) -> bool:
        """True if ``seq`` is one this codec has sent (its range, modulo 2^32)."""
        return ((int(seq) - self._first_seq) & 0xFFFFFFFF) < self._n_sent

    def reset(self) -> None:
        """Forget the feedback ordering, whether a command of ours was applied, and the pose
        warm start (the range of ``seq`` sent is kept)."""
        self._last_fb = None
        self._ours_applied = False
        if self._pose is not None:
            self._pose.guess = None

    _wire: tuple[bytes, tuple[float, ...]] | None = None

    def _cmd(self, kind: Kind, sp: Setpoint) -> bytes:
        if self.stroke is not None:
            lengths = float32_within(sp.lengths, self.stroke, what="native command lengths")
        else:
            lengths = tuple(sp.lengths.tolist())
        seq = (self.seq + 1) & 0xFFFFFFFF
        data = encode_command(Command(seq, self.clock_us(), kind, lengths), self.key)
        self.seq = seq
        self._n_sent = min(self._n_sent + 1, 1 << 32)
        self._wire = (data, lengths)
        return data

    def connect(self, sp: Setpoint) -> bytes:
        """HOLD: the native rig needs no set-up, but it answers only datagrams (and then the
        last sender), so the host sends a harmless command to get its first feedback."""
        return self._cmd(Kind.HOLD, sp)

    def idle(self, sp: Setpoint) -> bytes:
        """HOLD (keeps a parked rig parked; asks for feedback)."""
        return self._cmd(Kind.HOLD, sp)

    def engage(self, sp: Setpoint) -> bytes:
        """LENGTHS at neutral: the rig engages on its first valid LENGTHS command."""
        return self._cmd(Kind.LENGTHS, sp)

    def motion(self, sp: Setpoint) -> bytes:
        """LENGTHS."""
        return self._cmd(Kind.LENGTHS, sp)

    def hold(self, sp: Setpoint) -> bytes:
        """HOLD with the last safe lengths."""
        return self._cmd(Kind.HOLD, sp)

    def park(self, sp: Setpoint) -> bytes:
        """PARK with the last safe lengths."""
        return self._cmd(Kind.PARK, sp)

    # -- what the motion gate needs (seacue.platform.gate) -----------------------------------

    @property
    def length_band(self) -> tuple[float, float] | None:
        """The lengths a command can carry [m] (the stroke, if known)."""
        return self.stroke

    pose_box = None  #: native commands carry no pose
    dof_rate_max = None
    #: Float32 spacing of lengths below 4 m [m].
    resolution = 4.8e-7

    def wire_values(self, data: bytes) -> tuple[np.ndarray, None]:
        """The lengths [m] the rig reads from the command ``data``, and no pose: for the
        frame this codec just encoded, the float32 values it packed (exactly what the rig
        unpacks); for any other, decoded from the bytes."""
        last = self._wire
        if last is not None and last[0] is data:
            return np.array(last[1]), None
        return np.array(decode_command(data, self.key).lengths), None

    def _in_order(self, fb: Feedback) -> bool:
        last = self._last_fb
        if last is not None:
            last_t, last_seq = last
            if fb.t_us == last_t and fb.seq == last_seq:
                self.rejected["duplicate"] += 1
                return False
            if fb.t_us < last_t:
                if last_t - fb.t_us <= RESTART_JUMP_US:
                    self.rejected["stale"] += 1
                    return False
                log.warning(
                    "native rig clock went back %.3f s (t_us %d after %d): the rig restarted",
                    (last_t - fb.t_us) / 1e6,
                    fb.t_us,
                    last_t,
                )
                self.restarts += 1
                self._ours_applied = False  # a restarted rig reports its power-up seq
            elif fb.t_us == last_t and not seq_newer(fb.seq, last_seq):
                self.rejected["stale"] += 1
                return False
        self._last_fb = (fb.t_us, fb.seq)
        return True

    def decode(self, data: bytes) -> list[RigStatus]:
        """The status in one feedback datagram (empty list if rejected)."""
        try:
            fb = decode_feedback(data, self.key)
        except ProtocolError as exc:
            self.rejected[exc.reason] += 1
            return []
        if not self._in_order(fb):
            return []
        self.accepted += 1
        foreign = self._is_foreign(fb)
        lengths = np.array(fb.lengths)
        pose = self._pose(lengths) if self._pose is not None else None
        return [
            RigStatus(
                state=_STATUS_OF[fb.state],
                state_name=fb.state.name,
                faults=flag_names(fb.faults),
                fault_bits=int(fb.faults),
                lengths=lengths,
                pose=pose,
                seq=fb.seq,
                foreign=foreign,
            )
        ]

    def _is_foreign(self, fb: Feedback) -> bool:
        if self.sent_seq(fb.seq):
            self._ours_applied = True
            return False
        if not (self._ours_applied or fb.state in (RigState.ENGAGING, RigState.ENGAGED)):
            return False
        self.foreign += 1
        if self.foreign == 1:
            log.warning(
                "native rig reports seq %d (%s), which this host never sent: another host "
                "commands the rig",
                fb.seq,
                fb.state.name,
            )
        return True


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
        self.key = _key(key)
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
