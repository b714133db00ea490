"""A mock Moog 6DOF2000E motion-base computer (MBC): the rig side of :mod:`seacue.link.moog`.

It emulates what the host sees of an MBC, on the configured Stewart geometry:

- States: POWER_UP for ``power_up_s``, then IDLE. DOF_MODE / LENGTH_MODE are taken in
  POWER_UP or IDLE (DOF is the default). START (heave in [-0.4572, 0] m, every other DOF 0)
  or ENGAGE (all DOF 0) is taken in IDLE: STANDBY while the actuators ramp from the settled
  position to the start position at ``ramp_speed``, then ENGAGED. NEW_POSITION is valid in
  every state and applied when ENGAGED (the latest one received during STANDBY is the first
  target, as the MBC would do: hence "hold neutral until ENGAGED"). PARK, in ENGAGED or
  STANDBY: PARKING down to the settled position, then IDLE. RESET, in FAULT2 or INHIBITED:
  IDLE with the latched faults cleared. INHIBIT (IDLE, POWER_UP): INHIBITED. DISABLE: the
  actuators settle and the state stays DISABLED. MDA_MODE and LOW_LIM_* are acknowledged and
  otherwise ignored (the Moog MDA is not emulated).
- Latched faults: INVALID_FRAME for a frame of the wrong size, an unknown command word or a
  non-finite value (the frame is ignored); CMD_RANGE_ERR for a command the rig cannot reach
  (outside the stroke, or an engage frame with the wrong DOF; the frame is ignored, never
  clamped); WATCHDOG when no valid frame arrives for ``timeout_s`` in STANDBY or ENGAGED, which
  moves to FAULT2 and parks under power. Latched faults clear on RESET and on the next accepted
  engage.
- A 40-byte response after every datagram and at least every ``feedback_period_s`` to the
  last sender, with the measured DOF (forward kinematics of the simulated lengths) or, in
  LENGTH mode, the lengths (feedback-type bit set); discrete I/O BASE_AT_HOME when settled,
  AMP_ENABLE_CMD while powered.

- One host at a time: the accepted engage (START or ENGAGE) binds the MBC to its sender; until
  it has been at rest (not powered, on the park lengths) for
  :data:`~seacue.rigsim.actuators.SEQ_FORGET_PARKED_S`, frames from any other sender are
  rejected unread (counted ``foreign_host``): they neither move the rig, nor feed its
  watchdog, nor latch a fault. They are still answered (the MBC's response carries no field
  that could tell that host it is not in control; the protocol has no sequence number).

The thresholds (watchdog time, low-rate detection) of a real MBC are in CDS7237/7238, which
were not available; LOW_IDLE_RATE is not emulated.
"""

from __future__ import annotations

import logging

import numpy as np

from seacue.errors import KinematicsError, ProtocolError
from seacue.link.moog import (
    MCW,
    START_HEAVE_MIN,
    CommandMode,
    MoogConfig,
    MoogFault,
    MoogIO,
    MoogResponse,
    MoogState,
    decode_frame,
    encode_response,
)
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics, inverse_kinematics
from seacue.rigsim.actuators import SEQ_FORGET_PARKED_S, ActuatorSim, MockRigParams

__all__ = ["MoogMockRig"]

log = logging.getLogger(__name__)

_POWERED = (MoogState.STANDBY, MoogState.ENGAGED, MoogState.PARKING)


class MoogMockRig(ActuatorSim):
    """The emulated MBC (no I/O). Times are seconds on any monotonic clock.

    Parameters
    ----------
    geometry : StewartGeometry
        The simulated rig.
    params : MockRigParams
        Timing and dynamics (``timeout_s`` is the watchdog).
    config : MoogConfig
        How DOF map to the pose (heave sign, neutral) and the length offset; use the same
        as the host to rehearse, or a different one to see what a mismatch does.
    now : float
        Start time [s].
    """

    protocol = "moog"

    def __init__(
        self,
        geometry: StewartGeometry,
        params: MockRigParams,
        config: MoogConfig,
        now: float,
    ) -> None:
        super().__init__(geometry, params)
        self.config = config
        self.state = MoogState.POWER_UP
        self.mode = CommandMode.DOF
        self.latched = MoogFault.NONE
        self.frames = 0
        self.rejected: dict[str, int] = {}
        self.ignored = 0
        self._t = now
        self._t0 = now
        self._last_valid = now
        self._pending: np.ndarray | None = None
        self._pose_guess: np.ndarray | None = None
        self.bound = False
        self.peer: object = None
        self._rest_since: float | None = None
        self.transitions: list[tuple[float, MoogState]] = [(now, self.state)]

    # -- state ----------------------------------------------------------------------------------

    def _set_state(self, state: MoogState, now: float) -> None:
        if state is not self.state:
            log.info("MBC %s -> %s at %.3f s", self.state.name, state.name, now - self._t0)
            self.state = state
            self.transitions.append((now, state))
            self.velocity[:] = 0.0

    def _reject(self, reason: str, fault: MoogFault) -> None:
        self.rejected[reason] = self.rejected.get(reason, 0) + 1
        self.latched |= fault

    @property
    def parked(self) -> bool:
        """Not powered and settled on the park lengths."""
        settled = bool(np.all(np.abs(self.lengths - self.geometry.park_lengths) < 1e-6))
        return self.state not in _POWERED and settled

    @property
    def state_code(self) -> int:
        """Numeric state for telemetry (the encoded machine state)."""
        return int(self.state)

    # -- inputs ---------------------------------------------------------------------------------

    def _lengths_for(self, values: tuple[float, ...]) -> np.ndarray | None:
        if self.mode is CommandMode.LENGTH:
            lengths = np.array(values) + self.config.length_offset
        else:
            lengths = inverse_kinematics(self.geometry, self.config.dof_to_pose(values))
        return lengths if self.geometry.within_stroke(lengths) else None

    def _release_if_rested(self, now: float) -> None:
        if not self.parked:
            self._rest_since = None
            return
        if self._rest_since is None:
            self._rest_since = now
        if self.bound and now - self._rest_since >= SEQ_FORGET_PARKED_S:
            log.info("MBC at rest for %.1f s: released by %s", now - self._rest_since, self.peer)
            self.bound = False
            self.peer = None

    def handle_input(
        self, data: bytes, now: float, stream: bool = False, peer: object = None
    ) -> bool:
        """One datagram received at ``now`` from ``peer``; True if it was a valid frame from
        the host the MBC obeys."""
        self.advance(now)
        self._release_if_rested(now)
        if self.bound and peer != self.peer:
            self.rejected["foreign_host"] = self.rejected.get("foreign_host", 0) + 1
            if self.rejected["foreign_host"] == 1:
                log.warning("rejected a frame from %s: the MBC is bound to %s", peer, self.peer)
            return False
        try:
            mcw, values = decode_frame(data)
        except ProtocolError as exc:
            self._reject(exc.reason, MoogFault.INVALID_FRAME)
            return False
        self.frames += 1
        self._last_valid = now
        st = self.state
        if mcw is MCW.NEW_POSITION:
            lengths = self._lengths_for(values)
            if lengths is None:
                self._reject("range", MoogFault.CMD_RANGE_ERR)
            elif st is MoogState.ENGAGED:
                self.target = lengths
            elif st is MoogState.STANDBY:
                self._pending = lengths
        elif mcw in (MCW.DOF_MODE, MCW.LENGTH_MODE):
            if st in (MoogState.IDLE, MoogState.POWER_UP):
                self.mode = CommandMode.DOF if mcw is MCW.DOF_MODE else CommandMode.LENGTH
            else:
                self.ignored += 1
        elif mcw in (MCW.START, MCW.ENGAGE):
            self._engage(mcw, values, now)
            if self.state is MoogState.STANDBY and not self.bound:
                self.bound = True
                self.peer = peer
                log.info("engaged by %s: bound to it", peer)
        elif mcw is MCW.PARK:
            if st in (MoogState.ENGAGED, MoogState.STANDBY):
                self._set_state(MoogState.PARKING, now)
            else:
                self.ignored += 1
        elif mcw is MCW.RESET:
            if st in (MoogState.FAULT2, MoogState.INHIBITED):
                self.latched = MoogFault.NONE
                self._set_state(MoogState.IDLE, now)
            else:
                self.ignored += 1
        elif mcw is MCW.INHIBIT:
            if st in (MoogState.IDLE, MoogState.POWER_UP):
                self._set_state(MoogState.INHIBITED, now)
            else:
                self.ignored += 1
        elif mcw is MCW.DISABLE:
            self._set_state(MoogState.DISABLED, now)
        else:
            self.ignored += 1  # MDA_MODE, LOW_LIM_*: not emulated
        return True

    def _engage(self, mcw: MCW, values: tuple[float, ...], now: float) -> None:
        if self.state is not MoogState.IDLE:
            self.ignored += 1
            return
        others = [v for i, v in enumerate(values) if i != 2]
        heave = values[2]
        ok_heave = START_HEAVE_MIN <= heave <= 0.0 if mcw is MCW.START else heave == 0.0
        if any(others) or not ok_heave:
            self._reject("engage_values", MoogFault.CMD_RANGE_ERR)
            return
        pose = self.config.dof_to_pose((0.0, 0.0, heave, 0.0, 0.0, 0.0))
        start = inverse_kinematics(self.geometry, pose)
        if not self.geometry.within_stroke(start):
            self._reject("range", MoogFault.CMD_RANGE_ERR)
            return
        self.latched = MoogFault.NONE
        self.target = start
        self._pending = None
        self._set_state(MoogState.STANDBY, now)

    def park(self, now: float) -> None:
        """Park under power (as on PARK), for example on SIGTERM."""
        self.advance(now)
        if self.state in (MoogState.ENGAGED, MoogState.STANDBY):
            self._set_state(MoogState.PARKING, now)

    # -- dynamics -------------------------------------------------------------------------------

    def advance(self, now: float) -> None:
        """Integrate up to ``now``."""
        p = self.params
        park = self.geometry.park_lengths
        while self._t < now:
            h = min(p.substep_s, now - self._t)
            t = self._t + h
            st = self.state
            if st is MoogState.POWER_UP and t - self._t0 >= p.power_up_s:
                self._set_state(MoogState.IDLE, t)
            elif st in (MoogState.STANDBY, MoogState.ENGAGED) and t - self._last_valid > (
                p.timeout_s
            ):
                log.warning("MBC watchdog: no valid frame for %.3f s", t - self._last_valid)
                self.latched |= MoogFault.WATCHDOG
                self._set_state(MoogState.FAULT2, t)
            st = self.state
            if st is MoogState.STANDBY:
                if self._ramp(self.target, h):
                    if self._pending is not None:
                        self.target = self._pending
                    self._set_state(MoogState.ENGAGED, t)
            elif st is MoogState.ENGAGED:
                self._servo(h)
            elif st is MoogState.PARKING:
                if self._ramp(park, h):
                    self._set_state(MoogState.IDLE, t)
            elif st in (MoogState.FAULT2, MoogState.FAULT1, MoogState.FAULT3, MoogState.DISABLED):
                self._ramp(park, h)
            self._t = t

    # -- outputs --------------------------------------------------------------------------------

    def response(self, now: float) -> MoogResponse:
        """The response at ``now``."""
        self.advance(now)
        io = MoogIO.NONE
        if np.all(np.abs(self.lengths - self.geometry.park_lengths) < 1e-6):
            io |= MoogIO.BASE_AT_HOME
        if self.state in _POWERED:
            io |= MoogIO.AMP_ENABLE_CMD | MoogIO.DRIVE_BUS_SENSE
        if self.mode is CommandMode.LENGTH:
            values = tuple(float(v) - self.config.length_offset for v in self.lengths)
        else:
            try:
                pose = forward_kinematics(self.geometry, self.lengths, self._pose_guess)
                self._pose_guess = pose
            except KinematicsError:  # pragma: no cover - lengths stay in stroke
                pose = np.zeros(6)
            values = self.config.pose_to_dof(pose)
        return MoogResponse(
            self.latched,
            io,
            self.state,
            self.mode,
            self.mode is CommandMode.LENGTH,
            values,
        )

    def reply(self, now: float, peer: object = None) -> bytes:
        """The 40-byte response datagram (the same for every ``peer``)."""
        return encode_response(self.response(now))

    def summary(self) -> dict[str, object]:
        """Counters for a report."""
        return {
            "protocol": self.protocol,
            "final_state": self.state.name,
            "mode": self.mode.name,
            "accepted": self.frames,
            "rejected": sum(self.rejected.values()),
            "rejected_by_reason": dict(self.rejected),
            "ignored": self.ignored,
            "latched_faults": [f.name for f in MoogFault if f and f in self.latched],
            "states": [s.name for _, s in self.transitions],
        }
