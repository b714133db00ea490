"""The Moog 6DOF2000E Ethernet interface (CDS7237): frames, the pose mapping, and its codec.

Command, host -> motion-base computer (MBC), 32 bytes, one UDP datagram, big-endian::

    0   u32  motion command word (MCW), :class:`MCW`
    4   f32  roll [rad]        (or actuator 1 length [m] in LENGTH_MODE)
    8   f32  pitch [rad]       (actuator 2)
    12  f32  heave [m]         (actuator 3)
    16  f32  surge [m]         (actuator 4)
    20  f32  yaw [rad]         (actuator 5)
    24  f32  lateral [m]       (actuator 6)
    28  u32  spare (0)

Response, MBC -> host, 40 bytes::

    0   u32  latched faults, :class:`MoogFault`
    4   u32  discrete I/O, :class:`MoogIO`
    8   u32  machine state: bits 0-3 :class:`MoogState`, bits 5-6 command mode
             (0x00 LENGTH, 0x20 DOF, 0x40 MDA), bit 7 feedback type
    12  6f32 feedback in the command's order (roll, pitch, heave, surge, yaw, lateral)
    36  u32  spare

The field order (roll, pitch, heave, surge, yaw, lateral) and big-endian IEEE-754 floats are
those of CDS7237 as quoted by MCIS (``MOOG6DOF2000E.h``, which asserts the 32- and 40-byte
sizes); seacue's test vector pins them byte by byte.

Mapping seacue's pose to Moog DOF (:class:`MoogConfig`)::

    roll, pitch, yaw, surge, lateral = pose roll, pitch, yaw, x, y (+ neutral offsets)
    heave = heave_sign * z + neutral_heave

**Not confirmed.** The heave sign and zero of the 6DOF2000E are not settled by the public
sources: a public Python driver sends ``heave = -z`` for a z-up pose (so Moog heave would be
positive down, like seacue's z: ``heave_sign = +1``), MCIS's neutral heave offset is
-0.2286 m inside a heave range of [-0.4572, 0] m, and START accepts heave from 0 to
-0.4572 m. seacue's defaults follow that reading (``heave_sign = +1``,
``neutral_heave = -0.2286``); **confirm both against CDS7237 on your MBC before the first
motion**, with the rig unoccupied and at reduced amplitude. In LENGTH_MODE the same caution
applies to what a "length" is: seacue sends ``length - length_offset`` (joint to joint minus
a configured offset, default 0) in its actuator order.

References
----------
Moog, *6DOF2000E Real Time Ethernet Interface Definition*, CDS7237 (as quoted in public
host implementations); user manual CDS7238.
E. Loewenthal, MCIS, ``src/include/MOOG6DOF2000E.h`` and ``src/MCIS_MB_interface.cpp``
(BSD-3): MCW values, fault and I/O masks, machine-state encoding, host sequence, offsets.
"""

from __future__ import annotations

import enum
import math
import struct
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, from_table, get_floats, spec
from seacue.errors import ConfigError, ProtocolError
from seacue.link.codec import (
    PoseTracker,
    RigStatus,
    Setpoint,
    StatusState,
    flag_names,
    float32_within,
)
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import inverse_kinematics

__all__ = [
    "COMMAND_SIZE",
    "DOF_ORDER",
    "MCW",
    "MOOG_DEFAULT_PORT",
    "RESPONSE_SIZE",
    "CommandMode",
    "MoogCodec",
    "MoogConfig",
    "MoogFault",
    "MoogIO",
    "MoogResponse",
    "MoogState",
    "decode_frame",
    "decode_response",
    "encode_frame",
    "encode_response",
]


COMMAND_SIZE = 32
RESPONSE_SIZE = 40
#: The MBC port a public Python driver uses by default (unverified against CDS7237).
MOOG_DEFAULT_PORT = 991
#: Moog DOF order in frames, and the matching index into seacue's pose.
DOF_ORDER = ("roll", "pitch", "heave", "surge", "yaw", "lateral")
_POSE_INDEX = (3, 4, 2, 0, 5, 1)
_FRAME = struct.Struct(">I6fI")
_RESPONSE = struct.Struct(">III6fI")
#: START accepts a heave from this value up to 0 [m] (CDS7237 via MCIS).
START_HEAVE_MIN = -0.4572


class MCW(enum.IntEnum):
    """Motion command words (decimal values of CDS7237 via MCIS)."""

    DISABLE = 220
    PARK = 210
    LOW_LIM_ENABLE = 200
    LOW_LIM_DISABLE = 190
    ENGAGE = 180
    START = 175
    LENGTH_MODE = 172
    DOF_MODE = 170
    RESET = 160
    INHIBIT = 150
    MDA_MODE = 140
    NEW_POSITION = 130


class MoogState(enum.IntEnum):
    """Encoded machine states (bits 0-3 of the machine-state word)."""

    POWER_UP = 0x0
    IDLE = 0x1
    STANDBY = 0x2
    ENGAGED = 0x3
    PARKING = 0x7
    FAULT1 = 0x8
    FAULT2 = 0x9
    FAULT3 = 0xA
    DISABLED = 0xB
    INHIBITED = 0xC


class CommandMode(enum.IntEnum):
    """Command mode (bits 5-6 of the machine-state word)."""

    LENGTH = 0x00
    DOF = 0x20
    MDA = 0x40


class MoogFault(enum.IntFlag):
    """Latched-fault masks, asserted = 1."""

    NONE = 0
    TORQUE_MON = 0x0001
    ENVELOPE = 0x0002
    HOMING = 0x0004
    COMM = 0x0008
    AMPLIFIER = 0x0010
    DRIVE_BUS = 0x0020
    LIMIT_SWITCH = 0x0040
    WATCHDOG = 0x0080
    INVALID_FRAME = 0x0100
    CMD_RANGE_ERR = 0x0200
    MOTOR_THERMAL = 0x0400
    LOW_IDLE_RATE = 0x0800
    BATTERY = 0x1000
    ACT_RUNAWAY = 0x2000
    SNUBBER = 0x4000
    ESTOP = 0x8000


class MoogIO(enum.IntFlag):
    """Discrete I/O bits, asserted = 1."""

    NONE = 0
    BASE_AT_HOME = 0x01
    THERM_FAULT_SENSE = 0x02
    AMP_FAULT_SENSE = 0x04
    LIM_SWITCH_SENSE = 0x08
    LIM_SHUNT_CMD = 0x10
    DRIVE_BUS_SENSE = 0x20
    AMP_ENABLE_CMD = 0x40
    ESTOP_SENSE = 0x80


_FEEDBACK_LENGTHS = 0x80  # bit 7 of the machine-state word: set = actuator-length feedback


def _float32_values(values: Iterable[Any], what: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise ProtocolError(f"{what} must be six numbers, got {values!r}", reason="shape") from None
    if len(vals) != 6 or not all(math.isfinite(v) and abs(v) < 3.0e38 for v in vals):
        raise ProtocolError(
            f"{what} must be six finite float32 values, got {vals}", reason="nonfinite"
        )
    return vals


def encode_frame(mcw: int, values: Sequence[float]) -> bytes:
    """The 32-byte command: ``mcw`` and six values in Moog order (see module docstring)."""
    word = int(mcw)
    if word not in MCW._value2member_map_:
        raise ProtocolError(f"unknown motion command word {word}", reason="mcw")
    return _FRAME.pack(word, *_float32_values(values, "Moog command values"), 0)


def decode_frame(data: bytes) -> tuple[MCW, tuple[float, ...]]:
    """Parse a 32-byte command (the MBC side).

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``mcw`` or ``nonfinite``.
    """
    if len(data) != COMMAND_SIZE:
        raise ProtocolError(f"size: expected {COMMAND_SIZE} bytes, got {len(data)}", reason="size")
    word, *vals, _spare = _FRAME.unpack(data)
    try:
        mcw = MCW(word)
    except ValueError:
        raise ProtocolError(f"mcw: unknown motion command word {word}", reason="mcw") from None
    if not all(math.isfinite(v) for v in vals):
        raise ProtocolError(f"nonfinite: values {vals}", reason="nonfinite")
    return mcw, tuple(vals)


@dataclass(frozen=True)
class MoogResponse:
    """A decoded 40-byte MBC response."""

    faults: MoogFault
    io: MoogIO
    state: MoogState
    mode: CommandMode | None
    length_feedback: bool
    values: tuple[float, ...]

    @property
    def state_word(self) -> int:
        """The machine-state word as sent."""
        mode = 0x60 if self.mode is None else int(self.mode)
        return int(self.state) | mode | (_FEEDBACK_LENGTHS if self.length_feedback else 0)


def encode_response(resp: MoogResponse) -> bytes:
    """The 40-byte response (the MBC side)."""
    vals = _float32_values(resp.values, "Moog feedback values")
    return _RESPONSE.pack(int(resp.faults), int(resp.io), resp.state_word, *vals, 0)


def decode_response(data: bytes) -> MoogResponse:
    """Parse a 40-byte response.

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``state`` or ``nonfinite``.
    """
    if len(data) != RESPONSE_SIZE:
        raise ProtocolError(f"size: expected {RESPONSE_SIZE} bytes, got {len(data)}", reason="size")
    faults, io, word, *vals, _spare = _RESPONSE.unpack(data)
    try:
        state = MoogState(word & 0x0F)
    except ValueError:
        raise ProtocolError(f"state: unknown machine state {word & 0x0F}", reason="state") from None
    if not all(math.isfinite(v) for v in vals):
        raise ProtocolError(f"nonfinite: feedback {vals}", reason="nonfinite")
    mode_bits = word & 0x60
    mode = None if mode_bits == 0x60 else CommandMode(mode_bits)
    return MoogResponse(
        MoogFault(faults & 0xFFFF),
        MoogIO(io & 0xFF),
        state,
        mode,
        bool(word & _FEEDBACK_LENGTHS),
        tuple(vals),
    )


#: DOF envelope about neutral, Moog order [rad, rad, m, m, rad, m]: the defaults of a public
#: 6DOF2000E driver (not a Moog datasheet; surge +0.259/-0.241, lateral +-0.259, heave
#: +-0.178, roll +-0.3665, pitch +-0.3840, yaw +-0.3840).
DEFAULT_ENVELOPE = (
    (-0.3665, 0.3665),
    (-0.3840, 0.3840),
    (-0.178, 0.178),
    (-0.241, 0.259),
    (-0.3840, 0.3840),
    (-0.259, 0.259),
)


@dataclass(frozen=True)
class MoogConfig:
    """How seacue talks to a 6DOF2000E. Read the module docstring's caution first.

    Parameters
    ----------
    mode : {"dof", "length"}
        DOF_MODE (pose) or LENGTH_MODE (actuator lengths).
    heave_sign : {+1, -1}
        Moog heave = ``heave_sign * z + neutral_heave`` [-]. Unconfirmed; see above.
    neutral : sequence of 6 floats
        Moog DOF at seacue's neutral pose, Moog order [rad, rad, m, m, rad, m]; default
        ``(0, 0, -0.2286, 0, 0, 0)`` (MCIS's offsets). The engage frame (START) carries only
        the neutral heave, which must lie in [-0.4572, 0] m.
    envelope : sequence of 6 (lo, hi)
        Allowed DOF about neutral, Moog order; the codec refuses to encode a pose outside it.
    length_offset : float
        LENGTH_MODE sends ``length - length_offset`` [m].
    engage_word : {"start", "engage"}
        START (175; heave may be the neutral heave) as MCIS does, or ENGAGE (180; all DOF 0).
    max_linear_rate, max_angular_rate : float
        DOF mode: the largest surge, sway and heave rate [m/s] and roll, pitch and yaw rate
        [rad/s] the last gate lets a frame imply (defaults 0.5 m/s and 0.7 rad/s, about
        40 deg/s: the upper end of the 6DOF2000E figures that public sources quote from
        memory, unverified; take the real ones from the MBC's documentation).
    """

    mode: str = field(default="dof", metadata=spec(choices=("dof", "length")))
    heave_sign: float = field(default=1.0, metadata=spec("-", choices=(1.0, -1.0)))
    neutral: tuple[float, ...] = field(
        default=(0.0, 0.0, -0.2286, 0.0, 0.0, 0.0), metadata=spec("m or rad", -1.0, 1.0, n=6)
    )
    envelope: tuple[tuple[float, float], ...] = DEFAULT_ENVELOPE
    length_offset: float = field(default=0.0, metadata=spec("m", -10.0, 10.0))
    engage_word: str = field(
        default="start", metadata=spec(key="engage", choices=("start", "engage"))
    )
    max_linear_rate: float = field(default=0.5, metadata=spec("m/s", 1e-3, 10.0))
    max_angular_rate: float = field(default=0.7, metadata=spec("rad/s", 1e-3, 20.0))

    def __post_init__(self) -> None:
        check_fields(self, "moog")
        neutral = self.neutral
        env = tuple((float(lo), float(hi)) for lo, hi in self.envelope)
        if len(env) != 6 or not all(lo <= 0.0 <= hi for lo, hi in env):
            raise ConfigError(f"moog.envelope must be six (lo <= 0 <= hi) pairs, got {env}")
        object.__setattr__(self, "envelope", env)
        if self.engage_word == "start" and not (START_HEAVE_MIN <= neutral[2] <= 0.0):
            raise ConfigError(
                f"moog.neutral heave must be in [{START_HEAVE_MIN}, 0] m for START, "
                f"got {neutral[2]}"
            )
        if self.engage_word == "engage" and any(neutral):
            raise ConfigError("moog.neutral must be all zero for ENGAGE (use engage = 'start')")

    @classmethod
    def from_dict(cls, table: dict[str, Any], where: str = "moog") -> MoogConfig:
        """From a TOML table: ``mode``, ``heave_sign``, ``neutral`` (6 numbers),
        ``envelope_lo`` and ``envelope_hi`` (6 numbers each), ``length_offset``, ``engage``,
        ``max_linear_rate``, ``max_angular_rate`` (the fields' ranges,
        :func:`seacue.config.from_table`)."""
        env: dict[str, Any] = {}
        if "envelope_lo" in table or "envelope_hi" in table:
            lo = get_floats(table, "envelope_lo", where, 6, -2.0, 0.0)
            hi = get_floats(table, "envelope_hi", where, 6, 0.0, 2.0)
            env["envelope"] = tuple(zip(lo, hi, strict=True))
        return from_table(cls, table, where, ("envelope_lo", "envelope_hi"), **env)

    # -- mapping --------------------------------------------------------------------------------

    def pose_to_dof(self, pose: ArrayLike) -> tuple[float, ...]:
        """seacue pose (6,) -> Moog DOF values (roll, pitch, heave, surge, yaw, lateral)."""
        q = np.asarray(pose, dtype=np.float64)
        out = [float(q[i]) for i in _POSE_INDEX]
        out[2] *= self.heave_sign
        return tuple(v + n for v, n in zip(out, self.neutral, strict=True))

    def dof_to_pose(self, values: Sequence[float]) -> FloatArray:
        """Moog DOF values -> seacue pose (6,) (the inverse of :meth:`pose_to_dof`)."""
        rel = [float(v) - n for v, n in zip(values, self.neutral, strict=True)]
        rel[2] *= self.heave_sign
        pose = np.empty(6)
        pose[list(_POSE_INDEX)] = rel
        return pose

    def outside_envelope(self, dof: Sequence[float]) -> list[str]:
        """Names of the DOF outside the envelope (about neutral)."""
        return [
            name
            for name, v, n, (lo, hi) in zip(
                DOF_ORDER, dof, self.neutral, self.envelope, strict=True
            )
            if not (lo <= v - n <= hi)
        ]


_STATUS_OF = {
    MoogState.POWER_UP: StatusState.UNKNOWN,
    MoogState.IDLE: StatusState.PARKED,
    MoogState.STANDBY: StatusState.ENGAGING,
    MoogState.ENGAGED: StatusState.ENGAGED,
    MoogState.PARKING: StatusState.PARKING,
    MoogState.FAULT1: StatusState.FAULT,
    MoogState.FAULT2: StatusState.FAULT,
    MoogState.FAULT3: StatusState.FAULT,
    MoogState.DISABLED: StatusState.FAULT,
    MoogState.INHIBITED: StatusState.UNKNOWN,
}


class MoogCodec:
    """The 6DOF2000E behind the :class:`~seacue.link.codec.RigCodec` interface.

    ``connect`` sends DOF_MODE (or LENGTH_MODE) at neutral, ``idle`` NEW_POSITION at neutral,
    ``engage`` START (or ENGAGE) with the neutral heave, ``motion`` and ``hold``
    NEW_POSITION, ``park`` PARK; the order of MCIS's host state machine.

    Parameters
    ----------
    config : MoogConfig
        Mode, heave sign, neutral, envelope.
    geometry : StewartGeometry, optional
        Needed in length mode (to check lengths against the stroke, as the MBC reads them
        after float32 rounding, and to report a pose by forward kinematics); in DOF mode it
        adds measured lengths by inverse kinematics.

    Notes
    -----
    The 6DOF2000E frame has no sequence number, so a duplicated or reordered datagram cannot
    be told from a new one; over a direct link to the MBC that does not arise. Responses are
    rejected (and counted) for a wrong size, an unknown state or non-finite feedback.
    """

    name = "moog"
    has_feedback = True

    def __init__(self, config: MoogConfig | None = None, geometry: StewartGeometry | None = None):
        self.config = MoogConfig() if config is None else config
        if self.config.mode == "length" and geometry is None:
            raise ConfigError("moog length mode needs the rig geometry")
        self.geometry = geometry
        self.rejected: Counter[str] = Counter()
        self.accepted = 0
        self._pose = None if geometry is None else PoseTracker(geometry, self.rejected)

    def _values(self, sp: Setpoint) -> tuple[float, ...]:
        cfg = self.config
        if cfg.mode == "dof":
            dof = cfg.pose_to_dof(sp.pose)
            bad = cfg.outside_envelope(dof)
            if bad:
                raise ProtocolError(
                    f"pose outside the Moog envelope in {', '.join(bad)}", reason="envelope"
                )
            return dof
        assert self.geometry is not None  # checked in __init__
        # Checked as the MBC reads them: float32(length - offset) + offset in the stroke.
        return float32_within(
            sp.lengths, self.geometry.stroke, cfg.length_offset, "Moog command lengths"
        )

    def _neutral_values(self) -> tuple[float, ...]:
        if self.config.mode == "dof":
            return self.config.neutral
        assert self.geometry is not None
        return tuple(float(v) - self.config.length_offset for v in self.geometry.home_lengths)

    def connect(self, sp: Setpoint) -> bytes:
        """DOF_MODE (or LENGTH_MODE) at neutral (MCIS ESTABLISH_COMMS)."""
        word = MCW.DOF_MODE if self.config.mode == "dof" else MCW.LENGTH_MODE
        return encode_frame(word, self._neutral_values())

    def idle(self, sp: Setpoint) -> bytes:
        """NEW_POSITION at neutral (MCIS WAIT_FOR_ENGAGE)."""
        return encode_frame(MCW.NEW_POSITION, self._neutral_values())

    def engage(self, sp: Setpoint) -> bytes:
        """START with the neutral heave (all other DOF 0), or ENGAGE with all DOF 0."""
        if self.config.engage_word == "engage":
            return encode_frame(MCW.ENGAGE, (0.0,) * 6)
        return encode_frame(MCW.START, (0.0, 0.0, self.config.neutral[2], 0.0, 0.0, 0.0))

    def motion(self, sp: Setpoint) -> bytes:
        """NEW_POSITION with the setpoint (refused outside the envelope or stroke)."""
        return encode_frame(MCW.NEW_POSITION, self._values(sp))

    def hold(self, sp: Setpoint) -> bytes:
        """NEW_POSITION with the last safe setpoint."""
        return encode_frame(MCW.NEW_POSITION, self._values(sp))

    def park(self, sp: Setpoint) -> bytes:
        """PARK (the values are ignored by the MBC; neutral is sent)."""
        return encode_frame(MCW.PARK, self._neutral_values())

    # -- what the motion gate needs (seacue.platform.gate) -----------------------------------

    @property
    def length_band(self) -> tuple[float, float] | None:
        """The lengths a frame can carry [m] (length mode: the stroke; DOF mode: None, the
        envelope is a pose box)."""
        if self.config.mode == "length" and self.geometry is not None:
            return self.geometry.stroke
        return None

    @property
    def sends_poses(self) -> bool:
        """DOF mode sends poses (length mode sends actuator lengths)."""
        return self.config.mode == "dof"

    @property
    def pose_box(self) -> FloatArray | None:
        """DOF mode: the envelope as bounds of seacue's pose ``[x, y, z, roll, pitch, yaw]``
        about neutral, shape (6, 2) [m, rad]; None in length mode."""
        if self.config.mode != "dof":
            return None
        box = np.empty((6, 2))
        for j, (lo, hi) in enumerate(self.config.envelope):
            i = _POSE_INDEX[j]
            sign = self.config.heave_sign if j == 2 else 1.0
            box[i] = (lo, hi) if sign > 0 else (-hi, -lo)
        return box

    @property
    def dof_rate_max(self) -> FloatArray | None:
        """DOF mode: the largest rate of each pose component [m/s, rad/s]."""
        if self.config.mode != "dof":
            return None
        lin, ang = self.config.max_linear_rate, self.config.max_angular_rate
        return np.array([lin, lin, lin, ang, ang, ang])

    @property
    def resolution(self) -> float:
        """Float32 spacing of the values on the wire, as lengths [m] (an upper bound)."""
        return 1e-6 if self.config.mode == "dof" else 4.8e-7

    def wire_values(self, data: bytes) -> tuple[FloatArray, FloatArray | None]:
        """The lengths [m] (and, in DOF mode, the pose) the MBC reads from ``data``."""
        _mcw, values = decode_frame(data)
        if self.config.mode == "dof":
            pose = self.config.dof_to_pose(values)
            assert self.geometry is not None  # the service always passes it
            return inverse_kinematics(self.geometry, pose), pose
        return np.array(values) + self.config.length_offset, None

    def decode(self, data: bytes) -> list[RigStatus]:
        """The status in one 40-byte response (empty list if rejected)."""
        try:
            resp = decode_response(data)
        except ProtocolError as exc:
            self.rejected[exc.reason] += 1
            return []
        self.accepted += 1
        pose = lengths = None
        if resp.length_feedback:
            lengths = np.array(resp.values) + self.config.length_offset
            if self._pose is not None:
                pose = self._pose(lengths)
        else:
            pose = self.config.dof_to_pose(resp.values)
            if self.geometry is not None:
                lengths = inverse_kinematics(self.geometry, pose)
        return [
            RigStatus(
                state=_STATUS_OF[resp.state],
                state_name=resp.state.name,
                faults=flag_names(resp.faults),
                fault_bits=int(resp.faults),
                lengths=lengths,
                pose=pose,
            )
        ]
