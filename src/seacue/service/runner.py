"""The real-time service loop: ``seacue run``.

Each tick, on a fixed-rate monotonic schedule
(:class:`~seacue.service.scheduler.FixedRateScheduler`):

1. read the rig's feedback (decoded by the protocol's codec) and the newest vehicle-motion
   sample from the source;
2. move the **cue gain** ``g`` (0 = neutral, 1 = full cue) toward its target along a raised
   cosine (soft start, pause, stale source, park fade: :mod:`seacue.service.cue`);
3. run the washout on the sample (held while fading) and scale its pose by ``g``; when a fade
   reaches neutral the washout is reset, so a resumed cue starts from rest. The washout is the
   one ``[washout] algorithm`` selects (:func:`~seacue.cueing.choice.make_washout`: classical,
   optimal or model-predictive); a model-predictive one with ``[washout.mpc] preview = true``
   is given, each tick it steps, the source's prediction over its horizon
   (``source.predict(horizon_s, dt)`` at the tick period; None where the source cannot
   predict, and the washout holds its reference), counted in the run's summary;
4. apply the limits: the codec's pose envelope (Moog DOF mode), the workspace limiter (an
   unreachable pose is scaled back toward neutral; the band is the stroke less the margin,
   narrowed to the codec's value range), inverse kinematics, the actuator rate limiter
   (velocity and acceleration), and a check that holds the last safe setpoint if anything is
   non-finite or outside the band (counted);
5. hand the setpoint to the :class:`~seacue.link.session.RigSession`, which runs the rig's
   life cycle (connect, engage, run, park), its fault latch and watchdogs (feedback, foreign
   seq, following error, repeated rig faults) and the last gate
   (:class:`~seacue.platform.gate.MotionGate`: every frame as the rig reads it against the
   frame sent before it); when the codec refuses a setpoint or the gate changes a frame, the
   limiter chain restarts from what was sent; send what it returns (from an I/O thread by
   default, :class:`~seacue.service.iothread.ThreadedSender`, so that the tick does not wait
   in the kernel's ``sendto``);
6. record telemetry (written on its own thread) and, every ``status_interval_s``, report a
   status line.

An exception anywhere in a tick fades to neutral from the last safe setpoint and parks
(:meth:`ServiceRunner.run`); docs/safety.md is the whole safety model.

Steps 3 and 4 run compiled where a C compiler is available: the classical washout's step
(:mod:`seacue.cueing.compiled`) and, inside the limit chain
(:class:`~seacue.platform.chain.LimitChain`), inverse kinematics with the rate limiter
(:mod:`seacue.platform.compiled`), generated from the formulas the Python blocks run (tests
compare them); the pose limiter, resets and anything non-finite take the Python path.

Each piece has its own module: the cue gain (:mod:`seacue.service.cue`), the feedback and the
source's sample (:mod:`seacue.service.inputs`), stopping and parking
(:mod:`seacue.service.stopping`), counters, status line and summary
(:mod:`seacue.service.runstats`, :mod:`seacue.service.report`), the codec of the configured
protocol (:mod:`seacue.service.codecs`) and the timing (:mod:`seacue.service.scheduler`).
The runner holds them together and owns its transport: ``with ServiceRunner(cfg) as runner:
runner.run()`` closes the link on the way out.
"""

from __future__ import annotations

import logging
import signal
from collections.abc import Callable
from types import TracebackType
from typing import Any, Self

import seacue.service.report as report
from seacue.arrays import FloatArray
from seacue.cueing.choice import make_washout
from seacue.errors import ConfigError
from seacue.link.codec import Setpoint
from seacue.link.registry import open_feedback_framer
from seacue.link.session import Phase, RigSession
from seacue.link.transport import RigTransport, open_transport
from seacue.motion import VehicleMotion
from seacue.platform.chain import LimitChain
from seacue.platform.gate import FollowingMonitor
from seacue.platform.geometry import StewartGeometry
from seacue.service.codecs import make_codec
from seacue.service.config import ServiceConfig
from seacue.service.cue import CueShaper, Washout
from seacue.service.inputs import RigFeedback, SourceInput
from seacue.service.iothread import ThreadedSender
from seacue.service.runstats import RunStats, format_counts
from seacue.service.scheduler import FixedRateScheduler, apply_realtime
from seacue.service.sources import MotionSource, make_source
from seacue.service.stopping import (
    ExitCode,
    StopControl,
    install_stop_signals,
    restore_signals,
)
from seacue.service.telemetry import open_telemetry

__all__ = ["ExitCode", "ServiceRunner", "make_codec"]

log = logging.getLogger(__name__)

#: The expected lag of a rig and its feedback [s] for the following-error check: a servo time
#: constant of a few tens of ms plus one feedback period (the mock rig: 0.02 s + 0.02 s).
RIG_LAG_S = 0.05


class ServiceRunner:
    """Runs the service for one configuration.

    A context manager: the transport (the configured link, or the one given, once the runner
    is built) is the runner's and is closed when the ``with`` block ends, however it ends
    (:meth:`close`); a construction that fails closes what it had opened.

    Parameters
    ----------
    cfg : ServiceConfig
        The validated configuration.
    source : MotionSource, optional
        Overrides the configured source (tests, demo).
    transport : RigTransport, optional
        Overrides the configured link (closed by :meth:`close`).
    status : callable, optional
        Receives the status line every ``status_interval_s``.
    keys : callable, optional
        Polled for operator keys (``p`` pause/resume, ``e`` engage, ``r`` reset a fault,
        ``q`` stop); returns a character or None.
    cue : callable, optional
        ``cue(t) -> pose (6,)`` [m, rad] replaces the source and the washout (``seacue rig
        jog``): the pose at ``t`` seconds after the soft start began, through the same cue
        gain, limits, gate and rig session.
    """

    def __init__(
        self,
        cfg: ServiceConfig,
        source: MotionSource | None = None,
        transport: RigTransport | None = None,
        status: Callable[[str], None] | None = None,
        keys: Callable[[], str | None] | None = None,
        cue: Callable[[float], FloatArray] | None = None,
    ) -> None:
        self.cfg = cfg
        self.dt = cfg.dt
        g = cfg.geometry
        self.geometry: StewartGeometry = g
        #: the washout ``[washout]`` selects (the classical one compiled where possible)
        self.washout: Washout = make_washout(cfg.washout_choice, self.dt, g, compiled=True)
        self.codec = make_codec(cfg)
        # The band every length is kept in: the stroke less the margin, narrowed to what the
        # codec can carry (a template value range); a Moog DOF envelope is a pose box.
        margin = cfg.limits.stroke_margin_m
        wire_lo, wire_hi = g.stroke
        carried = getattr(self.codec, "length_band", None)
        if carried is not None:
            wire_lo, wire_hi = max(wire_lo, carried[0]), min(wire_hi, carried[1])
        lo, hi = wire_lo + margin, wire_hi - margin
        home = g.home_lengths
        if not (lo < float(home.min()) and float(home.max()) < hi):
            raise ConfigError(
                f"the {cfg.link.protocol} codec carries lengths in [{lo:.4f}, {hi:.4f}] m "
                f"(after limits.stroke_margin_m): the neutral lengths {home.round(4).tolist()} "
                "do not fit (check the template value_range and the [rig] stroke)"
            )
        # The limits and the last gate; the gate checks the values as the rig reads them
        # against the stroke and what the codec carries (the margin is the limiter's;
        # quantisation may use part of it).
        self.chain = LimitChain(
            g,
            self.dt,
            (lo, hi),
            gate_band=(wire_lo, wire_hi),
            pose_box=getattr(self.codec, "pose_box", None),
            pose_limiter=cfg.limits.pose_limiter,
            rate_limiter=cfg.limits.rate_limiter,
            pose_output=self.codec.sends_poses,
            resolution=float(getattr(self.codec, "resolution", 0.0)),
            dof_rate_max=getattr(self.codec, "dof_rate_max", None),
        )
        self.gate = self.chain.gate
        self._box: FloatArray | None = self.chain.pose_box
        following = None
        if self.codec.has_feedback:
            following = FollowingMonitor(
                cfg.link.following_error_m, cfg.link.following_error_s, RIG_LAG_S, self.dt
            )
        self.session = RigSession(
            self.codec,
            g,
            soft_start_s=0.0,  # the service blends the cue in itself, through its limits
            engage_timeout_s=cfg.engage.engage_timeout_s,
            engage_time_s=2.0,
            feedback_timeout_s=cfg.link.feedback_timeout_s,
            gate=self.gate,
            following=following,
        )
        self.stats = RunStats()
        # Opened (header written, the format's dependency imported) before the source and the
        # link, and so before anything is sent; raises ConfigError naming telemetry.file /
        # telemetry.format.
        self.telemetry = open_telemetry(cfg)
        self._closed = False
        try:
            if cue is not None and source is None:
                raise ConfigError("a cue function needs its source (seacue.service.jog.JogSource)")
            self.source_input = SourceInput(
                source if source is not None else make_source(cfg.source, cfg.dt)
            )
            self._source_open = True
            if transport is None:
                link = open_transport(cfg.link.url)
                transport = ThreadedSender(link) if cfg.send_thread else link
            self.transport: RigTransport = transport
        except BaseException:
            self.close()  # what was opened so far (the telemetry file)
            raise
        # Native feedback over a serial line arrives as a byte stream, not datagrams.
        framer: Any = None
        if cfg.link.url.startswith(("serial:", "loop:")):
            framer = open_feedback_framer(cfg.link.protocol, getattr(self.codec, "key", None))
        self.feedback = RigFeedback(self.stats, framer)
        self.cue_shaper = CueShaper(cfg, self.stats, cue)
        self._predict: Callable[..., VehicleMotion | None] | None = None
        #: whether the washout asks for a preview (``uses_preview`` and ``params.preview``)
        self.preview_asked = bool(
            getattr(self.washout, "uses_preview", False)
            and getattr(getattr(self.washout, "params", None), "preview", False)
        )
        if self.preview_asked:
            self._predict = getattr(self.source, "predict", None)
            if self._predict is None:
                log.warning(
                    "washout.mpc.preview: the %s source cannot predict: the washout holds its "
                    "reference over the horizon",
                    self.source.name,
                )
        self._preview_horizon_s = float(getattr(self.washout, "horizon_s", 0.0))
        log.info(
            "washout: %s (%s%s)",
            cfg.washout_choice.name,
            type(self.washout).__name__,
            ", preview" if self.preview_asked else "",
        )
        self.stop = StopControl(cfg, self.stats)
        self.status_cb = status
        self.keys = keys
        self.scheduler = FixedRateScheduler(cfg.rate_hz)
        #: what :func:`~seacue.service.scheduler.apply_realtime` applied (set by :meth:`run`)
        self.scheduling: dict[str, Any] = {}
        self._lo, self._hi = lo, hi
        self._neutral = Setpoint.neutral(g)
        self._last_safe = self._neutral
        self._now = 0.0
        self.sent = 0
        self._use = 0.0
        #: the service's phases in order, each once per change
        self.phases: list[str] = []

    # -- ownership ----------------------------------------------------------------------------

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Close the telemetry file, the source and the transport (idempotent). :meth:`run`
        closes the first two itself; the transport stays open until here, so that a caller
        can still read from it after the run."""
        if self._closed:
            return
        self._closed = True
        try:
            self.close_telemetry()
            if getattr(self, "_source_open", False):
                self._source_open = False
                self.source_input.source.close()
        finally:
            transport = getattr(self, "transport", None)  # (None if __init__ failed first)
            if transport is not None:
                transport.close()

    # -- views --------------------------------------------------------------------------------

    @property
    def source(self) -> MotionSource:
        """The motion source."""
        return self.source_input.source

    @property
    def cue_gain(self) -> float:
        """The cue gain now [0-1] (0 = neutral, 1 = full cue)."""
        return self.cue_shaper.gain

    @property
    def stroke_use(self) -> float:
        """The newest tick's stroke use (the share of the band's half-width) [0-1]."""
        return self._use

    @property
    def tick_time(self) -> float:
        """The newest tick's time [s since start]."""
        return self._now

    @property
    def exit_code(self) -> int:
        """The run's exit status (:class:`ExitCode`)."""
        return self.stop.exit_code

    # -- operator -----------------------------------------------------------------------------

    def request_stop(self, reason: str) -> None:
        """Fade to neutral, park and end the run."""
        self.stop.request(reason)

    def _on_signal(self, signum: int, _frame: object) -> None:
        self.request_stop(signal.Signals(signum).name)

    def poll_operator(self, now: float) -> None:
        """Act on an operator key, if one was pressed (called every tenth tick)."""
        if self.keys is None:
            return
        key = self.keys()
        cue = self.cue_shaper
        if key == "p":
            cue.paused = not cue.paused
            self.stats.pauses += cue.paused
            log.info("operator: %s", "pause" if cue.paused else "resume")
        elif key == "q":
            self.request_stop("operator")
        elif key == "r" and self.session.phase is Phase.FAULT:
            log.info("operator: reset the fault latch")
            self.session.reset(now)
        elif key == "e" and self.session.phase in (Phase.READY, Phase.PARKED):
            cue.fresh_engage = True
            self.session.request_engage()

    # -- one tick -----------------------------------------------------------------------------

    def _read_inputs(self, now: float, mono: float) -> None:
        self.feedback.read(self.transport.receive(), self.codec, now, self.sent > 0)
        self.source_input.read(now, mono)

    def _preview(self) -> VehicleMotion | None:
        """The source's prediction over the washout's horizon at the tick period (None when
        it has none; a failing ``predict`` is logged and counted, and the tick goes on
        without a preview)."""
        stats = self.stats
        motion = None
        if self._predict is not None:
            try:
                motion = self._predict(self._preview_horizon_s, self.dt)
            except Exception as exc:  # a preview is optional: never a reason to stop
                stats.preview_errors += 1
                if stats.preview_errors in (1, 10, 100, 1000):
                    log.warning(
                        "source %s: predict failed (%s; %d so far): stepping without a preview",
                        self.source.name,
                        exc,
                        stats.preview_errors,
                    )
        if motion is None:
            stats.previews_missing += 1
        else:
            stats.previews += 1
        return motion

    def _cue(self, now: float, mono: float) -> FloatArray:
        """The cue pose (washout times the cue gain) before limits."""
        inp = self.source_input
        stop = self.stop
        wants = self.preview_asked and getattr(self.washout, "uses_preview", False)
        return self.cue_shaper.step(
            self.washout,
            now,
            inp.sample,
            inp.age(now, mono),
            inp.source.finished,
            self.session.phase is Phase.RUNNING,
            stop.reason is not None,
            stop.failure is not None,
            self._preview if wants else None,
        )

    def _limit(self, pose: FloatArray) -> Setpoint:
        """The limit chain (pose box, pose limiter, IK, rate limiter, the hold check), its
        facts counted. The setpoint's pose is the limited pose before the actuator rate
        limiter; where the rate limiter changes the lengths, the pose is recomputed from them
        by forward kinematics only for codecs that send poses (Moog DOF mode): for the others
        the lengths are what goes on the wire and the pose is for telemetry."""
        r = self.chain.step(pose, running=self.session.phase is Phase.RUNNING)
        self.stats.limited_ticks += r.pose_limited
        self.stats.rate_limited_ticks += r.rate_limited
        self._use = r.stroke_use
        if r.held:
            return self._hold(r.held)
        self._last_safe = r.setpoint
        return r.setpoint

    def _hold(self, reason: str) -> Setpoint:
        self.stats.held_unsafe[reason] += 1
        if self.stats.held_unsafe[reason] in (1, 10, 100, 1000):
            log.warning(
                "unsafe setpoint (%s, %d so far): holding the last safe one",
                reason,
                self.stats.held_unsafe[reason],
            )
        return self._last_safe

    def _send(self, data: bytes) -> None:
        if data:
            self.transport.send(data)
            self.sent += 1

    def _resync(self) -> Setpoint:
        """The session sent something other than the live setpoint (a codec refusal, the
        gate): the limiter chain restarts from what was actually sent."""
        self.chain.resync(self.session.sent)
        self._last_safe = self.session.sent
        return self.session.sent

    @property
    def band(self) -> tuple[float, float]:
        """The lengths the limits keep every actuator in [m] (the stroke less the margin,
        narrowed to what the codec carries)."""
        return (self._lo, self._hi)

    @property
    def pose_box(self) -> FloatArray | None:
        """The codec's pose envelope the limits keep to (Moog DOF mode), (6, 2) [m, rad]."""
        return None if self._box is None else self._box.copy()

    @property
    def phase(self) -> str:
        """The service's phase: the rig session's, with ``soft_start`` (the cue blending in
        after the rig engaged) and ``park_fade`` (the cue fading out before PARK) told
        apart from ``running``."""
        ph = self.session.phase
        if ph is Phase.RUNNING:
            if self.stop.reason is not None and not self.stop.park_sent:
                return Phase.PARK_FADE.value
            if self.cue_shaper.fresh_engage:
                return Phase.SOFT_START.value
        return ph.value

    def tick(self, now: float, mono: float) -> Setpoint:
        """One tick at ``now`` [s since start] (``mono``: the monotonic clock [s])."""
        self._now = now
        self._read_inputs(now, mono)
        pose = self._cue(now, mono)
        sp = self._limit(pose)
        self._send(self.session.tick(now, sp, self.feedback.statuses))
        if self.session.resync:
            sp = self._resync()
        phase = self.phase
        if not self.phases or self.phases[-1] != phase:
            self.phases.append(phase)
        self.stats.ticks += 1
        l_min, l_max = float(sp.lengths.min()), float(sp.lengths.max())
        self.stats.min_length = min(self.stats.min_length, l_min)
        self.stats.max_length = max(self.stats.max_length, l_max)
        use = self.chain.stroke_use(sp.lengths) if self.session.resync else self._use
        self.stats.max_stroke_use = max(self.stats.max_stroke_use, use)
        self._use = use
        return sp

    def _failsafe_park(self) -> bool:
        """Ticks keep failing: send PARK straight from the codec. False if even that fails."""
        try:
            self._send(self.codec.park(self._last_safe))
            self._read_inputs(self._now, self._now)
        except Exception as exc:  # the last resort: report, the rig's own watchdog parks it
            log.error("cannot even send PARK (%s): the rig's own watchdog must park it", exc)
            return False
        return True

    # -- the run ------------------------------------------------------------------------------

    def _parked(self) -> bool:
        return self.stop.parked(
            self.session.phase, self.feedback, self._now, self.codec.has_feedback
        )

    def run(self) -> dict[str, Any]:
        """Run until stopped and parked; returns the summary (see :meth:`summary`).

        Nothing ends the loop without a park: an exception in a tick is logged, the cue
        fades to neutral from the last safe setpoint through the limits, and PARK follows
        (:meth:`StopControl.on_error <seacue.service.stopping.StopControl.on_error>`); if
        ticks keep failing, PARK is sent straight from the codec. After a fault with a silent
        rig, the run ends once the rig has been silent for three feedback timeouts after PARK
        went out (``rig_final_state`` is then ``UNKNOWN``).
        """
        cfg = self.cfg
        stop = self.stop
        self.scheduling = apply_realtime(cfg.cpu, cfg.realtime_priority)
        sched = self.scheduler
        saved = install_stop_signals(self._on_signal)
        if cfg.engage.auto_engage:
            self.session.request_engage()
        t0 = sched.start()
        self.source.start(t0)
        next_status = cfg.status_interval_s
        try:
            while True:
                now = sched.wait()
                mono = t0 + now
                if self.stats.ticks % 10 == 0:
                    self.poll_operator(now)
                if cfg.duration_s > 0 and now >= cfg.duration_s:
                    self.request_stop("duration")
                if self.source.finished:
                    self.request_stop("end of replay")
                phase = self.session.phase
                stop.watch(now, phase, self.session.error, console=self.keys is not None)
                if stop.park_due(now, phase is not Phase.RUNNING or self.cue_gain <= 0.0):
                    self.session.request_park()
                try:
                    if stop.failing >= 3:
                        if not self._failsafe_park():
                            break
                        sp = self._last_safe
                    else:
                        sp = self.tick(now, mono)
                        stop.failing = 0
                except Exception as exc:  # nothing may end the loop without a park
                    stop.tick_failed(exc, now)
                    sp = self._last_safe
                self._record(now, sp)
                sched.done()
                if self.status_cb is not None and cfg.status_interval_s > 0 and now >= next_status:
                    self.status_cb(self.status_line(now))
                    next_status = now + cfg.status_interval_s
                if stop.should_end(now, self._parked, self.feedback, self.codec.has_feedback):
                    break
        finally:
            try:
                self.close_telemetry()  # before the signal handlers go: a Ctrl-C cannot cut it
            finally:
                restore_signals(saved)
                self._source_open = False
                self.source.close()
        if stop.exit_code == ExitCode.OK and report.all_input_rejected(self.source):
            rejected = report.input_rejected(self)
            log.error(
                "no input sample was accepted (%d rejected: %s): nothing was cued",
                sum(rejected.values()),
                format_counts(rejected),
            )
            stop.exit_code = ExitCode.NO_INPUT
        return self.summary()

    def _record(self, now: float, sp: Setpoint) -> None:
        report.record(self, now, sp)

    def status_line(self, now: float) -> str:
        """One line a person can watch (:func:`seacue.service.report.status_line`)."""
        return report.status_line(self, now)

    def summary(self) -> dict[str, Any]:
        """What the run did, for ``--json`` (:func:`seacue.service.report.summary`)."""
        return report.summary(self)

    def close_telemetry(self) -> None:
        """Write the buffered telemetry rows and close the file (idempotent)."""
        if self.telemetry is not None:
            self.telemetry.close()

    def write_telemetry(self) -> str | None:
        """Close the telemetry file (rows stream to it during the run); returns its path, or
        None without telemetry."""
        if self.telemetry is None:
            return None
        self.close_telemetry()
        return str(self.telemetry.path)
