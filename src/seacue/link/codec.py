"""One small interface for every rig protocol, and the host-side engage / run / park sequence.

The service talks to any rig the same way. Each tick it has a :class:`Setpoint` (the limited
pose and its actuator lengths); a :class:`RigCodec` turns it into the bytes of that rig's
protocol, and turns whatever the rig sends back into :class:`RigStatus` objects. The codecs:

- :class:`seacue.link.native.NativeCodec`: seacue's native protocol v1 (lengths, with
  sequence numbers and CRC; feedback with state, faults and measured lengths).
- :class:`seacue.link.moog.MoogCodec`: the Moog 6DOF2000E Ethernet interface, in DOF mode
  (pose) or actuator-length mode; feedback with machine state, latched faults and measured
  DOF or lengths.
- :class:`seacue.link.template.TemplateCodec`: user-defined frames for the small
  controllers that SimTools and FlyPT Mover drive (lengths mapped to N-bit integers); these
  give no feedback (``has_feedback`` is False), so the service must rely on its own limits.

The interface (:class:`RigCodec`):

==================  ==========================================================================
``connect(sp)``     bytes to send while establishing the link (Moog: DOF_MODE or LENGTH_MODE at
                    neutral; template: the start string; native: HOLD, to get feedback)
``idle(sp)``        keep-alive while connected but not engaged (Moog: NEW_POSITION at
                    neutral; native: HOLD; template: nothing)
``engage(sp)``      sent at neutral until the rig reports ENGAGED (Moog: START or ENGAGE;
                    native: LENGTHS at neutral; template: a frame at ``sp``, which RigSession
                    moves along a ramp from the park lengths to neutral)
``motion(sp)``      one frame of motion (Moog: NEW_POSITION; native: LENGTHS; template: frame)
``hold(sp)``        keep the last safe setpoint ``sp`` (native: HOLD; others: motion at ``sp``)
``park(sp)``        go to rest (Moog: PARK; native: PARK; template: the stop string, or a
                    frame at the park values if there is no stop string; RigSession sends it
                    only at the end of its own ramp to the park lengths)
``decode(data)``    a list of :class:`RigStatus` (empty if ``data`` was rejected: every decoder
                    counts rejections by reason in ``rejected`` and never raises on bad input)
==================  ==========================================================================

Each encoder returns ``bytes`` (possibly empty: send nothing) and raises
:class:`~seacue.errors.ProtocolError` on a non-finite or out-of-envelope setpoint (lengths are
checked as the rig will read them, after float32 or integer quantisation:
:func:`float32_within`); the service limits before it encodes, so that error means a bug
upstream, not a rig to move. A codec may also have ``reset()`` (forget the feedback ordering),
which :meth:`RigSession.reset` calls.

:class:`RigSession` runs the host side of the life cycle on top of any codec, following the
sequence MCIS uses for the 6DOF2000E (ESTABLISH_COMMS, WAIT_FOR_ENGAGE, ENGAGING, a soft start,
ENGAGED, PARKING), with a fault latch and a feedback watchdog.

References
----------
E. Loewenthal, MCIS (motion cueing interface for X-Plane to a Moog 6DOF2000E),
``src/MCIS_MB_interface.cpp``, BSD-3 licence (host state machine and soft start).
"""

from __future__ import annotations

import enum
import functools
import logging
import math
import struct
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError, ProtocolError, SeacueError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics
from seacue.platform.setpoint import Setpoint

if TYPE_CHECKING:
    from seacue.platform.gate import FollowingMonitor, MotionGate

_F32 = struct.Struct("<f")

__all__ = [
    "Phase",
    "PoseTracker",
    "RigCodec",
    "RigSession",
    "RigStatus",
    "Setpoint",
    "StatusState",
    "float32_within",
    "reason_of",
]

log = logging.getLogger(__name__)


def reason_of(exc: ProtocolError) -> str:
    """The reason word that starts a decoder's :class:`ProtocolError` message."""
    return str(exc).split(":", 1)[0]


@functools.lru_cache(maxsize=1024)
def _flag_names(kind: type, value: int) -> tuple[str, ...]:
    flags = kind(value)
    return tuple(f.name for f in kind if f and f in flags)  # type: ignore[misc]


def flag_names(flags: enum.IntFlag) -> tuple[str, ...]:
    """Names of the set bits of a fault word (cached: decoders call it for every message)."""
    return _flag_names(type(flags), int(flags))


def float32_within(
    values: ArrayLike, stroke: tuple[float, float], offset: float = 0.0, what: str = "lengths"
) -> tuple[float, ...]:
    """The float32 values to put on the wire for ``values - offset``, each of which lands
    inside ``stroke`` once the receiver adds ``offset`` back.

    A value inside the stroke whose nearest float32 falls just outside (1.2 m becomes
    1.2000000477 m) is sent as the float32 next to it on the inside, one float32 step
    (at most 1.2e-7 m for lengths below 2 m) away; the check is then made on the values as
    the receiver reads them.

    Raises
    ------
    ProtocolError
        If a value is not finite or lies outside ``stroke`` (``what`` names the values).
    """
    lo, hi = stroke
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    # Fast path (every command goes through here): scalar checks and float32 rounding.
    out = []
    for x in v.tolist():
        if not lo <= x <= hi:  # NaN fails too
            raise ProtocolError(
                f"{what} outside the stroke [{lo}, {hi}] m: {v.tolist()}", reason="stroke"
            )
        w = _F32.unpack(_F32.pack(x - offset))[0]
        if not lo <= w + offset <= hi:
            break
        out.append(w)
    else:
        return tuple(out)
    wire = (v - offset).astype(np.float32)
    back = wire.astype(np.float64) + offset
    wire = np.where(back > hi, np.nextafter(wire, np.float32(-np.inf)), wire)
    wire = np.where(back < lo, np.nextafter(wire, np.float32(np.inf)), wire)
    back = wire.astype(np.float64) + offset
    if np.any(back < lo) or np.any(back > hi):
        raise ProtocolError(
            f"{what} cannot be sent as float32 inside [{lo}, {hi}] m: {v.tolist()}",
            reason="stroke",
        )
    return tuple(wire.tolist())


class PoseTracker:
    """Forward kinematics of measured lengths, warm-started from the previous solution.

    Returns None for lengths it cannot solve (counted as ``fk`` in ``rejected``), so a bad
    measurement never raises into the caller.
    """

    def __init__(self, geometry: StewartGeometry, rejected: Counter[str] | None = None) -> None:
        from seacue.platform.forward import compiled_fk

        self.geometry = geometry
        self.rejected: Counter[str] = Counter() if rejected is None else rejected
        self.guess: FloatArray | None = None
        compiled_fk(geometry)  # load (or build) the compiled FK now, not inside a loop

    def __call__(self, lengths: FloatArray) -> FloatArray | None:
        try:
            pose = forward_kinematics(self.geometry, lengths, self.guess)
        except KinematicsError:
            self.rejected["fk"] += 1
            return None
        self.guess = pose
        return pose


class StatusState(enum.IntEnum):
    """The common rig state every codec maps its own states to."""

    UNKNOWN = 0  #: powering up, inhibited, or not reported
    PARKED = 1  #: at rest and ready to engage (native PARKED, Moog IDLE)
    ENGAGING = 2  #: rising to neutral (native ENGAGING, Moog STANDBY)
    ENGAGED = 3  #: tracking commands
    PARKING = 4  #: returning to rest
    FAULT = 5  #: faulted (native FAULT, Moog FAULT1/2/3 and DISABLED)


@dataclass(frozen=True)
class RigStatus:
    """A decoded feedback message, in common terms.

    Attributes
    ----------
    state : StatusState
        Common state.
    state_name : str
        The protocol's own state name (for example ``"STANDBY"``).
    faults : tuple of str
        Names of the fault bits set (protocol names).
    fault_bits : int
        The raw fault word.
    lengths : ndarray (6,) or None
        Measured actuator lengths [m], if the rig reports them (or they follow from its pose).
    pose : ndarray (6,) or None
        Measured pose [m, rad] in seacue's convention, if the rig reports it (or it follows
        from the lengths by forward kinematics).
    seq : int or None
        Sequence number of the last command the rig applied, if the protocol has one.
    foreign : bool
        True if ``seq`` is not one this host sent, after one that it sent was applied:
        another host commands the rig (the session latches a fault).
    """

    state: StatusState
    state_name: str
    faults: tuple[str, ...] = ()
    fault_bits: int = 0
    lengths: FloatArray | None = None
    pose: FloatArray | None = None
    seq: int | None = None
    foreign: bool = False


@runtime_checkable
class RigCodec(Protocol):
    """The face every rig protocol shows the service (see the module docstring)."""

    name: str
    has_feedback: bool
    rejected: Counter[str]

    def connect(self, sp: Setpoint) -> bytes:
        """Bytes that establish the link (empty if the protocol has none)."""

    def idle(self, sp: Setpoint) -> bytes:
        """Keep-alive while not engaged (empty if none)."""

    def engage(self, sp: Setpoint) -> bytes:
        """The engage request at the neutral setpoint ``sp``."""

    def motion(self, sp: Setpoint) -> bytes:
        """One motion frame."""

    def hold(self, sp: Setpoint) -> bytes:
        """Keep the last safe setpoint ``sp``."""

    def park(self, sp: Setpoint) -> bytes:
        """Go to rest (``sp`` is the last safe setpoint)."""

    def decode(self, data: bytes) -> list[RigStatus]:
        """Statuses in ``data``; rejected input is counted in ``rejected``, never raised."""


class Phase(enum.Enum):
    """Host-side phases of :class:`RigSession`."""

    CONNECTING = "connecting"
    READY = "ready"
    ENGAGING = "engaging"
    SOFT_START = "soft_start"
    RUNNING = "running"
    #: the service fades the cue to neutral before PARK (never a phase of the session itself)
    PARK_FADE = "park_fade"
    PARKING = "parking"
    PARKED = "parked"
    FAULT = "fault"


#: Fault names that mean the rig stopped following the host's commands.
_TIMEOUT_FAULTS = frozenset({"COMMAND_TIMEOUT", "WATCHDOG"})

#: Fault bits that latch a session fault when a running rig reports them in this many
#: statuses within one second, and what that means. One stroke rejection can be a single bad
#: datagram; three in a second mean the host's stroke is not the rig's. A native rig reports
#: VELOCITY_LIMIT when its servo asks for more than its speed limit; in a quarter of the
#: statuses of a second (about 25 at the rig's reply rate of one per command at 100 Hz) it
#: means the service's [rig] limits exceed the rig's. Moog's CMD_RANGE_ERR and ENVELOPE
#: latch a fault on the MBC itself (its state becomes FAULT), which ends the run anyway.
REPEAT_FAULTS: dict[str, tuple[int, str]] = {
    "OUT_OF_STROKE": (3, "the rig rejects the host's lengths (check [rig] stroke)"),
    "VELOCITY_LIMIT": (
        25,
        "the rig is held at its speed limit (the service's [rig] max_velocity or "
        "max_acceleration exceed the rig's)",
    ),
}


class _Ramp:
    """Lengths on a straight line from ``start`` to ``goal`` with no actuator faster than
    ``speed`` [m/s]; the pose along it by forward kinematics, warm-started from the previous
    point (the previous pose is kept where a solve fails)."""

    def __init__(
        self,
        geometry: StewartGeometry,
        start: Setpoint,
        goal: FloatArray,
        speed: float,
        t0: float,
    ) -> None:
        self.start = start.lengths
        self.goal = np.array(goal, dtype=np.float64)
        self.low = np.minimum(self.start, self.goal)
        self.high = np.maximum(self.start, self.goal)
        self.duration = float(np.max(np.abs(self.goal - self.start))) / speed
        self.t0 = t0
        self._at_goal = False
        self._fk = PoseTracker(geometry)
        self._pose = start.pose
        if np.all(np.isfinite(start.pose)):
            self._fk.guess = start.pose

    def at(self, now: float) -> tuple[Setpoint, bool]:
        """The setpoint at ``now`` [s] and whether the ramp has ended (True only after the
        goal itself has been returned once, so that a frame at the goal goes out first)."""
        a = 1.0 if self.duration <= 0.0 else min(1.0, max(0.0, (now - self.t0) / self.duration))
        ended = self._at_goal
        if a >= 1.0:
            self._at_goal = True
            lengths = self.goal
        else:
            # Clipped to the box of the two ends: round-off never leaves the segment.
            lengths = np.clip(self.start + a * (self.goal - self.start), self.low, self.high)
        pose = self._fk(lengths)
        if pose is not None:
            self._pose = pose
        return Setpoint(self._pose, lengths), ended


def _rest_setpoint(geometry: StewartGeometry) -> Setpoint:
    """The park lengths and their pose (NaN where forward kinematics fails)."""
    lengths = geometry.park_lengths
    try:
        pose = forward_kinematics(geometry, lengths)
    except KinematicsError:
        log.warning("forward kinematics of the park lengths failed; the rest pose is unknown")
        pose = np.full(6, math.nan)
    return Setpoint(pose, lengths)


@dataclass
class RigSession:
    """The host side of a rig's life cycle, on any codec.

    Call :meth:`tick` once per sample with the live setpoint and the statuses decoded since
    the last tick; it returns the bytes to send. :meth:`request_engage` and
    :meth:`request_park` are the operator's buttons.

    ===========  ==============================================  ===============================
    phase        sends                                           moves on when
    ===========  ==============================================  ===============================
    CONNECTING   ``connect(neutral)``                            a status received in this phase
                                                                 (at once without feedback)
    READY        ``idle(neutral)``                               engage requested
    ENGAGING     ``engage(neutral)``; without feedback           a status ENGAGED received in
                 ``engage`` along the ramp from the park         this phase; FAULT after
                 lengths to neutral                              ``engage_timeout_s``. Without
                                                                 feedback: the ramp has ended
                                                                 and ``engage_time_s`` passed
    SOFT_START   ``motion`` of ``neutral + a(t) (live -          ``a`` reaches 1 after
                 neutral)``, ``a`` a raised-cosine fade-in       ``soft_start_s``
    RUNNING      ``motion(live)`` (``hold(last safe)`` if the    park requested
                 live setpoint is not finite or refused)
    PARKING      ``park(last safe)``; without feedback           a status PARKED received in
                 ``motion`` along the ramp from the last safe    this phase (without feedback:
                 setpoint to the park lengths, then ``park``     the ramp has ended)
    PARKED       ``idle(neutral)``                               engage requested (to READY)
    FAULT        ``park(last safe)``, latched (without           :meth:`reset`
                 feedback: the park ramp first)
    ===========  ==============================================  ===============================

    FAULT latches on any of (the REFERENCE safety defaults: treat faults as latched, park on
    stale feedback):

    - a status in state FAULT;
    - while SOFT_START or RUNNING, a status in any state other than ENGAGED, or with a
      command-timeout fault (``COMMAND_TIMEOUT``, ``WATCHDOG``): the rig has stopped
      following the host (a native rig that timed out parks, and would re-engage by itself
      on the next LENGTHS);
    - while SOFT_START or RUNNING, a status ``seq`` (where the protocol has one) that has not
      advanced for ``feedback_timeout_s``, although a command goes out every tick: the rig
      answers but applies nothing (commands lost on the way);
    - no status for ``feedback_timeout_s`` while ENGAGING, SOFT_START, RUNNING or PARKING
      (in PARKING the session keeps sending PARK, as FAULT does).

    Entering FAULT drops pending engage and park requests. :meth:`reset` also forgets the
    last status (and the codec's feedback ordering), so a status from before the fault
    cannot confirm anything afterwards; every phase that waits for the rig waits for a status
    received after it began.

    Parameters
    ----------
    codec : RigCodec
        The protocol.
    geometry : StewartGeometry
        For the lengths of blended soft-start poses, and the park lengths.
    soft_start_s : float
        Fade-in time [s] (MCIS rate-limits for 1200 ticks at 120 Hz, i.e. 10 s). 0 removes
        the session's fade: the first RUNNING tick sends the live setpoint as it is, so the
        caller must then blend the cue in itself, through its own limits (the service does).
    engage_timeout_s : float
        Longest wait for ENGAGED [s] (MCIS: 20 s; a 6DOF2000E takes about 11 s). Not used
        without feedback.
    engage_time_s : float
        Without feedback: the shortest time in ENGAGING before the soft start [s] (the ramp
        to neutral may take longer).
    feedback_timeout_s : float
        Longest silence of the rig while moving or parking, and longest time its ``seq`` may
        stand still while running [s].
    ramp_speed : float
        Without feedback: the largest actuator speed of the engage and park ramps [m/s]
        (default 0.02 m/s, the MCIS soft-start rate of 3.4e-4 m per 60 Hz frame). With
        feedback the rig ramps itself.

    Notes
    -----
    MCIS limits the rate to 3.4e-4 m and 0.016 deg per 60 Hz frame during its soft start; a
    fade-in of duration T bounds the added rate by ``pi / (2 T)`` times the distance from
    neutral (0.04 m/s for 0.25 m over 10 s) and ends exactly on the live setpoint, with no
    step when the soft start ends.

    A rig without feedback is assumed at rest on its park lengths when the session starts
    and after a park ramp; the session ramps it from there to neutral (lengths interpolated
    on a straight line, so each actuator moves at most ``ramp_speed``; the pose of each point
    by forward kinematics warm-started from the previous one) and back from the last safe
    setpoint to the park lengths, and sends the stop string (``park``) only at the end.
    """

    codec: RigCodec
    geometry: StewartGeometry
    soft_start_s: float = 10.0
    engage_timeout_s: float = 20.0
    engage_time_s: float = 2.0
    feedback_timeout_s: float = 0.5
    ramp_speed: float = 0.02
    gate: MotionGate | None = None
    following: FollowingMonitor | None = None
    phase: Phase = field(default=Phase.CONNECTING, init=False)
    status: RigStatus | None = field(default=None, init=False)
    error: str | None = field(default=None, init=False)
    transitions: list[tuple[float, Phase]] = field(default_factory=list, init=False)

    def __post_init__(self) -> None:
        for name in ("soft_start_s", "engage_timeout_s", "engage_time_s", "feedback_timeout_s"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v >= 0.0):
                raise SeacueError(f"{name} must be >= 0 s, got {v}")
        v = float(self.ramp_speed)
        if not (math.isfinite(v) and v > 0.0):
            raise SeacueError(f"ramp_speed must be > 0 m/s, got {v}")
        self._neutral = Setpoint.neutral(self.geometry)
        self._rest = _rest_setpoint(self.geometry)
        # Without feedback the last safe setpoint is also where the frames put the rig.
        self._last_safe = self._neutral if self.codec.has_feedback else self._rest
        self._since = 0.0
        self._engage_t = 0.0
        self._run_t = 0.0
        self._last_status_t: float | None = None
        self._n_status = 0  # statuses received so far
        self._n_at_phase = 0  # ... when the present phase began
        self._seq: int | None = None
        self._seq_t = 0.0
        self._engage_req = False
        self._park_req = False
        self._ramp: _Ramp | None = None
        #: Setpoints a codec refused, by reason (``envelope``, ``stroke``, ``range``,
        #: ``nonfinite``); frames the gate stopped, by reason; rig fault bits seen, by name.
        self.codec_refusals: Counter[str] = Counter()
        self.gate_interventions: Counter[str] = Counter()
        self.rig_faults: Counter[str] = Counter()
        #: This tick: the codec's refusal and the gate's interventions ("" if none); True if
        #: what was sent differs from the live setpoint, so the caller's limiter chain must
        #: restart from :attr:`sent` (see :meth:`tick`).
        self.refusal = ""
        self.intervention = ""
        self.resync = False
        #: The last motion frame sent, as the rig reads it (lengths; the pose where known).
        self.sent: Setpoint = self._last_safe
        self._fk_guess: FloatArray | None = None
        self._events: dict[str, deque[float]] = {}
        self._ramp_extra = 0

    # -- operator -------------------------------------------------------------------------------

    def request_engage(self) -> None:
        """Ask to engage (taken in READY and PARKED)."""
        self._engage_req = True
        self._park_req = False

    def request_park(self) -> None:
        """Ask to park (taken in ENGAGING, SOFT_START and RUNNING)."""
        self._park_req = True
        self._engage_req = False

    def reset(self, now: float) -> None:
        """Clear a latched FAULT back to CONNECTING (the rig's own fault needs its own reset).

        Forgets the pending requests, the last status and (``codec.reset()``, where the codec
        has one) the codec's feedback ordering. Without feedback, a reset is refused while
        the park ramp is still running (the rig is not at rest yet).
        """
        if self.phase is not Phase.FAULT:
            return
        if self._ramp is not None:
            log.warning("rig session reset refused: still ramping the rig to its park lengths")
            return
        self.error = None
        self.status = None
        self._last_status_t = None
        self._seq = None
        self._engage_req = False
        self._park_req = False
        codec_reset = getattr(self.codec, "reset", None)
        if callable(codec_reset):
            codec_reset()
        self._set(Phase.CONNECTING, now)

    # -- loop -----------------------------------------------------------------------------------

    def _set(self, phase: Phase, now: float) -> None:
        if phase is not self.phase:
            log.info("rig session %s -> %s", self.phase.value, phase.value)
            self.phase = phase
            self.transitions.append((now, phase))
            self._n_at_phase = self._n_status
        self._since = now

    def _fault(self, now: float, why: str) -> None:
        if self.following is not None:
            self.following.stop()
        if self.phase is not Phase.FAULT:
            log.error("rig session fault: %s", why)
            self.error = why
            moving = self.phase in (Phase.ENGAGING, Phase.SOFT_START, Phase.RUNNING, Phase.PARKING)
            if not self.codec.has_feedback and moving:
                self._ramp = _Ramp(
                    self.geometry, self._last_safe, self._rest.lengths, self.ramp_speed, now
                )
        self._engage_req = False
        self._park_req = False
        self._set(Phase.FAULT, now)

    def _take(self, st: RigStatus, now: float) -> None:
        self.status = st
        self._last_status_t = now
        self._n_status += 1
        if st.seq is not None and st.seq != self._seq:
            self._seq = st.seq
            self._seq_t = now
        for name in st.faults:
            self.rig_faults[name] += 1
        if self.phase is Phase.FAULT:
            return
        faults = f" {', '.join(st.faults)}" if st.faults else ""
        moving = self.phase in (Phase.SOFT_START, Phase.RUNNING)
        if st.foreign:
            self._fault(
                now,
                f"another host commands the rig (it applied seq {st.seq}, which this host "
                "did not send)",
            )
        elif st.state is StatusState.FAULT:
            self._fault(now, f"rig reports {st.state_name}{faults}")
        elif moving and (
            st.state is not StatusState.ENGAGED or _TIMEOUT_FAULTS.intersection(st.faults)
        ):
            self._fault(
                now, f"rig reports {st.state_name}{faults} while the session is {self.phase.value}"
            )
        elif moving:
            why = self._repeated(st, now)
            if why is None and st.lengths is not None and self.following is not None:
                why = self.following.measured(st.lengths, now)
            if why is not None:
                self._fault(now, why)

    def _repeated(self, st: RigStatus, now: float) -> str | None:
        """A message if a fault bit of :data:`REPEAT_FAULTS` has been reported too often
        within the last second."""
        for name in st.faults:
            rule = REPEAT_FAULTS.get(name)
            if rule is None:
                continue
            times = self._events.setdefault(name, deque())
            times.append(now)
            while times and now - times[0] > 1.0:
                times.popleft()
            if len(times) >= rule[0]:
                return f"rig reported {name} in {len(times)} statuses within 1 s: {rule[1]}"
        return None

    def _watchdogs(self, now: float) -> None:
        ph = self.phase
        if not self.codec.has_feedback:
            return
        if ph in (Phase.ENGAGING, Phase.SOFT_START, Phase.RUNNING, Phase.PARKING):
            ref = self._since if ph is Phase.PARKING else self._engage_t
            last = max(ref, -math.inf if self._last_status_t is None else self._last_status_t)
            if now - last > self.feedback_timeout_s:
                where = " while parking" if ph is Phase.PARKING else ""
                self._fault(now, f"no rig feedback for {now - last:.3f} s{where}")
                return
        if ph in (Phase.SOFT_START, Phase.RUNNING) and self._seq is not None:
            still = now - max(self._seq_t, self._run_t)
            if still > self.feedback_timeout_s:
                self._fault(
                    now, f"rig applied no command for {still:.3f} s (seq stays at {self._seq})"
                )

    def tick(self, now: float, live: Setpoint, statuses: list[RigStatus] | None = None) -> bytes:
        """One sample at time ``now`` [s]; returns the bytes to send (may be empty).

        Afterwards :attr:`refusal`, :attr:`intervention` and :attr:`resync` say whether the
        codec refused the live setpoint or the gate changed the frame this tick; when
        :attr:`resync` is True, :attr:`sent` (and ``gate.velocity``) is where the rig was
        sent instead, and the caller restarts its limiter chain from there.
        """
        c = self.codec
        self.refusal = ""
        self.intervention = ""
        self.resync = False
        if not self.transitions:
            self.transitions.append((now, self.phase))
            self._since = now
        for st in statuses or ():
            self._take(st, now)
        self._watchdogs(now)
        ph = self.phase
        fresh = self._n_status > self._n_at_phase and self.status is not None
        state = self.status.state if fresh and self.status is not None else StatusState.UNKNOWN
        if ph is Phase.CONNECTING:
            if not c.has_feedback or fresh:
                self._set(Phase.READY, now)
            return c.connect(self._neutral)
        if ph is Phase.READY:
            if self._engage_req:
                self._engage_req = False
                self._engage_t = now
                self._set(Phase.ENGAGING, now)
                if c.has_feedback:
                    return c.engage(self._neutral)
                self._ramp = _Ramp(
                    self.geometry, self._rest, self._neutral.lengths, self.ramp_speed, now
                )
                if self.gate is not None:
                    self.gate.reset(self._rest.lengths, self._rest.pose)
                ph = Phase.ENGAGING
            else:
                return c.idle(self._neutral)
        if ph is Phase.ENGAGING:
            if self._park_req:
                return self._begin_park(now)
            if c.has_feedback:
                if state is StatusState.ENGAGED:
                    self._begin_soft_start(now)
                elif now - self._since > self.engage_timeout_s:
                    self._fault(now, f"rig did not engage within {self.engage_timeout_s} s")
                    return c.park(self._last_safe)
                else:
                    return c.engage(self._neutral)
            else:
                assert self._ramp is not None  # set on entering ENGAGING without feedback
                sp, done = self._ramp.at(now)
                if done and now - self._since >= self.engage_time_s:
                    self._ramp = None
                    self._begin_soft_start(now)
                else:
                    return self._gated(sp, c.engage, ramp=True)
        if self.phase is Phase.SOFT_START:
            if self._park_req:
                return self._begin_park(now)
            t = now - self._since
            if t >= self.soft_start_s:
                self._set(Phase.RUNNING, now)
            else:
                a = 0.5 - 0.5 * math.cos(math.pi * t / self.soft_start_s)
                return self._motion(Setpoint.from_pose(self.geometry, a * live.pose))
        if self.phase is Phase.RUNNING:
            if self._park_req:
                return self._begin_park(now)
            return self._motion(live)
        if self.phase is Phase.PARKING:
            if c.has_feedback:
                if state is StatusState.PARKED:
                    self._set(Phase.PARKED, now)
                return c.park(self._last_safe)
            return self._park_ramp(now, Phase.PARKED)
        if self.phase is Phase.PARKED:
            if self._engage_req:
                self._set(Phase.READY, now)
            return c.idle(self._neutral)
        if not c.has_feedback:  # FAULT
            return self._park_ramp(now, None)
        return c.park(self._last_safe)

    def _begin_soft_start(self, now: float) -> None:
        self._run_t = now
        if self.codec.has_feedback:
            # The rig moved itself to neutral and is at rest there: every motion frame from
            # now on is judged against that.
            self._last_safe = self.sent = self._neutral
            if self.gate is not None:
                self.gate.reset(self._neutral.lengths, self._neutral.pose)
        if self.following is not None:
            self.following.reset(self.sent.lengths)
        self._set(Phase.SOFT_START, now)

    def _begin_park(self, now: float) -> bytes:
        self._park_req = False
        if self.following is not None:
            self.following.stop()
        self._set(Phase.PARKING, now)
        if self.codec.has_feedback:
            return self.codec.park(self._last_safe)
        self._ramp = _Ramp(self.geometry, self._last_safe, self._rest.lengths, self.ramp_speed, now)
        return self._park_ramp(now, Phase.PARKED)

    def _park_ramp(self, now: float, then: Phase | None) -> bytes:
        """Without feedback: the next frame of the ramp to rest, then ``park`` (the stop
        string) once it has ended, moving to ``then``."""
        if self._ramp is None:
            return self.codec.park(self._last_safe)
        sp, done = self._ramp.at(now)
        if not done:
            return self._gated(sp, self.codec.motion, ramp=True)
        gate = self.gate
        if gate is not None and float(np.max(np.abs(gate.lengths - sp.lengths))) > 1e-6:
            # The gate slowed the ramp: it goes on (for at most 2 s more) until the frames
            # sent reach the end.
            self._ramp_extra += 1
            if self._ramp_extra * gate.dt < 2.0:
                return self._gated(sp, self.codec.motion, ramp=True)
            log.warning("the ramp's end %s was not reached within 2 s", sp.lengths.tolist())
        self._ramp_extra = 0
        self._ramp = None
        self._last_safe = sp
        if then is not None:
            self._set(then, now)
        return self.codec.park(sp)

    def _motion(self, sp: Setpoint) -> bytes:
        """A motion frame for the live setpoint: refused setpoints are counted and replaced
        by a frame toward rest from what was sent; every frame passes the gate."""
        if not sp.finite:
            return self._refused("nonfinite", "the live setpoint is not finite")
        return self._gated(sp, self.codec.motion)

    def _refused(self, reason: str, detail: str) -> bytes:
        self.codec_refusals[reason] += 1
        self.refusal = reason
        n = self.codec_refusals[reason]
        if n & (n - 1) == 0:  # the 1st, 2nd, 4th ... time: no flood at the tick rate
            log.warning(
                "setpoint refused by the %s codec (%s; %d so far): ramping to rest from the "
                "last frame sent",
                self.codec.name,
                detail,
                n,
            )
        return self._brake(None)

    def _gated(
        self, sp: Setpoint, encode: Callable[[Setpoint], bytes], ramp: bool = False
    ) -> bytes:
        """Encode ``sp`` with ``encode`` and pass the frame through the gate (refusals and
        gate failures become a limited frame from what was sent)."""
        try:
            data = encode(sp)
        except (ProtocolError, KinematicsError) as exc:
            if ramp:  # a ramp frame lies between two safe setpoints: a bug if refused
                log.error("ramp frame refused by the %s codec: %s", self.codec.name, exc)
            reason = exc.reason if isinstance(exc, ProtocolError) else "kinematics"
            return self._refused(reason, str(exc))
        gate = self.gate
        if gate is None:
            self._last_safe = self.sent = sp
            return data
        lengths, pose = self.codec.wire_values(data)
        why = gate.check(lengths, pose)
        if why is None:
            self._commit(lengths, pose, sp)
            return data
        self.gate_interventions[why] += 1
        self.intervention = why
        n = self.gate_interventions[why]
        if n & (n - 1) == 0:
            log.warning(
                "last gate: a %s frame broke the %s limit (%d so far): sending a limited frame",
                self.codec.name,
                why,
                n,
            )
        return self._brake(lengths)

    def _commit(self, lengths: FloatArray, pose: FloatArray | None, sp: Setpoint) -> None:
        assert self.gate is not None
        self.gate.commit(lengths, pose)
        if self.following is not None:
            self.following.commanded(lengths)
        self._last_safe = self.sent = Setpoint(sp.pose if pose is None else pose, lengths)

    def _brake(self, target: FloatArray | None) -> bytes:
        """The frame to send instead of a refused or gated one: one limited step from the
        frames sent toward ``target`` (or toward rest), or, if even that cannot be sent, the
        last frame again (counted as ``hold``)."""
        self.resync = True
        gate = self.gate
        if gate is None:
            return self.codec.hold(self._last_safe)
        lengths = gate.limited(target)
        try:
            pose = forward_kinematics(self.geometry, lengths, guess=self._fk_guess)
            self._fk_guess = pose
        except KinematicsError:
            pose = self.sent.pose
        sp = Setpoint(pose, lengths)
        try:
            data = self.codec.motion(sp)
            wl, wp = self.codec.wire_values(data)
            ok = gate.check(wl, wp) is None
        except (ProtocolError, KinematicsError):
            ok = False
        if ok:
            self._commit(wl, wp, sp)
            return data
        self.gate_interventions["hold"] += 1
        self.intervention = self.intervention or "hold"
        data = self.codec.hold(self._last_safe)
        wl, wp = self.codec.wire_values(data)
        self._commit(wl, wp, self._last_safe)
        return data
