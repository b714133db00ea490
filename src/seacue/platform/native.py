"""seacue's native rig protocol v1: a 48-byte command and a 48-byte feedback datagram.

Command (service -> rig), little-endian::

    0   4s   magic b"SQC1"
    4   u32  seq, +1 per command, wraps
    8   u64  t_us, sender's monotonic clock [us]
    16  u8   kind: 1 LENGTHS, 2 PARK, 3 HOLD
    17  u8   flags (0)
    18  u16  reserved (0)
    20  6f32 actuator lengths [m], joint to joint
    44  u32  CRC-32 (zlib.crc32) of bytes 0..43

Feedback (rig -> service)::

    0   4s   magic b"SQF1"
    4   u32  seq of the last command applied
    8   u64  t_us, rig's clock [us]
    16  u8   state: 0 PARKED, 1 ENGAGING, 2 ENGAGED, 3 PARKING, 4 FAULT
    17  u8   faults: 1 out of stroke, 2 velocity limit, 4 command timeout, 8 rejected packet
    18  u16  rejected packets (saturating)
    20  6f32 measured lengths [m]
    44  u32  CRC-32 of bytes 0..43

A receiver drops and counts every datagram of the wrong size, magic, CRC or kind, with a NaN or
infinite length, or (commands) with a ``seq`` not newer than the last applied one, modulo 2^32.

:class:`NativeCodec` puts this protocol behind the common
:class:`~seacue.platform.codec.RigCodec` interface.
"""

from __future__ import annotations

import logging
import math
import struct
import time
import zlib
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum, IntFlag

import numpy as np

from seacue.errors import ProtocolError
from seacue.platform.codec import (
    PoseTracker,
    RigStatus,
    Setpoint,
    StatusState,
    flag_names,
    float32_within,
    reason_of,
)
from seacue.platform.geometry import StewartGeometry
from seacue.wire import check_frame, seq_newer

__all__ = [
    "COMMAND_MAGIC",
    "FEEDBACK_MAGIC",
    "MESSAGE_SIZE",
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
    "seq_newer",
]

log = logging.getLogger(__name__)

COMMAND_MAGIC = b"SQC1"
FEEDBACK_MAGIC = b"SQF1"
MESSAGE_SIZE = 48
_BODY = struct.Struct("<4sIQBBH6f")
_CRC = struct.Struct("<I")
assert _BODY.size + _CRC.size == MESSAGE_SIZE  # layout fixed by the protocol table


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
    """A native v1 command. ``lengths`` [m] (six values) are sent for every kind."""

    seq: int
    t_us: int
    kind: Kind
    lengths: tuple[float, float, float, float, float, float]
    flags: int = 0


@dataclass(frozen=True)
class Feedback:
    """A native v1 feedback message."""

    seq: int
    t_us: int
    state: RigState
    faults: Fault
    rejected: int
    lengths: tuple[float, float, float, float, float, float]


def _finite6(lengths: object, what: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in lengths)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ProtocolError(f"{what} must be six numbers, got {lengths!r}") from None
    if len(vals) != 6:
        raise ProtocolError(f"{what} must be six numbers, got {len(vals)}")
    if not all(math.isfinite(v) and abs(v) < 3.0e38 for v in vals):
        raise ProtocolError(f"{what} must be finite float32 values, got {vals}")
    return vals


def _pack(
    magic: bytes, seq: int, t_us: int, b16: int, b17: int, u18: int, lengths: object, what: str
) -> bytes:
    vals = _finite6(lengths, what)
    if not 0 <= seq < 2**32:
        raise ProtocolError(f"seq must be in [0, 2^32), got {seq}")
    if not 0 <= t_us < 2**64:
        raise ProtocolError(f"t_us must be in [0, 2^64), got {t_us}")
    body = _BODY.pack(magic, seq, t_us, b16, b17, u18, *vals)
    return body + _CRC.pack(zlib.crc32(body))


def encode_command(cmd: Command) -> bytes:
    """The 48-byte datagram of ``cmd``; raises :class:`ProtocolError` on non-finite lengths."""
    return _pack(
        COMMAND_MAGIC,
        cmd.seq,
        cmd.t_us,
        int(Kind(cmd.kind)),
        cmd.flags,
        0,
        cmd.lengths,
        "command lengths",
    )


def encode_feedback(fb: Feedback) -> bytes:
    """The 48-byte datagram of ``fb``."""
    return _pack(
        FEEDBACK_MAGIC,
        fb.seq,
        fb.t_us,
        int(RigState(fb.state)),
        int(fb.faults),
        min(int(fb.rejected), 0xFFFF),
        fb.lengths,
        "feedback lengths",
    )


def _unpack(data: bytes, magic: bytes) -> tuple:
    check_frame(data, MESSAGE_SIZE, magic)
    fields = _BODY.unpack_from(data, 0)
    if not all(math.isfinite(v) for v in fields[6:12]):
        raise ProtocolError(f"nonfinite: lengths {fields[6:12]}")
    return fields


def decode_command(data: bytes) -> Command:
    """Parse a command datagram.

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``magic``, ``crc``, ``kind`` or
        ``nonfinite``.
    """
    _, seq, t_us, kind, flags, _, *lengths = _unpack(data, COMMAND_MAGIC)
    try:
        k = Kind(kind)
    except ValueError:
        raise ProtocolError(f"kind: unknown command kind {kind}") from None
    return Command(seq, t_us, k, tuple(lengths), flags)  # type: ignore[arg-type]


def decode_feedback(data: bytes) -> Feedback:
    """Parse a feedback datagram (reasons as :func:`decode_command`, ``state`` for a bad
    state byte)."""
    _, seq, t_us, state, faults, rejected, *lengths = _unpack(data, FEEDBACK_MAGIC)
    try:
        st = RigState(state)
    except ValueError:
        raise ProtocolError(f"state: unknown rig state {state}") from None
    return Feedback(seq, t_us, st, Fault(faults & 0x0F), rejected, tuple(lengths))  # type: ignore[arg-type]


class CommandReceiver:
    """Validates incoming command datagrams; counts and drops every bad or stale one.

    Attributes
    ----------
    last_seq : int or None
        ``seq`` of the last accepted command.
    rejected : collections.Counter
        Rejections by reason (``size``, ``magic``, ``crc``, ``kind``, ``nonfinite``,
        ``stale``).
    """

    def __init__(self) -> None:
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
            cmd = decode_command(data)
        except ProtocolError as exc:
            self.rejected[str(exc).split(":", 1)[0]] += 1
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
    """The native protocol v1 behind the :class:`~seacue.platform.codec.RigCodec` interface.

    Commands carry lengths and a sequence number (+1 per command, wrapping); with a stroke
    (given, or the geometry's) every command is refused, with
    :class:`~seacue.errors.ProtocolError`, when a length lies outside it as the rig reads
    it, i.e. after rounding to float32 (:func:`~seacue.platform.codec.float32_within`; a
    length exactly on ``l_max`` is sent as the float32 just below it).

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

    :meth:`reset` forgets the ordering (:meth:`RigSession.reset` calls it).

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
    """

    name = "native"
    has_feedback = True

    def __init__(
        self,
        geometry: StewartGeometry | None = None,
        clock_us: Callable[[], int] | None = None,
        stroke: tuple[float, float] | None = None,
    ) -> None:
        self.geometry = geometry
        self.clock_us = clock_us or (lambda: time.monotonic_ns() // 1000)
        if stroke is None and geometry is not None:
            stroke = geometry.stroke
        if stroke is not None:
            lo, hi = (float(v) for v in stroke)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
                raise ProtocolError(f"stroke must satisfy 0 < l_min < l_max, got {stroke}")
            stroke = (lo, hi)
        self.stroke = stroke
        self.seq = 0
        self.rejected: Counter[str] = Counter()
        self.accepted = 0
        self.restarts = 0
        self._last_fb: tuple[int, int] | None = None
        self._pose = None if geometry is None else PoseTracker(geometry, self.rejected)

    def reset(self) -> None:
        """Forget the feedback ordering (and the pose warm start)."""
        self._last_fb = None
        if self._pose is not None:
            self._pose.guess = None

    def _cmd(self, kind: Kind, sp: Setpoint) -> bytes:
        if self.stroke is not None:
            lengths = float32_within(sp.lengths, self.stroke, what="native command lengths")
        else:
            lengths = tuple(sp.lengths.tolist())
        self.seq = (self.seq + 1) & 0xFFFFFFFF
        return encode_command(Command(self.seq, self.clock_us(), kind, lengths))  # type: ignore[arg-type]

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
        """The lengths [m] the rig reads from the command ``data``, and no pose."""
        return np.array(decode_command(data).lengths), None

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
            elif fb.t_us == last_t and not seq_newer(fb.seq, last_seq):
                self.rejected["stale"] += 1
                return False
        self._last_fb = (fb.t_us, fb.seq)
        return True

    def decode(self, data: bytes) -> list[RigStatus]:
        """The status in one feedback datagram (empty list if rejected)."""
        try:
            fb = decode_feedback(data)
        except ProtocolError as exc:
            self.rejected[reason_of(exc)] += 1
            return []
        if not self._in_order(fb):
            return []
        self.accepted += 1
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
            )
        ]


class NativeStreamDecoder:
    """Splits a byte stream (a serial link) into native messages.

    A message starts at the magic and is 48 bytes long; one whose CRC does not match is
    dropped and the search resumes one byte after its magic.

    Attributes
    ----------
    rejected : collections.Counter
        ``sync`` (bytes skipped) and ``crc`` (candidate messages dropped).
    """

    def __init__(self, magic: bytes = COMMAND_MAGIC) -> None:
        self.magic = magic
        self.buffer = bytearray()
        self.rejected: Counter[str] = Counter()

    def feed(self, data: bytes) -> list[bytes]:
        """Append ``data``; return the complete, CRC-valid messages now in the buffer."""
        buf = self.buffer
        buf += data
        out: list[bytes] = []
        keep = len(self.magic) - 1
        while True:
            i = buf.find(self.magic)
            if i < 0:
                drop = max(0, len(buf) - keep)
                self.rejected["sync"] += drop
                del buf[:drop]
                break
            if i:
                self.rejected["sync"] += i
                del buf[:i]
            if len(buf) < MESSAGE_SIZE:
                break
            (crc,) = _CRC.unpack_from(buf, 44)
            if zlib.crc32(buf[0:44]) == crc:
                out.append(bytes(buf[:MESSAGE_SIZE]))
                del buf[:MESSAGE_SIZE]
            else:
                self.rejected["crc"] += 1
                del buf[:1]
        return out
