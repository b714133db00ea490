"""What a service run reports: the status line a person watches, the summary of
``seacue run --json`` and the telemetry row of each tick (:func:`status_line`,
:func:`summary`, :func:`record`).

Both read the run through :class:`RunView`, the face
:class:`~seacue.service.runner.ServiceRunner` shows them; nothing here changes the run.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from seacue.link.codec import RigCodec, Setpoint
from seacue.link.session import RigSession
from seacue.platform.geometry import StewartGeometry
from seacue.service.config import ServiceConfig
from seacue.service.cue import CueShaper
from seacue.service.inputs import RigFeedback, SourceInput
from seacue.service.runstats import RunStats, format_counts
from seacue.service.scheduler import FixedRateScheduler
from seacue.service.sources import MotionSource
from seacue.service.stopping import StopControl
from seacue.service.telemetry import NO_FEEDBACK, TelemetryWriter

__all__ = [
    "RunView",
    "all_input_rejected",
    "input_rejected",
    "record",
    "status_line",
    "summary",
    "washout_summary",
]


class RunView(Protocol):
    """The parts of a run the report reads."""

    cfg: ServiceConfig
    dt: float
    geometry: StewartGeometry
    scheduler: FixedRateScheduler
    session: RigSession
    codec: RigCodec
    stats: RunStats
    feedback: RigFeedback
    source_input: SourceInput
    cue_shaper: CueShaper
    stop: StopControl
    telemetry: TelemetryWriter | None
    sent: int
    phases: list[str]
    scheduling: dict[str, Any]
    washout: Any
    preview_asked: bool

    @property
    def source(self) -> MotionSource: ...
    @property
    def band(self) -> tuple[float, float]: ...
    @property
    def phase(self) -> str: ...
    @property
    def stroke_use(self) -> float: ...
    @property
    def tick_time(self) -> float: ...


def input_rejected(run: RunView) -> dict[str, int]:
    """Input rejections by reason: the source's, and washout states discarded."""
    source = run.source
    out = dict(getattr(source, "rejected", None) or {})
    if not out:
        out = dict(source.stats().get("rejected", {}))
    if run.stats.washout_resets:
        out["washout_state"] = run.stats.washout_resets
    return out


def all_input_rejected(source: MotionSource) -> bool:
    """True if input arrived but every sample of ``source`` was rejected."""
    accepted = getattr(source, "accepted", None)
    if accepted is None:
        accepted = source.stats().get("accepted", 1)
    rejected = getattr(source, "rejected", None) or source.stats().get("rejected") or {}
    return bool(accepted == 0 and sum(rejected.values()) > 0)


def washout_summary(run: RunView) -> dict[str, Any]:
    """The washout's part of the summary: ``algorithm``, ``name`` (with the classical preset),
    ``class`` (what ran: ``CompiledWashout`` where the classical step was compiled),
    ``preview`` (asked for, and the ticks given one, without one, and failed ``predict``
    calls) and, for a washout that keeps counters (the model-predictive one), ``solver``:
    ``solves``, ``fallbacks`` (samples output by the fallback), ``failures``, ``overruns``
    (solves over the time budget), ``violation_max`` [m or rad] and the solve time
    ``solve_ms_p50``, ``solve_ms_p99``, ``solve_ms_max`` [ms] over the whole run."""
    choice = run.cfg.washout_choice
    st = run.stats
    return {
        "algorithm": choice.algorithm,
        "name": choice.name,
        "class": type(run.washout).__name__,
        "preview": {
            "asked": run.preview_asked,
            "given": st.previews,
            "missing": st.previews_missing,
            "errors": st.preview_errors,
        },
        "solver": st.washout.total(getattr(run.washout, "stats", None)),
    }


def _fallbacks(run: RunView) -> int:
    """Samples the washout's fallback output over the run (0 for a washout without one)."""
    live = getattr(run.washout, "stats", None)
    n = run.stats.washout.counts["fallbacks"]
    if isinstance(live, dict):
        n += int(live.get("fallbacks", 0))
    return n


def status_line(run: RunView, now: float) -> str:
    """One line a person can watch: rate, jitter, input state, phase, rig state, stroke
    use, and what was rejected, refused or stopped by the gate."""
    cfg = run.cfg
    sched = run.scheduler
    window = sched.recent_jitter_s(int(cfg.rate_hz)) * 1e3
    jit = float(np.percentile(window, 99)) if window.size else 0.0
    st = run.feedback.last
    mono = sched.t0 + now
    source = run.source
    health = getattr(source, "health", None)
    state = health(mono) if health is not None else None
    age = run.source_input.age(now, mono)
    if run.source_input.sample is None and state in (None, "ok"):
        state = "no data yet"
    if state is None:
        state = "ok" if age <= cfg.source.stale_s else "silent"
    text = f"input {source.name} {state}"
    if math.isfinite(age):
        text += f", age {age:.2f} s"
    rejected = input_rejected(run)
    if rejected:
        text += f", rejected {format_counts(rejected)}"
    session = run.session
    extra = ""
    for label, counts in (
        ("refused", session.codec_refusals),
        ("gate", session.gate_interventions),
        ("held", run.stats.held_unsafe),
    ):
        if counts:
            extra += f" | {label} {format_counts(counts)}"
    if session.rig_faults:
        extra += f" | rig faults {format_counts(session.rig_faults)}"
    fallbacks = _fallbacks(run)
    if fallbacks:
        extra += f" | washout fallbacks {fallbacks}"
    return (
        f"t {now:7.1f} s | {cfg.rate_hz:g} Hz, jitter p99 {jit:.2f} ms, "
        f"misses {sched.deadline_misses} | {text} | cue {run.cue_shaper.gain:.2f} "
        f"| {run.phase}, rig {st.state_name if st else '-'} | stroke "
        f"{100 * run.stroke_use:.0f} %{extra}"
    )


def summary(run: RunView) -> dict[str, Any]:
    """What the run did, for ``seacue run --json``."""
    cfg = run.cfg
    t = run.scheduler.stats()
    stats = run.stats
    session = run.session
    st = run.feedback.last
    age = run.tick_time - run.feedback.last_t if st is not None else None
    # The last state is the final one only if the rig spoke in the last feedback timeout.
    fresh = age is not None and age <= max(cfg.link.feedback_timeout_s, 2 * run.dt)
    following = session.following
    return {
        "duration_s": round(stats.ticks * run.dt, 6),
        "rate_hz": cfg.rate_hz,
        "ticks": t.ticks,
        "deadline_misses": t.deadline_misses,
        "packets_sent": run.sent,
        "feedback_received": getattr(run.codec, "accepted", 0),
        "feedback_rejected": dict(run.codec.rejected),
        "feedback_missing_ticks": stats.feedback_missing_ticks,
        "link_gaps": stats.link_gaps,
        "rig_final_state": st.state.name if (st is not None and fresh) else "UNKNOWN",
        "rig_final_state_name": st.state_name if (st is not None and fresh) else None,
        "rig_last_seen_state": None if st is None else st.state.name,
        "rig_last_seen_age_s": None if age is None else round(age, 6),
        "rig_faults": dict(session.rig_faults),
        "session_phase": session.phase.value,
        "session_error": session.error,
        "phases": list(run.phases),
        "stop_reason": run.stop.reason,
        "error": run.stop.failure,
        "exit_code": run.stop.exit_code,
        "min_length_m": stats.min_length,
        "max_length_m": stats.max_length,
        "stroke_m": list(run.geometry.stroke),
        "band_m": list(run.band),
        "max_stroke_use": stats.max_stroke_use,
        "held_unsafe": sum(stats.held_unsafe.values()),
        "held_unsafe_by_reason": dict(stats.held_unsafe),
        "gate_interventions": dict(session.gate_interventions),
        "codec_refusals": dict(session.codec_refusals),
        "input_rejected": input_rejected(run),
        "following_error_max_m": None if following is None else following.largest_m,
        "pose_limited_ticks": stats.limited_ticks,
        "rate_limited_ticks": stats.rate_limited_ticks,
        "source_stale_events": stats.stale_events,
        "washout_resets": stats.washout_resets,
        "washout": washout_summary(run),
        "source": run.source.stats(),
        "timing": t.as_dict(),
        "scheduling": run.scheduling,
        "telemetry_overflow": 0 if run.telemetry is None else run.telemetry.overflow,
    }


def record(run: RunView, now: float, sp: Setpoint) -> None:
    """Record tick ``now`` [s] with its setpoint ``sp`` in the run's telemetry (if any)."""
    tele = run.telemetry
    if tele is None:
        return
    st = run.feedback.last
    sched = run.scheduler
    inp = run.source_input
    age = now - inp.sample_t
    age = age if age < math.inf else math.nan
    input_age = inp.age(now, sched.t0 + now)
    rejected = getattr(run.source, "rejected", None)
    n_rejected = (sum(rejected.values()) if rejected else 0) + run.stats.washout_resets
    tele.record(
        now,
        inp.sample,
        age,
        run.cue_shaper.gain,
        sp.pose,
        run.phase,
        sp.lengths,
        None if st is None else st.lengths,
        NO_FEEDBACK if st is None else st.state.name,
        sched.last_compute_s * 1e6,
        input_age if input_age < math.inf else math.nan,
        getattr(run.source, "mode", None) or run.source.name,
        run.session.intervention,
        run.session.refusal,
        n_rejected,
    )
