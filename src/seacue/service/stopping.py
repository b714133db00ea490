"""How a service run ends: the stop request, the park, internal errors and the exit code.

Stopping (SIGINT, SIGTERM, the configured duration, the end of a replay, the operator's ``q``)
fades the cue to neutral over ``park_fade_s``, then parks the rig and waits (bounded by
``park_timeout_s``) until it reports PARKED. A rig fault or lost feedback latches FAULT in the
session, which parks the rig; the service then stops unless an operator console is attached.
After a fault with a silent rig, the run ends once the rig has been silent for three feedback
timeouts after PARK went out. :class:`StopControl` keeps that state; the loop
(:meth:`~seacue.service.runner.ServiceRunner.run`) asks it each tick, with SIGINT and SIGTERM
routed to its stop request for the run (:func:`install_stop_signals`).
"""

from __future__ import annotations

import logging
import math
import signal
from collections.abc import Callable, Mapping
from typing import Any

from seacue.link.codec import Phase, StatusState
from seacue.service.config import ServiceConfig
from seacue.service.inputs import RigFeedback
from seacue.service.runstats import RunStats

__all__ = ["ExitCode", "StopControl", "install_stop_signals", "restore_signals"]

log = logging.getLogger(__name__)


class ExitCode:
    """Exit statuses of ``seacue run``."""

    OK = 0  #: stopped and parked
    CONFIG = 2  #: bad configuration or input (nothing was sent)
    FAULT = 3  #: a fault was latched (rig fault, lost feedback, an internal error); parked
    NOT_PARKED = 4  #: the rig did not report PARKED within the park timeout
    NO_INPUT = 5  #: input arrived but every sample was rejected (nothing was cued)


class StopControl:
    """The end of a run (see the module notes).

    Parameters
    ----------
    cfg : ServiceConfig
        Its ``link.url``, ``link.feedback_timeout_s``, ``engage.engage_timeout_s`` and
        ``engage.park_timeout_s`` are used.
    stats : RunStats
        Counts ``errors``.
    """

    def __init__(self, cfg: ServiceConfig, stats: RunStats) -> None:
        self.cfg = cfg
        self.stats = stats
        #: why the run stops (None while it runs)
        self.reason: str | None = None
        #: PARK was requested (or the ticks fail and PARK goes straight from the codec)
        self.park_sent = False
        #: the tick time by which the rig must report PARKED [s]
        self.park_deadline = math.inf
        #: the first internal error, ``"Type: message"``
        self.failure: str | None = None
        #: the tick time the session's fault was seen (None when not in FAULT) [s]
        self.fault_t: float | None = None
        #: ticks that failed in a row
        self.failing = 0
        self.exit_code = ExitCode.OK
        self._silent_s = 3.0 * cfg.link.feedback_timeout_s

    def request(self, reason: str) -> None:
        """Fade to neutral, park and end the run (the first reason is kept)."""
        if self.reason is None:
            log.info("stopping: %s", reason)
            self.reason = reason

    def watch(self, now: float, phase: Phase, session_error: str | None, console: bool) -> None:
        """The session's phase at the start of a tick: a rig that never answered, or a
        latched fault (which stops the run unless an operator ``console`` is attached)."""
        cfg = self.cfg
        if phase is Phase.CONNECTING and now > cfg.engage.engage_timeout_s and self.reason is None:
            log.error(
                "the rig at %s did not answer within %.1f s",
                cfg.link.url,
                cfg.engage.engage_timeout_s,
            )
            self.exit_code = ExitCode.FAULT
            self.request("no answer from the rig")
        if phase is Phase.FAULT and self.fault_t is None:
            self.fault_t = now
            self.exit_code = ExitCode.FAULT
            log.error("rig session fault: %s", session_error)
            if not console:
                self.request(f"fault: {session_error}")
        elif phase is not Phase.FAULT:
            self.fault_t = None

    def park_due(self, now: float, idle: bool) -> bool:
        """True once when PARK is to be requested: a stop is pending and the cue is ``idle``
        (faded out, or the rig not running); the park timeout starts then."""
        if self.reason is not None and not self.park_sent and idle:
            self.park_sent = True
            self.park_deadline = now + self.cfg.engage.park_timeout_s
            return True
        return False

    def on_error(self, exc: BaseException, now: float) -> None:
        """An exception in a tick: fade to neutral from the last safe setpoint, park, and
        end with :attr:`ExitCode.FAULT` (the summary says what happened)."""
        self.stats.errors += 1
        if self.failure is None:
            self.failure = f"{type(exc).__name__}: {exc}"
            log.error(
                "internal error in the tick at %.3f s (%s): fading to neutral from the last "
                "safe setpoint and parking",
                now,
                self.failure,
                exc_info=exc,
            )
            self.exit_code = ExitCode.FAULT
            self.request(f"internal error: {self.failure}")
        elif self.stats.errors in (2, 10, 100):
            log.error("internal error again (%d so far): %s", self.stats.errors, exc)

    def tick_failed(self, exc: BaseException, now: float) -> None:
        """:meth:`on_error`, counting the failures in a row; from the third, PARK goes
        straight from the codec (the park timeout starts)."""
        self.failing += 1
        self.on_error(exc, now)
        if self.failing >= 3 and not self.park_sent:
            self.park_sent = True
            self.park_deadline = now + self.cfg.engage.park_timeout_s

    def parked(self, phase: Phase, feedback: RigFeedback, now: float, has_feedback: bool) -> bool:
        """The rig is parked (or never engaged) as far as the service can tell at tick time
        ``now`` [s]."""
        if phase in (Phase.PARKED, Phase.READY, Phase.CONNECTING):
            return True  # parked, or never engaged
        st = feedback.last
        fresh = st is not None and feedback.last_t >= now - self.cfg.link.feedback_timeout_s
        if phase is Phase.FAULT or self.failure is not None:
            return (not has_feedback) or (
                fresh and st is not None and st.state is StatusState.PARKED
            )
        return False

    def should_end(
        self, now: float, parked: Callable[[], bool], feedback: RigFeedback, has_feedback: bool
    ) -> bool:
        """True when the loop ends after this tick: ``parked()`` after PARK went out, the park
        timeout passed (exit :attr:`ExitCode.NOT_PARKED`), or a silent rig after a fault."""
        if self.fault_t is not None and has_feedback and self.reason:
            quiet = now - max(feedback.last_t, self.fault_t)
            if not parked() and quiet > self._silent_s:
                log.error(
                    "the rig has been silent for %.2f s since the fault; PARK was sent. "
                    "Its last state was %s, %.2f s ago: check the rig itself",
                    quiet,
                    feedback.last_seen_state(),
                    now - feedback.last_t,
                )
                return True
        if self.park_sent or self.failing >= 3:
            if parked():
                return True
            if now > self.park_deadline:
                log.error(
                    "the rig did not report PARKED within %.1f s", self.cfg.engage.park_timeout_s
                )
                if self.exit_code == ExitCode.OK:
                    self.exit_code = ExitCode.NOT_PARKED
                return True
        return False


def install_stop_signals(handler: Callable[[int, Any], None]) -> dict[int, Any]:
    """Route SIGINT and SIGTERM to ``handler``; returns the handlers they had, for
    :func:`restore_signals` (none off the main thread, where the caller handles stopping)."""
    saved: dict[int, Any] = {}
    try:
        for s in (signal.SIGINT, signal.SIGTERM):
            saved[s] = signal.signal(s, handler)
    except ValueError:  # not the main thread: the caller handles stopping
        return {}
    return saved


def restore_signals(saved: Mapping[int, Any]) -> None:
    """Put back the handlers :func:`install_stop_signals` replaced."""
    for s, h in saved.items():
        signal.signal(s, h)
