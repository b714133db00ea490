"""The counters of a service run (:class:`RunStats`, with the washout's in
:class:`WashoutRunStats`) and how counts are written in a line."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["SOLVE_BINS_S", "RunStats", "WashoutRunStats", "format_counts"]

#: Edges of the solve-time histogram [s]: 1 us to 10 s, each bin 1 % wider than the one
#: before (a percentile read from it is within 1 % of the exact one).
SOLVE_BINS_S = np.geomspace(1e-6, 10.0, int(math.log(1e7) / math.log(1.01)) + 1)


@dataclass
class WashoutRunStats:
    """A washout's own counters over a whole run (the model-predictive washout's ``stats``:
    ``solves``, ``fallbacks``, ``failures``, ``overruns``, ``violation_max``, ``solve_s``).

    A washout's ``reset`` clears its counters, and the service resets it whenever the cue
    reaches neutral; :meth:`absorb` adds them here first. Solve times are kept as a
    histogram (:data:`SOLVE_BINS_S`), so a run of any length costs the same memory.
    """

    counts: Counter[str] = field(default_factory=Counter)
    violation_max: float = 0.0
    solve_hist: np.ndarray = field(default_factory=lambda: np.zeros(SOLVE_BINS_S.size - 1))
    solve_max_s: float = 0.0
    seen: bool = False

    def absorb(self, stats: Any) -> None:
        """Add a washout's ``stats`` mapping (ignored if it is not one)."""
        if not isinstance(stats, Mapping):
            return
        self.seen = True
        self._add(stats, self.counts, self.solve_hist)
        self.violation_max = max(self.violation_max, float(stats.get("violation_max", 0.0)))
        solve = stats.get("solve_s") or ()
        if len(solve):
            self.solve_max_s = max(self.solve_max_s, float(np.max(solve)))

    @staticmethod
    def _add(stats: Mapping[str, Any], counts: Counter[str], hist: np.ndarray) -> None:
        for key in ("solves", "fallbacks", "failures", "overruns"):
            counts[key] += int(stats.get(key, 0))
        solve = stats.get("solve_s") or ()
        if len(solve):
            h, _ = np.histogram(np.clip(solve, SOLVE_BINS_S[0], SOLVE_BINS_S[-1]), SOLVE_BINS_S)
            hist += h

    def total(self, current: Any = None) -> dict[str, Any] | None:
        """The run's totals with a washout's ``current`` (not yet absorbed) ``stats`` added:
        the counts, ``violation_max`` [m or rad] and the solve time's ``solve_ms_p50``,
        ``solve_ms_p99`` and ``solve_ms_max`` [ms] (None without solves); None if the washout
        keeps no counters."""
        live = isinstance(current, Mapping)
        if not (self.seen or live):
            return None
        counts = Counter(self.counts)
        hist = self.solve_hist.copy()
        vmax, smax = self.violation_max, self.solve_max_s
        if live:
            self._add(current, counts, hist)
            vmax = max(vmax, float(current.get("violation_max", 0.0)))
            solve = current.get("solve_s") or ()
            if len(solve):
                smax = max(smax, float(np.max(solve)))
        keys = ("solves", "fallbacks", "failures", "overruns")
        out: dict[str, Any] = {k: counts[k] for k in keys}
        out["violation_max"] = vmax
        n = float(hist.sum())
        for name, q in (("solve_ms_p50", 0.5), ("solve_ms_p99", 0.99)):
            out[name] = None
            if n > 0:
                k = int(np.searchsorted(np.cumsum(hist), q * n))
                lo, hi = SOLVE_BINS_S[k], SOLVE_BINS_S[min(k + 1, SOLVE_BINS_S.size - 1)]
                out[name] = round(min(math.sqrt(lo * hi), smax) * 1e3, 4)
        out["solve_ms_max"] = round(smax * 1e3, 4) if n > 0 else None
        return out


@dataclass
class RunStats:
    """Counters of a run (lengths [m], stroke use as a share of the band's half-widths).

    ``previews``: ticks the washout was given a preview by its source; ``previews_missing``:
    ticks it asked and the source had none (or cannot predict); ``preview_errors``: the
    source's ``predict`` raised (the washout then steps without one).
    """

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
    previews: int = 0
    previews_missing: int = 0
    preview_errors: int = 0
    washout: WashoutRunStats = field(default_factory=WashoutRunStats)


def format_counts(counts: Mapping[str, int]) -> str:
    """``"a 3, b 1"`` for a reason -> count mapping (largest first)."""
    items = sorted(dict(counts).items(), key=lambda kv: -kv[1])
    return ", ".join(f"{k} {v}" for k, v in items)
