"""The real-time service loop: ``seacue run``.

Each tick, on a fixed-rate monotonic schedule
(:class:`~seacue.service.scheduler.FixedRateScheduler`):

1. read the rig's feedback (decoded by the protocol's codec) and the newest vehicle-motion
   sample from the source;
2. move the **cue gain** ``g`` (0 = neutral, 1 = full cue) toward its target along a raised
   cosine: up over ``engage.soft_start_s`` after the rig engaged (the soft start) and over
   ``source.fade_s`` after a pause or a stale source, down over ``source.fade_s`` when the
   source goes stale or the operator pauses, and over ``engage.park_fade_s`` when stopping;
3. run the washout on the sample (held while fading) and scale its pose by ``g``; when a fade
   reaches neutral the washout is reset, so a resumed cue starts from rest;
4. apply the limits: the codec's pose envelope (Moog DOF mode), the workspace limiter (an
   unreachable pose is scaled back toward neutral; the band is the stroke less the margin,
   narrowed to the codec's value range), inverse kinematics, the actuator rate limiter
   (velocity and acceleration), and a check that holds the last safe setpoint if anything is
   non-finite or outside the band (counted);
5. hand the setpoint to the :class:`~seacue.link.codec.RigSession`, which runs the rig's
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

Steps 3 and 4 run compiled where a C compiler is available: the washout step
(:mod:`seacue.cueing.compiled`) and, inside the limit chain
(:class:`~seacue.platform.chain.LimitChain`), inverse kinematics with the rate limiter
(:mod:`seacue.platform.compiled`), generated from the formulas the Python blocks run (tests
compare them); the pose limiter, resets and anything non-finite take the Python path.

Lost packets show in two counters: ``feedback_missing_ticks`` (ticks without any feedback)
and ``link_gaps`` (commands the rig's feedback sequence skipped: commands lost on the way out,
or the feedback that would have acknowledged them lost on the way back).

Stopping (SIGINT, SIGTERM, the configured duration, the end of a replay, the operator's ``q``)
fades the cue to neutral over ``park_fade_s``, then parks the rig and waits (bounded by
``park_timeout_s``) until it reports PARKED. A rig fault or lost feedback latches FAULT in the
session, which parks the rig; the service then stops unless an operator console is attached,
where ``r`` resets the latch and ``e`` engages again.
"""

from __future__ import annotations

import logging
import math
import os
import signal
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.compiled import CompiledWashout, compiled_washout
from seacue.errors import ConfigError
from seacue.link.codec import Phase, RigCodec, RigSession, RigStatus, Setpoint, StatusState
from seacue.link.transport import RigTransport, open_transport
from seacue.platform.chain import LimitChain
from seacue.platform.gate import FollowingMonitor
from seacue.platform.geometry import StewartGeometry
from seacue.service.config import ServiceConfig
from seacue.service.iothread import ThreadedSender
from seacue.service.scheduler import FixedRateScheduler
from seacue.service.sources import MotionSource, make_source
from seacue.service.telemetry import NO_FEEDBACK, open_telemetry

__all__ = ["ExitCode", "ServiceRunner", "make_codec"]

log = logging.getLogger(__name__)


class ExitCode:
    """Exit statuses of ``seacue run``."""

    OK = 0  #: stopped and parked
    CONFIG = 2  #: bad configuration or input (nothing was sent)
    FAULT = 3  #: a fault was latched (rig fault, lost feedback, an internal error); parked
    NOT_PARKED = 4  #: the rig did not report PARKED within the park timeout
    NO_INPUT = 5  #: input arrived but every sample was rejected (nothing was cued)


def make_codec(cfg: ServiceConfig) -> RigCodec:
    """The codec of ``cfg.link.protocol``."""
    g = cfg.geometry
    if cfg.link.protocol == "native":
        from seacue.link.native import NativeCodec

        # No geometry: forward kinematics of every feedback would cost ~50 us per tick; the
        # stroke still guards every command on the wire.
        return NativeCodec(None, stroke=g.stroke, **_native_key(cfg))
    if cfg.link.protocol == "moog":
        from seacue.link.moog import MoogCodec

        return MoogCodec(cfg.moog, g)
    if cfg.link.protocol == "template":
        from seacue.link.template import TemplateCodec

        return TemplateCodec(cfg.template, g.stroke, geometry=g)
    raise ConfigError(f"link.protocol: unknown protocol {cfg.link.protocol!r}")


def _native_key(cfg: ServiceConfig) -> dict[str, Any]:
    """``key=`` for the native codec when ``link.key_file`` is set (protocol v2)."""
    if not cfg.link.key_file:
        return {}
    from seacue.wire import load_key

    return {"key": load_key(cfg.link.key_file, "link.key_file")}


#: The expected lag of a rig and its feedback [s] for the following-error check: a servo time
#: constant of a few tens of ms plus one feedback period (the mock rig: 0.02 s + 0.02 s).
RIG_LAG_S = 0.05

#: A washout pose beyond these is not a cue but a broken filter state [m, rad]: it is
#: discarded and the washout reset through the stale-source fade.
WASHOUT_POSE_MAX = (2.0, 2.0, 2.0, 1.0, 1.0, 1.0)


def _counts(counts: Any) -> str:
    """``"a 3, b 1"`` for a reason -> count mapping (largest first)."""
    items = sorted(dict(counts).items(), key=lambda kv: -kv[1])
    return ", ".join(f"{k} {v}" for k, v in items)


def _plausible_pose(pose: FloatArray) -> bool:
    """True if ``pose`` is finite and within :data:`WASHOUT_POSE_MAX`."""
    if pose.shape != (6,):
        return False
    for v, m in zip(pose.tolist(), WASHOUT_POSE_MAX, strict=True):
        if not -m <= v <= m:  # NaN fails too
            return False
    return True


@dataclass
class _Fade:
    """A raised-cosine gain between 0 and 1 driven by a linear ramp variable."""

    ramp: float = 0.0

    @property
    def gain(self) -> float:
        return 0.5 - 0.5 * math.cos(math.pi * self.ramp)

    def toward(self, target: float, dt: float, duration: float) -> None:
        step = 1.0 if duration <= 0.0 else dt / duration
        if target > self.ramp:
            self.ramp = min(target, self.ramp + step)
        elif target < self.ramp:
            self.ramp = max(target, self.ramp - step)


@dataclass
class RunStats:
    """Counters of a run."""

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


class ServiceRunner:
    """Runs the service for one configuration.

    Parameters
    ----------
    cfg : ServiceConfig
        The validated configuration.
    source : MotionSource, optional
        Overrides the configured source (tests, demo).
    transport : RigTransport, optional
        Overrides the configured link.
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
        washout = ClassicalWashout(cfg.washout, self.dt)
        self.washout: ClassicalWashout | CompiledWashout = compiled_washout(washout) or washout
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
            pose_output=cfg.link.protocol == "moog" and cfg.moog.mode == "dof",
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
        # Opened (header written, the format's dependency imported) before the source and the
        # link, and so before anything is sent; raises ConfigError naming telemetry.file /
        # telemetry.format.
        self.telemetry = open_telemetry(cfg)
        self._cue_fn = cue
        if cue is not None and source is None:
            raise ConfigError("a cue function needs its source (seacue.service.jog.JogSource)")
        self.source = source if source is not None else make_source(cfg.source, self.dt)
        if transport is None:
            link = open_transport(cfg.link.url)
            transport = ThreadedSender(link) if cfg.send_thread else link
        self.transport = transport
        # Native feedback over a serial line arrives as a byte stream, not datagrams.
        self._framer: Any = None
        if cfg.link.protocol == "native" and cfg.link.url.startswith(("serial:", "loop:")):
            from seacue.link.native import FEEDBACK_MAGIC, NativeStreamDecoder

            self._framer = NativeStreamDecoder(FEEDBACK_MAGIC, getattr(self.codec, "key", None))
        self.status_cb = status
        self.keys = keys
        self.stats = RunStats()
        capacity = round(max(cfg.duration_s, 60.0) * cfg.rate_hz) + 1
        self.scheduler = FixedRateScheduler(cfg.rate_hz, min(capacity, 10_000_000))
        self._lo, self._hi = lo, hi
        self._neutral = Setpoint.neutral(g)
        self._last_safe = self._neutral
        self._fade = _Fade()
        self._sample: tuple[FloatArray, FloatArray, FloatArray] | None = None
        self._sample_t = -math.inf
        self._stale = True
        self._paused = False
        self._fresh_engage = True
        self._washout_clean = True
        self._washout_bad_until = -math.inf
        self._last_cue = np.zeros(6)
        self._cue_t0: float | None = None
        self._stop_reason: str | None = None
        self._stop_t = 0.0
        self._park_sent = False
        self._signals: dict[int, Any] = {}
        self._statuses: list[RigStatus] = []
        self._last_status: RigStatus | None = None
        self._last_status_t = -math.inf
        self._now = 0.0
        self.sent = 0
        self._use = 0.0
        self._fb_seq: int | None = None
        self._failure: str | None = None
        self._phases: list[str] = []
        self._warned_stale_reason: set[str] = set()
        self.exit_code = ExitCode.OK

    # -- operator -----------------------------------------------------------------------------

    def request_stop(self, reason: str) -> None:
        """Fade to neutral, park and end the run."""
        if self._stop_reason is None:
            log.info("stopping: %s", reason)
            self._stop_reason = reason

    def _on_signal(self, signum: int, _frame: object) -> None:
        self.request_stop(signal.Signals(signum).name)

    def poll_operator(self, now: float) -> None:
        """Act on an operator key, if one was pressed (called every tenth tick)."""
        if self.keys is None:
            return
        key = self.keys()
        if key == "p":
            self._paused = not self._paused
            self.stats.pauses += self._paused
            log.info("operator: %s", "pause" if self._paused else "resume")
        elif key == "q":
            self.request_stop("operator")
        elif key == "r" and self.session.phase is Phase.FAULT:
            log.info("operator: reset the fault latch")
            self.session.reset(now)
        elif key == "e" and self.session.phase in (Phase.READY, Phase.PARKED):
            self._fresh_engage = True
            self.session.request_engage()

    # -- one tick -----------------------------------------------------------------------------

    def _read_inputs(self, now: float, mono: float) -> None:
        self._statuses = []
        for data in self.transport.receive():
            if self._framer is None:
                self._statuses.extend(self.codec.decode(data))
            else:  # a byte stream (serial): find the messages in it first
                for msg in self._framer.feed(data):
                    self._statuses.extend(self.codec.decode(msg))
        if self._statuses:
            self._last_status = self._statuses[-1]
            self._last_status_t = now
        elif self.codec.has_feedback and self.sent:
            self.stats.feedback_missing_ticks += 1
        ours = getattr(self.codec, "sent_seq", None)  # native: gaps only between our seqs
        for st in self._statuses:
            if st.seq is not None and (ours is None or ours(st.seq)):
                if self._fb_seq is not None:
                    jump = (st.seq - self._fb_seq) & 0xFFFFFFFF
                    if 1 < jump < 0x80000000:
                        self.stats.link_gaps += jump - 1
                self._fb_seq = st.seq
        sample = self.source.read(mono)
        if sample is not None:
            self._sample = sample
            self._sample_t = now

    def _source_age(self, now: float, mono: float) -> float:
        """Seconds since the newest accepted input sample (the source's own clock where it
        has one: an external simulator's samples are resampled, so a sample every tick does
        not mean new input)."""
        age = getattr(self.source, "age", None)
        if age is not None:
            return float(age(mono))
        return now - self._sample_t

    def _cue(self, now: float, mono: float) -> FloatArray:
        """The cue pose (washout times the cue gain) before limits."""
        cfg = self.cfg
        age = self._source_age(now, mono)
        broken = now < self._washout_bad_until
        stale = self._sample is None or age > cfg.source.stale_s or self.source.finished or broken
        if stale and not self._stale:
            self.stats.stale_events += 1
            if self._stop_reason is None and not self.source.finished and not broken:
                log.warning("source stale (no sample for %.3f s): fading to neutral", age)
        elif self._stale and not stale and self.stats.ticks > 0:
            log.info("source back: blending the cue in again")
        self._stale = stale
        running = self.session.phase is Phase.RUNNING
        want = running and not stale and not self._paused and self._stop_reason is None
        if want:
            duration = cfg.engage.soft_start_s if self._fresh_engage else cfg.source.fade_s
        else:
            duration = cfg.engage.park_fade_s if self._stop_reason else cfg.source.fade_s
        self._fade.toward(1.0 if want else 0.0, self.dt, duration)
        if self._fade.ramp >= 1.0:
            self._fresh_engage = False
        gain = self._fade.gain
        if self._failure is not None or broken:
            # After an internal error or a broken washout state: no washout step, the last
            # good cue faded to neutral.
            return gain * self._last_cue
        if gain <= 0.0 or self._sample is None:
            if not self._washout_clean:
                self.washout.reset()
                self._washout_clean = True
            self._cue_t0 = None
            return np.zeros(6)
        self._washout_clean = False
        if self._cue_fn is not None:
            if self._cue_t0 is None:
                self._cue_t0 = now
            pose = np.asarray(self._cue_fn(now - self._cue_t0), dtype=np.float64)
        else:
            f, w, e = self._sample
            pose = self.washout.step(f, w, e)
        if not _plausible_pose(pose):
            # A filter state gone non-finite or absurd: discard it, reset the washout and fade
            # through the stale-source path (the cue comes back from rest).
            self.stats.washout_resets += 1
            log.warning(
                "washout output %s is not a cue: resetting the washout and fading to neutral "
                "(%d time(s))",
                np.round(pose, 4).tolist(),
                self.stats.washout_resets,
            )
            self.washout.reset()
            self._washout_clean = True
            self._washout_bad_until = now + cfg.source.fade_s + cfg.source.stale_s
            return gain * self._last_cue
        self._last_cue = pose
        return gain * pose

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
            if self._stop_reason is not None and not self._park_sent:
                return Phase.PARK_FADE.value
            if self._fresh_engage:
                return Phase.SOFT_START.value
        return ph.value

    def tick(self, now: float, mono: float) -> Setpoint:
        """One tick at ``now`` [s since start] (``mono``: the monotonic clock [s])."""
        self._now = now
        self._read_inputs(now, mono)
        pose = self._cue(now, mono)
        sp = self._limit(pose)
        self._send(self.session.tick(now, sp, self._statuses))
        if self.session.resync:
            sp = self._resync()
        phase = self.phase
        if not self._phases or self._phases[-1] != phase:
            self._phases.append(phase)
        self.stats.ticks += 1
        l_min, l_max = float(sp.lengths.min()), float(sp.lengths.max())
        self.stats.min_length = min(self.stats.min_length, l_min)
        self.stats.max_length = max(self.stats.max_length, l_max)
        use = self.chain.stroke_use(sp.lengths) if self.session.resync else self._use
        self.stats.max_stroke_use = max(self.stats.max_stroke_use, use)
        self._use = use
        return sp

    def _on_error(self, exc: BaseException, now: float) -> None:
        """An exception in a tick: fade to neutral from the last safe setpoint, park, and
        end with :attr:`ExitCode.FAULT` (the summary says what happened)."""
        self.stats.errors += 1
        if self._failure is None:
            self._failure = f"{type(exc).__name__}: {exc}"
            log.error(
                "internal error in the tick at %.3f s (%s): fading to neutral from the last "
                "safe setpoint and parking",
                now,
                self._failure,
                exc_info=exc,
            )
            self.exit_code = ExitCode.FAULT
            self.request_stop(f"internal error: {self._failure}")
        elif self.stats.errors in (2, 10, 100):
            log.error("internal error again (%d so far): %s", self.stats.errors, exc)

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

    def _install_signals(self) -> None:
        try:
            for s in (signal.SIGINT, signal.SIGTERM):
                self._signals[s] = signal.signal(s, self._on_signal)
        except ValueError:  # not the main thread: the caller handles stopping
            self._signals = {}

    def _restore_signals(self) -> None:
        for s, h in self._signals.items():
            signal.signal(s, h)

    def _realtime(self) -> dict[str, Any]:
        """Apply the configured CPU pinning and real-time priority; report what took effect."""
        cfg = self.cfg
        got: dict[str, Any] = {"cpu": None, "realtime_priority": 0}
        if cfg.cpu >= 0:
            try:
                os.sched_setaffinity(0, {cfg.cpu})
                got["cpu"] = cfg.cpu
            except (AttributeError, OSError) as exc:
                log.warning("service.cpu = %d not applied: %s", cfg.cpu, exc)
        if cfg.realtime_priority > 0:
            try:
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(cfg.realtime_priority))
                got["realtime_priority"] = cfg.realtime_priority
            except (AttributeError, OSError) as exc:
                log.warning(
                    "service.realtime_priority = %d not applied (%s): running with "
                    "normal scheduling",
                    cfg.realtime_priority,
                    exc,
                )
        return got

    def run(self) -> dict[str, Any]:
        """Run until stopped and parked; returns the summary (see :meth:`summary`).

        Nothing ends the loop without a park: an exception in a tick is logged, the cue
        fades to neutral from the last safe setpoint through the limits, and PARK follows
        (:meth:`_on_error`); if ticks keep failing, PARK is sent straight from the codec.
        After a fault with a silent rig, the run ends once the rig has been silent for three
        feedback timeouts after PARK went out (``rig_final_state`` is then ``UNKNOWN``).
        """
        cfg = self.cfg
        self._sched_info = self._realtime()
        sched = self.scheduler
        self._install_signals()
        if cfg.engage.auto_engage:
            self.session.request_engage()
        t0 = sched.start()
        self.source.start(t0)
        next_status = cfg.status_interval_s
        park_deadline = math.inf
        fault_t: float | None = None
        silent_s = 3.0 * cfg.link.feedback_timeout_s
        failing = 0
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
                if (
                    phase is Phase.CONNECTING
                    and now > cfg.engage.engage_timeout_s
                    and self._stop_reason is None
                ):
                    log.error(
                        "the rig at %s did not answer within %.1f s",
                        cfg.link.url,
                        cfg.engage.engage_timeout_s,
                    )
                    self.exit_code = ExitCode.FAULT
                    self.request_stop("no answer from the rig")
                if phase is Phase.FAULT and fault_t is None:
                    fault_t = now
                    self.exit_code = ExitCode.FAULT
                    log.error("rig session fault: %s", self.session.error)
                    if self.keys is None:
                        self.request_stop(f"fault: {self.session.error}")
                elif phase is not Phase.FAULT:
                    fault_t = None
                if self._stop_reason is not None and not self._park_sent:
                    idle = phase not in (Phase.RUNNING,) or self._fade.gain <= 0.0
                    if idle:
                        self.session.request_park()
                        self._park_sent = True
                        park_deadline = now + cfg.engage.park_timeout_s
                try:
                    if failing >= 3:
                        if not self._failsafe_park():
                            break
                        sp = self._last_safe
                    else:
                        sp = self.tick(now, mono)
                        failing = 0
                except Exception as exc:  # nothing may end the loop without a park
                    failing += 1
                    self._on_error(exc, now)
                    sp = self._last_safe
                    if failing >= 3 and not self._park_sent:
                        # The ticks themselves fail: PARK straight from the codec from now on.
                        self._park_sent = True
                        park_deadline = now + cfg.engage.park_timeout_s
                if self.telemetry is not None:
                    self._record(now, sp)
                sched.done()
                if self.status_cb is not None and cfg.status_interval_s > 0 and now >= next_status:
                    self.status_cb(self.status_line(now))
                    next_status = now + cfg.status_interval_s
                if fault_t is not None and self.codec.has_feedback and self._stop_reason:
                    quiet = now - max(self._last_status_t, fault_t)
                    if not self._parked() and quiet > silent_s:
                        log.error(
                            "the rig has been silent for %.2f s since the fault; PARK was sent. "
                            "Its last state was %s, %.2f s ago: check the rig itself",
                            quiet,
                            self._last_seen_state(),
                            now - self._last_status_t,
                        )
                        break
                if self._park_sent or failing >= 3:
                    if self._parked():
                        break
                    if now > park_deadline:
                        log.error(
                            "the rig did not report PARKED within %.1f s", cfg.engage.park_timeout_s
                        )
                        if self.exit_code == ExitCode.OK:
                            self.exit_code = ExitCode.NOT_PARKED
                        break
        finally:
            try:
                self.close_telemetry()  # before the signal handlers go: a Ctrl-C cannot cut it
            finally:
                self._restore_signals()
                self.source.close()
        if self.exit_code == ExitCode.OK and self._all_input_rejected():
            log.error(
                "no input sample was accepted (%d rejected: %s): nothing was cued",
                sum(self._input_rejected().values()),
                _counts(self._input_rejected()),
            )
            self.exit_code = ExitCode.NO_INPUT
        return self.summary()

    def _input_rejected(self) -> dict[str, int]:
        """Input rejections by reason: the source's, and washout states discarded."""
        out = dict(getattr(self.source, "rejected", None) or {})
        if not out:
            out = dict(self.source.stats().get("rejected", {}))
        if self.stats.washout_resets:
            out["washout_state"] = self.stats.washout_resets
        return out

    def _all_input_rejected(self) -> bool:
        accepted = getattr(self.source, "accepted", None)
        if accepted is None:
            accepted = self.source.stats().get("accepted", 1)
        rejected = getattr(self.source, "rejected", None) or self.source.stats().get("rejected")
        return accepted == 0 and bool(rejected) and sum(rejected.values()) > 0

    def _last_seen_state(self) -> str:
        st = self._last_status
        return "NONE" if st is None else st.state.name

    def _parked(self) -> bool:
        ph = self.session.phase
        if ph in (Phase.PARKED, Phase.READY, Phase.CONNECTING):
            return True  # parked, or never engaged
        st = self._last_status
        fresh = (
            st is not None and self._last_status_t >= self._now - self.cfg.link.feedback_timeout_s
        )
        if ph is Phase.FAULT or self._failure is not None:
            return (not self.codec.has_feedback) or (
                fresh and st is not None and st.state is StatusState.PARKED
            )
        return False

    def _record(self, now: float, sp: Setpoint) -> None:
        st = self._last_status
        sched = self.scheduler
        k = min(sched.ticks - 1, sched._compute.size - 1)
        age = now - self._sample_t
        age = age if age < math.inf else math.nan
        input_age = self._source_age(now, sched._t0 + now)
        rejected = getattr(self.source, "rejected", None)
        n_rejected = (sum(rejected.values()) if rejected else 0) + self.stats.washout_resets
        self.telemetry.record(  # type: ignore[union-attr]
            now,
            self._sample,
            age,
            self._fade.gain,
            sp.pose,
            self.phase,
            sp.lengths,
            None if st is None else st.lengths,
            NO_FEEDBACK if st is None else st.state.name,
            sched._compute[k] * 1e6 if k >= 0 else math.nan,
            input_age if input_age < math.inf else math.nan,
            getattr(self.source, "mode", None) or self.source.name,
            self.session.intervention,
            self.session.refusal,
            n_rejected,
        )

    def status_line(self, now: float) -> str:
        """One line a person can watch: rate, jitter, input state, phase, rig state, stroke
        use, and what was rejected, refused or stopped by the gate."""
        sched = self.scheduler
        n = min(sched.ticks, sched._jitter.size)
        window = sched._jitter[max(0, n - int(self.cfg.rate_hz)) : n] * 1e3
        jit = float(np.percentile(window, 99)) if window.size else 0.0
        st = self._last_status
        mono = sched._t0 + now
        health = getattr(self.source, "health", None)
        state = health(mono) if health is not None else None
        age = self._source_age(now, mono)
        if self._sample is None and state in (None, "ok"):
            state = "no data yet"
        if state is None:
            state = "ok" if age <= self.cfg.source.stale_s else "silent"
        text = f"input {self.source.name} {state}"
        if math.isfinite(age):
            text += f", age {age:.2f} s"
        rejected = self._input_rejected()
        if rejected:
            text += f", rejected {_counts(rejected)}"
        extra = ""
        for label, counts in (
            ("refused", self.session.codec_refusals),
            ("gate", self.session.gate_interventions),
            ("held", self.stats.held_unsafe),
        ):
            if counts:
                extra += f" | {label} {_counts(counts)}"
        if self.session.rig_faults:
            extra += f" | rig faults {_counts(self.session.rig_faults)}"
        return (
            f"t {now:7.1f} s | {self.cfg.rate_hz:g} Hz, jitter p99 {jit:.2f} ms, "
            f"misses {sched.deadline_misses} | {text} | cue {self._fade.gain:.2f} "
            f"| {self.phase}, rig {st.state_name if st else '-'} | stroke "
            f"{100 * self._use:.0f} %{extra}"
        )

    def summary(self) -> dict[str, Any]:
        """What the run did, for ``--json``."""
        t = self.scheduler.stats()
        st = self._last_status
        age = self._now - self._last_status_t if st is not None else None
        # The last state is the final one only if the rig spoke in the last feedback timeout.
        fresh = age is not None and age <= max(self.cfg.link.feedback_timeout_s, 2 * self.dt)
        following = self.session.following
        return {
            "duration_s": round(self.stats.ticks * self.dt, 6),
            "rate_hz": self.cfg.rate_hz,
            "ticks": t.ticks,
            "deadline_misses": t.deadline_misses,
            "packets_sent": self.sent,
            "feedback_received": getattr(self.codec, "accepted", 0),
            "feedback_rejected": dict(self.codec.rejected),
            "feedback_missing_ticks": self.stats.feedback_missing_ticks,
            "link_gaps": self.stats.link_gaps,
            "rig_final_state": st.state.name if (st is not None and fresh) else "UNKNOWN",
            "rig_final_state_name": st.state_name if (st is not None and fresh) else None,
            "rig_last_seen_state": None if st is None else st.state.name,
            "rig_last_seen_age_s": None if age is None else round(age, 6),
            "rig_faults": dict(self.session.rig_faults),
            "session_phase": self.session.phase.value,
            "session_error": self.session.error,
            "phases": list(self._phases),
            "stop_reason": self._stop_reason,
            "error": self._failure,
            "exit_code": self.exit_code,
            "min_length_m": self.stats.min_length,
            "max_length_m": self.stats.max_length,
            "stroke_m": list(self.geometry.stroke),
            "band_m": [self._lo, self._hi],
            "max_stroke_use": self.stats.max_stroke_use,
            "held_unsafe": sum(self.stats.held_unsafe.values()),
            "held_unsafe_by_reason": dict(self.stats.held_unsafe),
            "gate_interventions": dict(self.session.gate_interventions),
            "codec_refusals": dict(self.session.codec_refusals),
            "input_rejected": self._input_rejected(),
            "following_error_max_m": None if following is None else following.largest_m,
            "pose_limited_ticks": self.stats.limited_ticks,
            "rate_limited_ticks": self.stats.rate_limited_ticks,
            "source_stale_events": self.stats.stale_events,
            "washout_resets": self.stats.washout_resets,
            "source": self.source.stats(),
            "timing": t.as_dict(),
            "scheduling": getattr(self, "_sched_info", {}),
            "telemetry_overflow": 0 if self.telemetry is None else self.telemetry.overflow,
        }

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
