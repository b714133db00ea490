"""A mock DIY controller that reads template frames (:mod:`seacue.link.template`).

It parses the same format the service sends (rejecting and counting what does not match),
maps the integers back to actuator lengths and moves six simulated actuators toward them: a
small controller has no engage sequence, so the first valid frame starts the motion (ENGAGED)
and a stop string, or no valid frame for ``timeout_s``, ramps the actuators to the park
lengths (PARKED), as the idle timeouts of such controllers do. It sends nothing back: these
controllers give no feedback, which is exactly what the service must then live without.

One host at a time: the frame that starts the motion binds the controller to its sender;
until it has been PARKED for :data:`~seacue.rigsim.actuators.SEQ_FORGET_PARKED_S`, datagrams
from any other sender are dropped unread (counted ``foreign_host``). Over a serial line there
is one sender.

States (for telemetry): 0 PARKED, 1 ENGAGED, 2 PARKING.
"""

from __future__ import annotations

import enum
import logging

import numpy as np

from seacue.link.template import TemplateCodec, TemplateDecoder
from seacue.platform.geometry import StewartGeometry
from seacue.rigsim.actuators import SEQ_FORGET_PARKED_S, ActuatorSim, MockRigParams

__all__ = ["TemplateMockRig"]

log = logging.getLogger(__name__)


class TemplateState(enum.IntEnum):
    """States of the mock controller."""

    PARKED = 0
    ENGAGED = 1
    PARKING = 2


class TemplateMockRig(ActuatorSim):
    """The mock controller (no I/O).

    Parameters
    ----------
    geometry : StewartGeometry
        The simulated rig.
    params : MockRigParams
        Timing and dynamics.
    codec : TemplateCodec
        The format and the value mapping (the same as the service's).
    now : float
        Start time [s].
    """

    protocol = "template"

    def __init__(
        self, geometry: StewartGeometry, params: MockRigParams, codec: TemplateCodec, now: float
    ) -> None:
        super().__init__(geometry, params)
        self.codec = codec
        self.decoder = TemplateDecoder(codec.format)
        self.state = TemplateState.PARKED
        self.accepted = 0
        self.out_of_stroke = 0
        self.starts = 0
        self.stops = 0
        self.foreign_host = 0
        self.bound = False
        self.peer: object = None
        self._parked_at = now
        self._t = now
        self._t0 = now
        self._last_valid = now
        self.transitions: list[tuple[float, TemplateState]] = [(now, self.state)]

    def _set_state(self, state: TemplateState, now: float) -> None:
        if state is not self.state:
            log.info("controller %s -> %s at %.3f s", self.state.name, state.name, now - self._t0)
            self.state = state
            self.transitions.append((now, state))
            self.velocity[:] = 0.0
            if state is TemplateState.PARKED:
                self._parked_at = now

    @property
    def parked(self) -> bool:
        """At rest."""
        return self.state is TemplateState.PARKED

    @property
    def state_code(self) -> int:
        """Numeric state for telemetry."""
        return int(self.state)

    def handle_input(
        self, data: bytes, now: float, stream: bool = False, peer: object = None
    ) -> bool:
        """A datagram or a chunk of a serial stream from ``peer``; True if a frame was
        applied."""
        self.advance(now)
        if (
            self.bound
            and self.state is TemplateState.PARKED
            and now - self._parked_at >= SEQ_FORGET_PARKED_S
        ):
            log.info("parked for %.1f s: released by %s", now - self._parked_at, self.peer)
            self.bound = False
            self.peer = None
        if self.bound and peer != self.peer:
            self.foreign_host += 1
            if self.foreign_host == 1:
                log.warning("dropped input from %s: the controller is bound to %s", peer, self.peer)
            return False
        events = self.decoder.feed(data) if stream else self.decoder.feed_datagram(data)
        applied = False
        for ev in events:
            if ev.kind == "start":
                self.starts += 1
            elif ev.kind == "stop":
                self.stops += 1
                self.park(now)
            else:
                lengths = self.codec.values(ev.counts)
                if not self.geometry.within_stroke(lengths):
                    # A value range wider than the stroke: reject, never clamp.
                    self.out_of_stroke += 1
                    continue
                self.target = lengths
                self.accepted += 1
                self._last_valid = now
                applied = True
                if self.state is not TemplateState.ENGAGED:
                    self._set_state(TemplateState.ENGAGED, now)
                    if not self.bound:
                        self.bound = True
                        self.peer = peer
                        log.info("started by %s: bound to it", peer)
        return applied

    def park(self, now: float) -> None:
        """Ramp to the park lengths."""
        self.advance(now)
        if self.state is TemplateState.ENGAGED:
            self._set_state(TemplateState.PARKING, now)

    def advance(self, now: float) -> None:
        """Integrate up to ``now``."""
        p = self.params
        while self._t < now:
            h = min(p.substep_s, now - self._t)
            t = self._t + h
            if self.state is TemplateState.ENGAGED and t - self._last_valid > p.timeout_s:
                log.warning("no valid frame for %.3f s: parking", t - self._last_valid)
                self._set_state(TemplateState.PARKING, t)
            if self.state is TemplateState.ENGAGED:
                self._servo(h)
            elif self.state is TemplateState.PARKING and self._ramp(self.geometry.park_lengths, h):
                self._set_state(TemplateState.PARKED, t)
            self._t = t

    def reply(self, now: float, peer: object = None) -> bytes:
        """Nothing: these controllers send no feedback."""
        self.advance(now)
        return b""

    def summary(self) -> dict[str, object]:
        """Counters for a report."""
        reasons = dict(self.decoder.rejected)
        if self.out_of_stroke:
            reasons["out_of_stroke"] = self.out_of_stroke
        if self.foreign_host:
            reasons["foreign_host"] = self.foreign_host
        return {
            "protocol": self.protocol,
            "final_state": self.state.name,
            "accepted": self.accepted,
            "rejected": sum(reasons.values()),
            "rejected_by_reason": reasons,
            "starts": self.starts,
            "stops": self.stops,
            "states": [s.name for _, s in self.transitions],
            "target": np.round(self.target, 6).tolist(),
        }
