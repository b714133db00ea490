"""The counters of a service run (:class:`RunStats`) and how counts are written in a line."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field

__all__ = ["RunStats", "format_counts"]


@dataclass
class RunStats:
    """Counters of a run (lengths [m], stroke use as a share of the band's half-widths)."""

    ticks: int = 0
    held_unsafe: Counter[str] = field(default_factory=Counter)
    limited_ticks: int = 0
    rate_limited_ticks: int = 0
    stale_events: int = 0
    pauses: int = 0
    min_length: float = math.inf
    max_length: float = -math.inf
    max_stroke_use: float = 0.0
    feedback_missing_ticks: int = 0
    link_gaps: int = 0
    washout_resets: int = 0
    errors: int = 0


def format_counts(counts: Mapping[str, int]) -> str:
    """``"a 3, b 1"`` for a reason -> count mapping (largest first)."""
    items = sorted(dict(counts).items(), key=lambda kv: -kv[1])
    return ", ".join(f"{k} {v}" for k, v in items)
