"""The native protocol (:mod:`seacue.link.native`) behind the common
:class:`~seacue.link.codec.RigCodec` interface: commands with a random starting ``seq``, feedback
in order by the rig's clock, a restarted rig and another host told apart.
"""

from __future__ import annotations

import logging
import math
import secrets
import time
from collections import Counter
from collections.abc import Callable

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
from seacue.link.native import (
    Command,
    Feedback,
    Kind,
    RigState,
    checked_key,
    decode_command,
    decode_feedback,
    encode_command,
)
from seacue.platform.geometry import StewartGeometry
from seacue.wire import seq_newer

__all__ = ["RESTART_JUMP_US", "NativeCodec"]

log = logging.getLogger(__name__)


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
    sends_poses = False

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
        self.key = checked_key(key)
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
