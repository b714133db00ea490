"""A simulated 6-actuator rig that speaks the native protocol (v1, or v2 with a key).

:class:`MockRig` is the rig itself (state machine, actuator dynamics, faults), driven by explicit
times so that tests can run it faster than real time; :func:`serve` puts it on a UDP socket or a
serial port (:mod:`seacue.rigsim.server`, which also runs the Moog and template mock rigs of
:mod:`seacue.rigsim.moog` and :mod:`seacue.rigsim.template`, built on the same
:class:`~seacue.rigsim.actuators.ActuatorSim`).

States: PARKED until the first valid LENGTHS command; ENGAGING while every actuator ramps from
its present length to the commanded one at ``ramp_speed``; ENGAGED while tracking through a
first-order servo lag with velocity and acceleration limits; PARKING while it ramps down to the
park lengths, then PARKED. No valid command for ``timeout_s`` sets the timeout fault and parks; a
PARK command parks without a fault. A command with a length outside the stroke is rejected
(fault bit 1) and never clamped. Fault bits 1, 2 and 8 report events since the previous
feedback; bit 4 (timeout) stays set until the rig engages again.

Once the rig has been PARKED for :data:`~seacue.rigsim.actuators.SEQ_FORGET_PARKED_S` (1 s), it
forgets the last accepted ``seq``, so a restarted host that counts again from 1 is heard
(otherwise it would be ignored for up to 2^31 commands). That is safe: the ``seq`` rule exists
to drop duplicated and reordered datagrams, and a datagram delayed by more than a second is not
plausible on a rig's link (UDP on a LAN, a serial line); and whatever is accepted then can only
start the engage ramp of a parked rig at ``ramp_speed``, as a new host's first command would.

**One host at a time.** The command that engages the rig binds it to its sender (the host's
address and port, ``peer``): from then on the rig applies commands only from that host, until
it has been PARKED for :data:`SEQ_FORGET_PARKED_S` again. A datagram from any other sender is
rejected unread (counted ``foreign_host``) and answered with a feedback message that carries
the bound host's applied ``seq`` and fault bit 8, so that a second host sees that it does not
command the rig (:class:`~seacue.link.nativecodec.NativeCodec` marks such a status
``foreign``); unsolicited feedback goes to the bound host only. A stranger's datagrams never
refresh the watchdog and never set bit 8 in the bound host's feedback (the ``rejected`` count
there includes them).

With a key the rig speaks v2 only: v1 commands are rejected (``unkeyed``), as are commands
whose MAC does not match (``mac``), and its feedback carries the MAC.
"""

from __future__ import annotations

import logging

import numpy as np

from seacue.link.native import (
    Command,
    CommandReceiver,
    Fault,
    Feedback,
    Kind,
    NativeStreamDecoder,
    RigState,
    encode_feedback,
)
from seacue.platform.geometry import StewartGeometry
from seacue.rigsim.actuators import SEQ_FORGET_PARKED_S, ActuatorSim, MockRigParams

__all__ = ["MockRig"]

log = logging.getLogger(__name__)


class MockRig(ActuatorSim):
    """The simulated rig (no I/O). Times are seconds on any monotonic clock.

    Parameters
    ----------
    geometry : StewartGeometry
        Stroke, velocity and acceleration limits, park lengths.
    params : MockRigParams
        Behaviour.
    now : float
        Start time [s].
    key : bytes, optional
        The shared key: v2 only with it, v1 only without.

    Attributes
    ----------
    peer : object
        The host the rig is bound to (any hashable sender identity: ``(address, port)`` on
        UDP), or None while it is free (:attr:`bound`).
    """

    protocol = "native"

    def __init__(
        self,
        geometry: StewartGeometry,
        params: MockRigParams,
        now: float,
        key: bytes | None = None,
    ) -> None:
        super().__init__(geometry, params)
        self.receiver = CommandReceiver(key)
        self.key = self.receiver.key
        self.bound = False
        self.peer: object = None
        self.state = RigState.PARKED
        self.applied_seq = 0
        self.stroke_rejections = 0
        self._events = Fault.NONE
        self._latched = Fault.NONE
        self._t = now
        self._t0 = now
        self._last_valid = now
        self._parked_at = now
        self._last_t_us = -1
        self._stream: NativeStreamDecoder | None = None
        self.transitions: list[tuple[float, RigState]] = [(now, self.state)]

    # -- inputs -------------------------------------------------------------------------------

    @property
    def rejected(self) -> int:
        """Datagrams rejected (malformed, stale or out of stroke; on a stream, also the
        candidate messages with a bad CRC)."""
        stream = self._stream.dropped if self._stream is not None else 0
        return self.receiver.rejected_total + self.stroke_rejections + stream

    def is_stranger(self, peer: object) -> bool:
        """True if the rig is bound to another host than ``peer``."""
        return self.bound and peer != self.peer

    def handle(self, data: bytes, now: float, peer: object = None) -> Command | None:
        """Process one datagram received at ``now`` from ``peer`` (the sender's identity,
        e.g. ``(address, port)``); returns the command if it was applied."""
        self.advance(now)
        if self.state is RigState.PARKED and now - self._parked_at >= SEQ_FORGET_PARKED_S:
            if self.receiver.last_seq is not None:
                log.info(
                    "parked for %.1f s: forgetting the last seq %d (a new host may start again)",
                    now - self._parked_at,
                    self.receiver.last_seq,
                )
                self.receiver.forget_seq()
            if self.bound:
                log.info("parked for %.1f s: released by %s", now - self._parked_at, self.peer)
                self.bound = False
                self.peer = None
        if self.is_stranger(peer):
            self.receiver.rejected["foreign_host"] += 1
            if self.receiver.rejected["foreign_host"] == 1:
                log.warning("rejected a datagram from %s: the rig is bound to %s", peer, self.peer)
            return None
        cmd = self.receiver.accept(data)
        if cmd is None:
            self._events |= Fault.REJECTED_PACKET
            return None
        if cmd.kind is Kind.LENGTHS:
            lengths = np.array(cmd.lengths)
            lo, hi = self.geometry.stroke
            if np.any(lengths < lo) or np.any(lengths > hi):
                self.stroke_rejections += 1
                self._events |= Fault.OUT_OF_STROKE
                log.warning("rejected command %d: lengths %s outside stroke", cmd.seq, cmd.lengths)
                return None
            self.target = lengths
            if self.state in (RigState.PARKED, RigState.PARKING):
                self._latched &= ~Fault.COMMAND_TIMEOUT
                self._set_state(RigState.ENGAGING, now)
                if not self.bound:
                    self.bound = True
                    self.peer = peer
                    log.info("engaged by %s: bound to it", peer)
        elif cmd.kind is Kind.PARK:
            if self.state is not RigState.PARKED:
                self._set_state(RigState.PARKING, now)
        # HOLD: keep the target; it still counts as a valid command for the watchdog.
        self.applied_seq = cmd.seq
        self._last_valid = now
        return cmd

    def park(self, now: float) -> None:
        """Start parking (as on a PARK command), for example on SIGTERM."""
        self.advance(now)
        if self.state not in (RigState.PARKED, RigState.PARKING):
            self._set_state(RigState.PARKING, now)

    # -- the face serve() uses (shared by every mock protocol) --------------------------------

    def handle_input(
        self, data: bytes, now: float, stream: bool = False, peer: object = None
    ) -> bool:
        """A datagram from ``peer`` (or, with ``stream``, a chunk of a serial byte stream);
        True if a command was applied."""
        if not stream:
            return self.handle(data, now, peer) is not None
        if self._stream is None:
            self._stream = NativeStreamDecoder(key=self.key)
        before = self._stream.rejected.total()
        applied = False
        for msg in self._stream.feed(data):
            applied |= self.handle(msg, now, peer) is not None
        if self._stream.rejected.total() > before:
            self._events |= Fault.REJECTED_PACKET
        return applied

    def reply(self, now: float, peer: object = None) -> bytes:
        """The feedback datagram to send now to ``peer`` (see :meth:`feedback`)."""
        return encode_feedback(self.feedback(now, peer), self.key)

    @property
    def parked(self) -> bool:
        """At rest."""
        return self.state is RigState.PARKED

    @property
    def state_code(self) -> int:
        """Numeric state for telemetry."""
        return int(self.state)

    # -- dynamics -----------------------------------------------------------------------------

    def _set_state(self, state: RigState, now: float) -> None:
        if state is not self.state:
            log.info("rig %s -> %s at %.3f s", self.state.name, state.name, now - self._t0)
            self.state = state
            self.transitions.append((now, state))
            if state in (RigState.ENGAGING, RigState.PARKING, RigState.PARKED):
                self.velocity[:] = 0.0
            if state is RigState.PARKED:
                self._parked_at = now

    def advance(self, now: float) -> None:
        """Integrate the actuators up to ``now`` (no-op if ``now`` is not later)."""
        p = self.params
        while self._t < now:
            h = min(p.substep_s, now - self._t)
            t = self._t + h
            if (
                self.state in (RigState.ENGAGING, RigState.ENGAGED)
                and t - self._last_valid > p.timeout_s
            ):
                self._latched |= Fault.COMMAND_TIMEOUT
                log.warning("no valid command for %.3f s: parking", t - self._last_valid)
                self._set_state(RigState.PARKING, t)
            if self.state is RigState.ENGAGING:
                if self._ramp(self.target, h):
                    self._set_state(RigState.ENGAGED, t)
            elif self.state is RigState.ENGAGED:
                if self._servo(h):
                    self._events |= Fault.VELOCITY_LIMIT
            elif self.state is RigState.PARKING and self._ramp(self.geometry.park_lengths, h):
                self._set_state(RigState.PARKED, t)
            self._t = t

    # -- outputs ------------------------------------------------------------------------------

    def feedback(self, now: float, peer: object = None) -> Feedback:
        """Feedback at ``now`` for ``peer``: reports and clears the event fault bits, or, for
        a host the rig is not bound to, reports the rejected-packet bit (its datagrams are
        not applied) and leaves the bound host's events alone."""
        self.advance(now)
        if self.is_stranger(peer):
            faults = Fault.REJECTED_PACKET | self._latched
        else:
            faults = self._events | self._latched
            self._events = Fault.NONE
        # The rig's clock stamps every feedback message distinctly (replies to datagrams
        # handled at one instant would otherwise repeat t_us and seq: a host drops repeats).
        t_us = max(round((now - self._t0) * 1e6), self._last_t_us + 1)
        self._last_t_us = t_us
        return Feedback(
            seq=self.applied_seq,
            t_us=t_us,
            state=self.state,
            faults=faults,
            rejected=min(self.rejected, 0xFFFF),
            lengths=tuple(float(v) for v in self.lengths),
        )

    def summary(self) -> dict[str, object]:
        """Counters for a report."""
        reasons = dict(self.receiver.rejected)
        if self.stroke_rejections:
            reasons["out_of_stroke"] = self.stroke_rejections
        if self._stream is not None:
            reasons |= {f"stream_{k}": v for k, v in self._stream.rejected.items()}
        return {
            "protocol": self.protocol,
            "final_state": self.state.name,
            "accepted": self.receiver.accepted,
            "rejected": self.rejected,
            "rejected_by_reason": reasons,
            "last_seq": self.applied_seq,
            "states": [s.name for _, s in self.transitions],
            "version": 1 if self.key is None else 2,
        }
