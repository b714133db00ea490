"""One small interface for every rig protocol: setpoints in, bytes out; bytes in, statuses out.

The service talks to any rig the same way. Each tick it has a :class:`Setpoint` (the limited
pose and its actuator lengths); a :class:`RigCodec` turns it into the bytes of that rig's
protocol, and turns whatever the rig sends back into :class:`RigStatus` objects. The codecs:

- :class:`seacue.link.nativecodec.NativeCodec`: seacue's native protocol v1 (lengths, with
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
``wire_values(d)``  the lengths (and the pose, where the frame carries one) the rig reads from
                    the frame ``d`` just encoded: what the last gate checks
==================  ==========================================================================

Each encoder returns ``bytes`` (possibly empty: send nothing) and raises
:class:`~seacue.errors.ProtocolError` on a non-finite or out-of-envelope setpoint (lengths are
checked as the rig will read them, after float32 or integer quantisation:
:func:`float32_within`); the service limits before it encodes, so that error means a bug
upstream, not a rig to move. A codec may also have ``reset()`` (forget the feedback ordering),
which :meth:`seacue.link.session.RigSession.reset` calls.

The host side of the life cycle (engage, soft start, run, park) on top of any codec is
:class:`seacue.link.session.RigSession`; the codecs by protocol name are in
:mod:`seacue.link.registry`.
"""

from __future__ import annotations

import enum
import functools
import struct
from collections import Counter
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError, ProtocolError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics
from seacue.platform.setpoint import Setpoint

_F32 = struct.Struct("<f")

__all__ = [
    "PoseTracker",
    "RigCodec",
    "RigStatus",
    "Setpoint",
    "StatusState",
    "flag_names",
    "float32_within",
]


@functools.lru_cache(maxsize=1024)
def _flag_names(kind: type[enum.IntFlag], value: int) -> tuple[str, ...]:
    flags = kind(value)
    return tuple(str(f.name) for f in kind if f and f in flags)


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

    @property
    def sends_poses(self) -> bool:
        """The frames carry a pose, not actuator lengths (Moog DOF mode): where the rate
        limiter changes the lengths, the pose sent must come back from them by forward
        kinematics."""
        ...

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

    def wire_values(self, data: bytes) -> tuple[FloatArray, FloatArray | None]:
        """The lengths [m] and the pose [m, rad] (None if the frame carries none) that the rig
        reads from the frame ``data`` this codec encoded."""
