"""What a tick reads: the rig's feedback (:class:`RigFeedback`) and the newest vehicle-motion
sample of the source (:class:`SourceInput`).

Lost packets show in two counters of :class:`~seacue.service.runstats.RunStats`:
``feedback_missing_ticks`` (ticks without any feedback) and ``link_gaps`` (commands the rig's
feedback sequence skipped: commands lost on the way out, or the feedback that would have
acknowledged them lost on the way back).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from seacue.link.codec import RigCodec, RigStatus
from seacue.service.runstats import RunStats
from seacue.service.sources import MotionSource, Sample

__all__ = ["RigFeedback", "SourceInput"]


class RigFeedback:
    """The rig's feedback, tick by tick.

    Parameters
    ----------
    stats : RunStats
        Counts ``feedback_missing_ticks`` and ``link_gaps``.
    framer : object, optional
        Finds the messages in a byte stream (native feedback over a serial line:
        :class:`~seacue.link.native.NativeStreamDecoder`); None for datagrams.
    """

    def __init__(self, stats: RunStats, framer: Any = None) -> None:
        self.stats = stats
        self.framer = framer
        #: the statuses decoded this tick
        self.statuses: list[RigStatus] = []
        #: the newest status, and the tick time it arrived [s]
        self.last: RigStatus | None = None
        self.last_t = -math.inf
        self._seq: int | None = None

    def read(
        self, data: Iterable[bytes], codec: RigCodec, now: float, sent_any: bool
    ) -> list[RigStatus]:
        """Decode this tick's messages ``data`` with ``codec``; ``sent_any``: a command has
        gone out (a tick without feedback counts as missing only then)."""
        self.statuses = statuses = []
        for msg in data:
            if self.framer is None:
                statuses.extend(codec.decode(msg))
            else:  # a byte stream (serial): find the messages in it first
                for part in self.framer.feed(msg):
                    statuses.extend(codec.decode(part))
        if statuses:
            self.last = statuses[-1]
            self.last_t = now
        elif codec.has_feedback and sent_any:
            self.stats.feedback_missing_ticks += 1
        ours = getattr(codec, "sent_seq", None)  # native: gaps only between our seqs
        for st in statuses:
            if st.seq is not None and (ours is None or ours(st.seq)):
                if self._seq is not None:
                    jump = (st.seq - self._seq) & 0xFFFFFFFF
                    if 1 < jump < 0x80000000:
                        self.stats.link_gaps += jump - 1
                self._seq = st.seq
        return statuses

    def last_seen_state(self) -> str:
        """The state name of the newest status (``"NONE"`` before the first)."""
        st = self.last
        return "NONE" if st is None else st.state.name


class SourceInput:
    """The newest accepted sample of a motion source and its age."""

    def __init__(self, source: MotionSource) -> None:
        self.source = source
        #: the newest sample (None before the first) and the tick time it was read [s]
        self.sample: Sample | None = None
        self.sample_t = -math.inf

    def read(self, now: float, mono: float) -> None:
        """Read the source at tick time ``now`` [s] (``mono``: the monotonic clock [s])."""
        sample = self.source.read(mono)
        if sample is not None:
            self.sample = sample
            self.sample_t = now

    def age(self, now: float, mono: float) -> float:
        """Seconds since the newest accepted input sample (the source's own clock where it
        has one: an external simulator's samples are resampled, so a sample every tick does
        not mean new input)."""
        age = getattr(self.source, "age", None)
        if age is not None:
            return float(age(mono))
        return now - self.sample_t
