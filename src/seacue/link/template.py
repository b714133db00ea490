"""Template frames for the small controllers that SimTools and FlyPT Mover drive.

A DIY rig's controller (an Arduino or similar on a serial port or UDP) reads a frame whose
layout the user defines in a format string. Tokens:

- ``<A1>`` .. ``<A6>`` (also SimTools' ``<Axis1a>`` .. ``<Axis6a>``): actuator ``i`` as an
  N-bit unsigned integer, either binary big-endian (MSB first) over ``ceil(N / 8)`` bytes, or
  decimal ASCII digits;
- ``<k>`` with ``0 <= k <= 255``: the literal byte ``k`` (``<255>``, ``<13>``, ``<10>``);
- any other character: itself, as a literal byte (Latin-1).

Examples from public projects: ``<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!`` with 16-bit
binary axes and start / stop strings ``<255><255>S`` / ``<255><255>E`` (FlyPT Mover with an
ODrive hexapod); ``<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X`` with 12-bit decimal axes (SimTools with a
mini 6-DOF rig); ``P<A1><A2>...`` with 10-bit binary axes, MSB first.

Each actuator value ``v`` (a length [m], or a servo angle [rad] for a rotary rig) maps
linearly from ``value_range = (lo, hi)`` to ``0 .. 2^N - 1``:
``k = round((v - lo) / (hi - lo) * (2^N - 1))``; ``lo > hi`` inverts the direction. A value
outside the range is refused (the service limits first); the decoder maps back.

:class:`TemplateDecoder` parses the same format from a byte stream (a serial port or UDP
datagrams), resynchronising after garbage: when the format starts with a literal, on that
literal; otherwise on the format's final literal (the frame terminator), so a stream decoder
also drops everything up to the first terminator it sees (it may have joined the stream
mid-frame). It counts rejected
input by reason and never raises on it. Such controllers send no feedback, so
:class:`TemplateCodec` has ``has_feedback = False``: the service must rely on its own limits
(and the controller's own park and idle timeouts).

References
----------
SimTools "Interface Output" settings (axis tokens, bit depth, binary or decimal output);
FlyPT Mover output strings as used by public DIY hexapod projects.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, from_table, spec
from seacue.errors import ConfigError, ProtocolError
from seacue.link.codec import RigStatus, Setpoint
from seacue.platform.geometry import StewartGeometry

__all__ = [
    "TemplateCodec",
    "TemplateConfig",
    "TemplateDecoder",
    "TemplateEvent",
    "TemplateFormat",
]


_TOKEN = re.compile(r"<([^<>]*)>")
_AXIS = re.compile(r"^(?:A([1-6])|Axis([1-6])a)$")


@dataclass(frozen=True)
class _Literal:
    data: bytes


@dataclass(frozen=True)
class _Field:
    axis: int  # 0-based


def _parse(text: str, what: str, allow_fields: bool) -> tuple[_Literal | _Field, ...]:
    parts: list[_Literal | _Field] = []
    lit = bytearray()
    pos = 0
    for m in _TOKEN.finditer(text):
        lit += _latin1(text[pos : m.start()], what)
        name = m.group(1)
        ax = _AXIS.match(name)
        if ax and allow_fields:
            if lit:
                parts.append(_Literal(bytes(lit)))
                lit = bytearray()
            parts.append(_Field(int(ax.group(1) or ax.group(2)) - 1))
        elif name.isdigit() and int(name) <= 255:
            lit.append(int(name))
        else:
            valid = "<A1>..<A6>, <Axis1a>..<Axis6a>, <0>..<255>" if allow_fields else "<0>..<255>"
            raise ConfigError(f"{what}: unknown token <{name}>; valid tokens: {valid}")
        pos = m.end()
    lit += _latin1(text[pos:], what)
    if lit:
        parts.append(_Literal(bytes(lit)))
    return tuple(parts)


def _literal_bytes(text: str, what: str) -> bytes:
    """The bytes of a string without fields (``<0>``..``<255>`` tokens allowed)."""
    return b"".join(p.data for p in _parse(text, what, False) if isinstance(p, _Literal))


def _latin1(s: str, what: str) -> bytes:
    if "<" in s or ">" in s:
        raise ConfigError(f"{what}: unbalanced '<' or '>' in {s!r}")
    try:
        return s.encode("latin-1")
    except UnicodeEncodeError:
        raise ConfigError(f"{what}: characters outside Latin-1 in {s!r}") from None


@dataclass(frozen=True)
class TemplateConfig:
    """A template output.

    Parameters
    ----------
    format : str
        The frame (see module docstring); must contain each of ``<A1>``..``<A6>`` once.
    bits : int
        Bits per actuator value, 1..32.
    binary : bool
        Binary big-endian over ``ceil(bits / 8)`` bytes (True) or decimal ASCII (False).
    value_range : (float, float) or None
        Values mapped to 0 and to ``2^bits - 1`` [m or rad]; None means the rig's stroke.
    start, stop : str
        Sent when the link opens and when it closes (same literal syntax, no axis tokens).
    """

    format: str = field(default="<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!", metadata=spec())
    bits: int = field(default=16, metadata=spec("", 1, 32))
    binary: bool = field(default=True, metadata=spec(in_file=False))  # ``encoding`` in a file
    value_range: tuple[float, float] | None = field(default=None, metadata=spec("m or rad"))
    start: str = field(default="", metadata=spec())
    stop: str = field(default="", metadata=spec())

    def __post_init__(self) -> None:
        check_fields(self, "template")
        if self.value_range is not None and self.value_range[0] == self.value_range[1]:
            raise ConfigError(
                f"template value_range must be two different finite numbers, got {self.value_range}"
            )
        TemplateFormat(self)  # validates the format strings

    @classmethod
    def from_dict(cls, table: dict[str, Any], where: str = "template") -> TemplateConfig:
        """From a TOML table with keys ``format``, ``bits``, ``encoding`` ("binary" or
        "decimal"), ``value_range`` ([lo, hi]), ``start``, ``stop``."""
        kw: dict[str, Any] = {}
        if "encoding" in table:
            if table["encoding"] not in ("binary", "decimal"):
                raise ConfigError(
                    f"{where}.encoding: expected 'binary' or 'decimal', got {table['encoding']!r}"
                )
            kw["binary"] = table["encoding"] == "binary"
        return from_table(cls, table, where, ("encoding",), **kw)


class TemplateFormat:
    """A compiled :class:`TemplateConfig`: encodes integer frames and knows their shape.

    Raises
    ------
    ConfigError
        On an unknown token, a missing or repeated axis, or a decimal format that cannot be
        parsed back (two decimal fields with no literal between them, a literal that starts
        with a digit after a decimal field, or a decimal field at the very end).
    """

    def __init__(self, config: TemplateConfig) -> None:
        self.config = config
        self.parts = _parse(config.format, "template format", True)
        self.start = _literal_bytes(config.start, "template start")
        self.stop = _literal_bytes(config.stop, "template stop")
        axes = [p.axis for p in self.parts if isinstance(p, _Field)]
        if sorted(axes) != list(range(6)):
            raise ConfigError(
                f"template format must contain each of <A1>..<A6> exactly once, got axes "
                f"{[a + 1 for a in axes]}"
            )
        self.max_value = (1 << config.bits) - 1
        self.width = (config.bits + 7) // 8
        self.digits = len(str(self.max_value))
        if not config.binary:
            for i, p in enumerate(self.parts):
                if not isinstance(p, _Field):
                    continue
                nxt = self.parts[i + 1] if i + 1 < len(self.parts) else None
                if nxt is None:
                    raise ConfigError(
                        "template format: a decimal field cannot end the frame; add a "
                        "terminator such as X or <13><10>"
                    )
                if isinstance(nxt, _Field) or nxt.data[:1].isdigit():
                    raise ConfigError(
                        "template format: a decimal field must be followed by a literal that "
                        "does not start with a digit"
                    )
        lits = [p for p in self.parts if isinstance(p, _Literal)]
        if not lits:
            raise ConfigError("template format needs at least one literal to synchronise on")
        self.leading = self.parts[0].data if isinstance(self.parts[0], _Literal) else None
        self.trailing = self.parts[-1].data if isinstance(self.parts[-1], _Literal) else None
        if self.leading is None and self.trailing is None:
            raise ConfigError(
                "template format must start or end with a literal (to find frame boundaries)"
            )
        self.max_frame = sum(
            len(p.data)
            if isinstance(p, _Literal)
            else (self.width if config.binary else self.digits)
            for p in self.parts
        )

    def encode_counts(self, counts: ArrayLike) -> bytes:
        """The frame for six integers in ``0 .. 2^bits - 1``."""
        k = [int(v) for v in np.asarray(counts).reshape(6)]
        if any(not (0 <= v <= self.max_value) for v in k):
            raise ProtocolError(
                f"template counts must be in 0..{self.max_value}, got {k}", reason="range"
            )
        out = bytearray()
        for p in self.parts:
            if isinstance(p, _Literal):
                out += p.data
            elif self.config.binary:
                out += k[p.axis].to_bytes(self.width, "big")
            else:
                out += str(k[p.axis]).encode("ascii")
        return bytes(out)


@dataclass(frozen=True)
class TemplateEvent:
    """What the decoder found: ``kind`` is ``"frame"`` (with ``counts``), ``"start"`` or
    ``"stop"``."""

    kind: str
    counts: tuple[int, ...] = ()


_MATCH, _MORE, _MISMATCH = 0, 1, 2


class TemplateDecoder:
    """Parses a stream of template frames (and start / stop strings) back to integers.

    Attributes
    ----------
    rejected : collections.Counter
        ``sync`` (bytes skipped while looking for a frame), ``range`` (a decimal value above
        ``2^bits - 1`` or with too many digits), ``overflow`` (a buffer that grew past four
        frames without a match) and, for :meth:`feed_datagram`, ``trailing`` (a datagram
        with bytes left after its frames).
    frames : int
        Frames decoded.
    """

    def __init__(self, fmt: TemplateFormat) -> None:
        self.fmt = fmt
        self.buffer = bytearray()
        self.rejected: Counter[str] = Counter()
        self.frames = 0
        # A stream may have been joined mid-frame: with no leading literal, the first frame
        # boundary is known only after the first terminator.
        self._resync = fmt.leading is None

    def _match_frame(self, buf: bytearray) -> tuple[int, int, tuple[int, ...]]:
        fmt = self.fmt
        pos = 0
        counts = [0] * 6
        n = len(buf)
        for p in fmt.parts:
            if isinstance(p, _Literal):
                m = len(p.data)
                have = buf[pos : pos + m]
                if have != p.data[: len(have)]:
                    return _MISMATCH, 0, ()
                if len(have) < m:
                    return _MORE, 0, ()
                pos += m
            elif fmt.config.binary:
                if n < pos + fmt.width:
                    return _MORE, 0, ()
                v = int.from_bytes(buf[pos : pos + fmt.width], "big")
                if v > fmt.max_value:
                    self.rejected["range"] += 1
                    return _MISMATCH, 0, ()
                counts[p.axis] = v
                pos += fmt.width
            else:
                end = pos
                while end < n and end - pos <= fmt.digits and 48 <= buf[end] <= 57:
                    end += 1
                if end - pos > fmt.digits:
                    self.rejected["range"] += 1
                    return _MISMATCH, 0, ()
                if end == n:
                    return _MORE, 0, ()
                if end == pos:
                    return _MISMATCH, 0, ()
                v = int(buf[pos:end])
                if v > fmt.max_value:
                    self.rejected["range"] += 1
                    return _MISMATCH, 0, ()
                counts[p.axis] = v
                pos = end
        return _MATCH, pos, tuple(counts)

    @staticmethod
    def _match_literal(buf: bytearray, lit: bytes) -> int:
        if not lit:
            return _MISMATCH
        have = buf[: len(lit)]
        if have != lit[: len(have)]:
            return _MISMATCH
        return _MATCH if len(have) == len(lit) else _MORE

    def feed(self, data: bytes) -> list[TemplateEvent]:
        """Append ``data`` to the stream; return the frames and start / stop strings that are
        now complete. Incomplete input waits for more."""
        self.buffer += data
        out: list[TemplateEvent] = []
        buf = self.buffer
        fmt = self.fmt
        while buf:
            if self._resync:
                # Frame boundaries come from the terminator: skip through the next one (a
                # format without a leading literal has a trailing one).
                term = fmt.trailing or b""
                i = buf.find(term)
                if i < 0:
                    keep = len(term) - 1
                    self.rejected["sync"] += max(0, len(buf) - keep)
                    del buf[: max(0, len(buf) - keep)]
                    break
                self.rejected["sync"] += i + len(term)
                del buf[: i + len(term)]
                self._resync = False
                continue
            status, end, counts = self._match_frame(buf)
            if status == _MATCH:
                out.append(TemplateEvent("frame", counts))
                self.frames += 1
                del buf[:end]
                continue
            waiting = status == _MORE
            for kind, lit in (("start", fmt.start), ("stop", fmt.stop)):
                s = self._match_literal(buf, lit)
                if s == _MATCH:
                    out.append(TemplateEvent(kind))
                    del buf[: len(lit)]
                    break
                waiting = waiting or s == _MORE
            else:
                if waiting:
                    if len(buf) > 4 * (fmt.max_frame + len(fmt.start) + len(fmt.stop)):
                        self.rejected["overflow"] += 1
                        buf.clear()
                    break
                if fmt.leading is None:
                    self._resync = True
                else:
                    self.rejected["sync"] += 1
                    del buf[:1]
        return out

    def feed_datagram(self, data: bytes) -> list[TemplateEvent]:
        """One datagram holds whole frames: anything incomplete at its end is rejected."""
        self.buffer.clear()
        self._resync = False  # a datagram starts with a frame
        events = self.feed(data)
        if self.buffer:
            self.rejected["trailing"] += 1
            self.buffer.clear()
        return events

    @property
    def rejected_total(self) -> int:
        """Rejection events (``sync`` counts bytes)."""
        return sum(self.rejected.values())


class TemplateCodec:
    """Template output behind the :class:`~seacue.link.codec.RigCodec` interface.

    ``connect`` sends the start string, ``engage``, ``motion`` and ``hold`` a frame, ``park``
    the stop string (or a frame at the park values when there is no stop string); ``idle``
    sends nothing. There is no feedback: ``decode`` counts anything received as
    ``unexpected`` and returns nothing. :class:`~seacue.link.session.RigSession` ramps the
    rig from its park lengths to neutral on engage and back on park, and sends ``park`` only
    at the end of that ramp.

    Parameters
    ----------
    config : TemplateConfig
        The format.
    value_range : (float, float)
        Values mapped to 0 and ``2^bits - 1`` when the config gives none (the stroke) [m or
        rad].
    park_values : array_like (6,), optional
        Values sent by ``park`` without a stop string [m or rad]; six finite values inside
        the range (and the stroke, with ``geometry``). Default: the geometry's park lengths,
        or without a geometry the range's low end.
    geometry : StewartGeometry, optional
        The rig, when the values are actuator lengths: gives the default park values, and
        every frame is then also refused when a value, as the controller reads it back
        after quantisation, lies outside the stroke.

    Raises
    ------
    ConfigError
        If ``park_values`` are not six finite values inside the range (and the stroke).
    """

    name = "template"
    has_feedback = False
    sends_poses = False

    def __init__(
        self,
        config: TemplateConfig,
        value_range: tuple[float, float],
        park_values: ArrayLike | None = None,
        geometry: StewartGeometry | None = None,
    ) -> None:
        self.config = config
        self.format = TemplateFormat(config)
        lo, hi = config.value_range if config.value_range is not None else value_range
        self.lo, self.hi = float(lo), float(hi)
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo != self.hi):
            raise ConfigError(
                f"template value range must be two different finite numbers, got {(lo, hi)}"
            )
        self.stroke = None if geometry is None else geometry.stroke
        if park_values is None:
            park = np.full(6, min(self.lo, self.hi)) if geometry is None else geometry.park_lengths
        else:
            try:
                park = np.array(park_values, dtype=np.float64).reshape(6)
            except (TypeError, ValueError):
                raise ConfigError(
                    f"template park_values must be six numbers, got {park_values!r}"
                ) from None
        rlo, rhi = self._bounds
        if not (np.all(np.isfinite(park)) and np.all(park >= rlo) and np.all(park <= rhi)):
            raise ConfigError(
                f"template park_values must be six finite values in [{rlo}, {rhi}], got "
                f"{park.tolist()}"
            )
        park.setflags(write=False)
        self.park_values = park
        self.rejected: Counter[str] = Counter()
        self._wire = np.full(6, np.nan)

    @property
    def _bounds(self) -> tuple[float, float]:
        """The allowed values: the range, narrowed to the stroke where it is known."""
        lo, hi = min(self.lo, self.hi), max(self.lo, self.hi)
        if self.stroke is not None:
            lo, hi = max(lo, self.stroke[0]), min(hi, self.stroke[1])
        return lo, hi

    def counts(self, values: ArrayLike) -> list[int]:
        """Actuator values [m or rad] -> integers; refuses values outside the range (and the
        stroke, with a geometry), checked on the values the controller reads back: a value
        inside whose nearest count maps back outside takes the count next to it inside."""
        v = np.asarray(values, dtype=np.float64).reshape(6)
        lo, hi = self._bounds
        if not (np.all(np.isfinite(v)) and np.all(v >= lo) and np.all(v <= hi)):
            raise ProtocolError(
                f"template values must lie in [{lo}, {hi}], got {v.tolist()}", reason="range"
            )
        top = self.format.max_value
        frac = (v - self.lo) / (self.hi - self.lo)
        k = np.clip(np.rint(frac * top), 0, top)
        up = 1.0 if self.hi > self.lo else -1.0  # the count step that raises the value
        back = self.values(k)
        k = np.where(back > hi, k - up, np.where(back < lo, k + up, k))
        back = self.values(k)
        if np.any(k < 0) or np.any(k > top) or np.any(back < lo) or np.any(back > hi):
            raise ProtocolError(
                f"template values {v.tolist()} cannot be quantised to {self.config.bits} bits "
                f"inside [{lo}, {hi}]",
                reason="range",
            )
        self._wire = back
        return [int(c) for c in k]

    # -- what the motion gate needs (seacue.platform.gate) -----------------------------------

    @property
    def length_band(self) -> tuple[float, float]:
        """The lengths a frame can carry [m]: the value range, narrowed to the stroke."""
        return self._bounds

    @property
    def resolution(self) -> float:
        """One count [m]."""
        return abs(self.hi - self.lo) / self.format.max_value

    pose_box = None  #: template frames carry no pose
    dof_rate_max = None

    def wire_values(self, data: bytes) -> tuple[FloatArray, FloatArray | None]:
        """The lengths [m] the controller reads from ``data``, the frame just encoded by
        :meth:`motion` (after quantisation), and no pose."""
        return self._wire.copy(), None

    def values(self, counts: ArrayLike) -> FloatArray:
        """Integers -> actuator values (the inverse of :meth:`counts`, to the resolution);
        the ends of the range map exactly to its ends (no round-off past them)."""
        k = np.asarray(counts, dtype=np.float64)
        v = self.lo + k / self.format.max_value * (self.hi - self.lo)
        return np.clip(v, min(self.lo, self.hi), max(self.lo, self.hi))

    def encode_values(self, values: ArrayLike) -> bytes:
        """One frame for six actuator values."""
        return self.format.encode_counts(self.counts(values))

    def connect(self, sp: Setpoint) -> bytes:
        """The start string."""
        return self.format.start

    def idle(self, sp: Setpoint) -> bytes:
        """Nothing."""
        return b""

    def engage(self, sp: Setpoint) -> bytes:
        """A frame at neutral."""
        return self.encode_values(sp.lengths)

    def motion(self, sp: Setpoint) -> bytes:
        """A frame."""
        return self.encode_values(sp.lengths)

    def hold(self, sp: Setpoint) -> bytes:
        """A frame at the last safe setpoint."""
        return self.encode_values(sp.lengths)

    def park(self, sp: Setpoint) -> bytes:
        """The stop string, or a frame at ``park_values``."""
        return self.format.stop or self.encode_values(self.park_values)

    def decode(self, data: bytes) -> list[RigStatus]:
        """No feedback: count and drop."""
        if data:
            self.rejected["unexpected"] += 1
        return []
