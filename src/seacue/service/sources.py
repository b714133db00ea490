"""Where the vehicle motion comes from: the built-in ship simulator, an external simulator over
UDP, or the replay of a recorded log. All three show the same face to the service loop.

:meth:`MotionSource.read` is called once per tick with the monotonic time; it returns the
sample for that tick (specific force (3,) [m/s^2], angular velocity (3,) [rad/s], attitude (3,)
[rad]) or ``None`` when it has none (a UDP source whose newest accepted sample is older than
``stale_s``; the end of a replay). Each source also reports its state:

- ``age(now)``: seconds since the newest *accepted* sample arrived (``math.inf`` before any);
- ``accepted`` (int) and ``rejected`` (:class:`collections.Counter`, reason -> count: every
  input rejection, including plausibility, ``peer``, ``mac``, ``crc``, ``json``, ``stale``,
  ``clock`` and ``budget``);
- ``health(now)``: ``"no data yet"``, ``"ok"``, ``"rejecting"`` (input arrives within
  ``stale_s`` but none is accepted) or ``"silent"``;
- ``mode``: ``"interpolate"``, ``"extrapolate"`` or ``"hold"`` (UDP), ``"ship"``, ``"replay"``.

Every sample passes :class:`~seacue.service.plausible.PlausibilityCheck` before it is used;
the first rejection of each reason is logged as a warning naming the key or range.

The ship and replay sources also predict their motion (``predict(horizon_s, dt)``, the wave
preview of a model-predictive washout): the ship source runs its simulator ahead, the replay
reads ahead in its recording; the UDP source does not predict.
"""

from __future__ import annotations

import logging
import math
import socket
import time
from collections import Counter
from typing import Any, Protocol

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import ConfigError, MotionDataError, ProtocolError, SeacueError
from seacue.motion import VehicleMotion
from seacue.service.config import SourceSettings
from seacue.service.motioninput import JSON_MAX_BYTES, MotionInputReceiver
from seacue.service.plausible import PlausibilityCheck, PlausibleSettings
from seacue.service.resample import Resampler

__all__ = [
    "HEALTH_STATES",
    "MotionSource",
    "ReplaySource",
    "ShipSource",
    "UdpSource",
    "make_source",
    "predict_nodes",
]

log = logging.getLogger(__name__)
Sample = tuple[FloatArray, FloatArray, FloatArray]
HEALTH_STATES = ("no data yet", "ok", "rejecting", "silent")
#: Most datagrams taken off the socket in one read (decoded or not) [-].
DRAIN_MAX = 4096
#: Receive buffer: larger than any datagram accepted, so a longer one is refused by size.
_RECV_BYTES = JSON_MAX_BYTES + 1


def _default_settings() -> SourceSettings:
    return SourceSettings()


class MotionSource(Protocol):
    """The face every source shows the service loop."""

    name: str
    #: True once the source has nothing more to give (end of a replay).
    finished: bool
    #: How samples are produced: "interpolate", "extrapolate", "hold", "ship" or "replay".
    mode: str
    #: Input rejections by reason.
    rejected: Counter[str]
    #: Samples accepted.
    accepted: int

    def start(self, now: float) -> None:
        """Called once, just before the first tick, with the monotonic time [s]."""

    def read(self, now: float) -> Sample | None:
        """The sample for this tick, or None when there is none."""

    def age(self, now: float) -> float:
        """Seconds [s] since the newest accepted sample arrived (inf before any)."""

    def health(self, now: float) -> str:
        """One of :data:`HEALTH_STATES`."""

    def stats(self) -> dict[str, Any]:
        """Counters for the report."""

    def close(self) -> None:
        """Release resources."""

    # Optional (not part of the structural type, so sources without it still conform):
    #
    #     def predict(self, horizon_s: float, dt: float) -> VehicleMotion | None:
    #
    # the predicted vehicle motion from the sample most recently returned by ``read``
    # (``t[0] == 0`` is that sample, then every ``dt`` [s] until the horizon ``horizon_s``
    # [s] is covered), or ``None`` when the source cannot predict now. It must not change
    # what later ``read`` calls return. The ship and replay sources implement it; the
    # service treats a source without the method as one that cannot predict:
    # ``getattr(source, "predict", None)``.


#: Longest preview a source gives [s], and most nodes in one (``horizon_s / dt + 1``).
PREDICT_HORIZON_MAX_S = 60.0
PREDICT_NODES_MAX = 100_000


def predict_nodes(horizon_s: float, dt: float) -> FloatArray:
    """The times [s] of a preview: ``k dt`` for ``k = 0 .. ceil(horizon_s / dt)`` (the last
    node is at or just beyond the horizon).

    Raises
    ------
    SeacueError
        Naming ``horizon_s`` or ``dt`` when it is not a finite number in its range:
        ``0 < horizon_s <= PREDICT_HORIZON_MAX_S``, ``dt > 0`` with at most
        ``PREDICT_NODES_MAX`` nodes.
    """
    values = []
    for name, v in (("horizon_s", horizon_s), ("dt", dt)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise SeacueError(f"predict: {name} must be a number [s], got {v!r}")
        x = float(v)
        if not (math.isfinite(x) and x > 0.0):
            raise SeacueError(f"predict: {name} must be finite and > 0 [s], got {v!r}")
        values.append(x)
    h, step = values
    if h > PREDICT_HORIZON_MAX_S:
        raise SeacueError(
            f"predict: horizon_s must be in (0, {PREDICT_HORIZON_MAX_S:g}] s, got {h:g}"
        )
    n = max(math.ceil(h / step - 1e-9), 1)
    if n + 1 > PREDICT_NODES_MAX:
        raise SeacueError(
            f"predict: dt = {step:g} s gives {n + 1} nodes over {h:g} s; at most "
            f"{PREDICT_NODES_MAX} (dt >= {h / (PREDICT_NODES_MAX - 1):.3g} s)"
        )
    t = step * np.arange(n + 1, dtype=np.float64)
    t.setflags(write=False)
    return t


class _Nodes:
    """The nodes of the last preview asked for, kept: a source is asked with the same
    arguments every tick (:func:`predict_nodes` checks the arguments of any other call)."""

    def __init__(self) -> None:
        self.key: tuple[Any, Any] | None = None
        self.t: FloatArray = np.zeros(0)

    def get(self, horizon_s: float, dt: float) -> FloatArray:
        key = (horizon_s, dt)
        if self.key != key or type(horizon_s) is not float or type(dt) is not float:
            self.t = predict_nodes(horizon_s, dt)
            self.key = key
        return self.t


def _as_motion(t: FloatArray, rows: FloatArray) -> VehicleMotion:
    return VehicleMotion(t, rows[:, 0:3], rows[:, 3:6], rows[:, 6:9])


class _Status:
    """The status face shared by the sources (age, health, counts, warnings)."""

    name: str
    mode = "hold"
    stale_s = 0.25

    def _init_status(self, stale_s: float) -> None:
        self.stale_s = float(stale_s)
        self.rejected: Counter[str] = Counter()
        self.accepted = 0
        self._last_ok: float | None = None  # arrival of the newest accepted sample [s]
        self._last_heard: float | None = None  # arrival of the newest input of any kind [s]
        self._warned: set[str] = set()

    def age(self, now: float) -> float:
        """Seconds [s] since the newest accepted sample arrived (``math.inf`` before any)."""
        return math.inf if self._last_ok is None else max(now - self._last_ok, 0.0)

    def health(self, now: float) -> str:
        """``"no data yet"``, ``"ok"``, ``"rejecting"`` or ``"silent"``."""
        if self._last_ok is None and self._last_heard is None:
            return "no data yet"
        if self.age(now) <= self.stale_s:
            return "ok"
        if self._last_heard is not None and now - self._last_heard <= self.stale_s:
            return "rejecting"
        return "silent"

    def _warn(self, reason: str, message: str) -> None:
        if reason not in self._warned:
            self._warned.add(reason)
            log.warning("%s input rejected (%s): %s", self.name, reason, message)

    def _status_stats(self) -> dict[str, Any]:
        return {"mode": self.mode, "accepted": self.accepted, "rejected": dict(self.rejected)}


class _Lookahead:
    """The ship's future at the simulator's step, run ahead of the live simulation and kept.

    Row ``j`` of the buffer holds a state of the simulation and the bridge motion it gives
    (``f``, ``omega``, ``euler``: 9 values); row ``j + 1`` is one :meth:`ShipSimulation.step`
    after row ``j``. The rows are computed by the live simulation itself: its
    :meth:`~seacue.ship.simulation.ShipSimulation.snapshot` is taken, the run-ahead state
    restored and stepped, and the live snapshot restored, so the live state is untouched and
    the rows are, bit for bit, what the live simulation's own steps will give (the compiled
    step, with its autopilot and the deterministic sea, is a function of the state alone;
    the rudder and propeller schedules are functions of the simulated time).

    A request finds the live state in the buffer (by its simulated time, checked bit for bit
    against the row's state and motion) and extends the buffer only by the steps the request
    reaches beyond its end: called once per tick with the same horizon, that is one step per
    call after the first. A live state not found (after ``start``, a restore, a helm step or
    anything else that changed the live simulation) starts the buffer again from it.
    """

    def __init__(self, sim: Any) -> None:
        self.sim = sim
        self._x = np.zeros((0, sim.model.nx))
        self._y = np.zeros((0, 9))
        self._it = sim.model.idx["t"]
        self.head = 0  # the row of the live state at the last request
        self.size = 0  # rows in use
        self._ahead: Any = None  # the snapshot at row size - 1
        #: Steps run ahead and restarts of the buffer, since it was built.
        self.steps = 0
        self.restarts = 0

    def clear(self) -> None:
        self.head = self.size = 0
        self._ahead = None

    def _find(self, latest: FloatArray) -> int | None:
        """The row of the live state (whose motion is ``latest``), or None."""
        if self.size == 0:
            return None
        sim = self.sim
        ahead = (sim.t - float(self._x[self.head, self._it])) / sim.dt  # steps since
        if not math.isfinite(ahead):
            return None
        j = self.head + round(ahead)
        # Bit for bit (the bytes of the state and of the motion).
        if 0 <= j < self.size and self._x[j].tobytes() == sim.state.tobytes():
            if self._y[j].tobytes() == latest.tobytes():
                return j
        return None

    def window(self, latest: FloatArray, n: int) -> FloatArray:
        """The live sample and the ``n`` steps after it, (n + 1, 9) (a view)."""
        j = self._find(latest)
        if j is None:
            self.head = self.size = 0
            self._reserve(1)
            self._x[0] = self.sim.state
            self._y[0] = latest
            self.size, j = 1, 0
            self._ahead = self.sim.snapshot()
            self.restarts += 1
        self.head = j
        more = j + n + 1 - self.size
        if more > 0:
            self._reserve(more)
            self._extend(more)
        return self._y[self.head : self.head + n + 1]

    def _reserve(self, more: int) -> None:
        """Room for ``more`` rows: drop the rows before the head, grow when still short."""
        if self.size + more <= self._x.shape[0]:
            return
        keep = slice(self.head, self.size)
        self.size -= self.head
        self.head = 0
        cap = self._x.shape[0]
        if self.size + more > cap:
            cap = max(2 * (self.size + more), 64)  # room to run on before the next move
            x, y = np.zeros((cap, self._x.shape[1])), np.zeros((cap, 9))
        else:
            x, y = self._x, self._y
        x[0 : self.size] = self._x[keep]
        y[0 : self.size] = self._y[keep]
        self._x, self._y = x, y

    def _extend(self, m: int) -> None:
        sim = self.sim
        live = sim.snapshot()
        sim.restore(self._ahead)
        try:
            for r in range(self.size, self.size + m):
                f, w, e = sim.step()
                row = self._y[r]
                row[0:3] = f
                row[3:6] = w
                row[6:9] = e
                self._x[r] = sim.state
            self._ahead = sim.snapshot()
            self.size += m
            self.steps += m
        finally:
            sim.restore(live)


class ShipSource(_Status):
    """The built-in ship simulator, stepped once per tick.

    Parameters
    ----------
    scenario : seacue.ship.simulation.Scenario
        What to simulate, with its autopilot (``scenario.autopilot``: the heading or
        track autopilot runs inside the simulator's compiled step, tuned for the ship when
        the source is built; the built-in scenarios hold their course).
    dt : float
        Tick period [s] (the simulator's step).
    settings : SourceSettings, optional
        For ``plausible`` and ``stale_s`` (default: the defaults).
    """

    name = "ship"
    mode = "ship"

    def __init__(self, scenario: Any, dt: float, settings: SourceSettings | None = None) -> None:
        from seacue.ship.simulation import ShipSimulation

        settings = settings if settings is not None else _default_settings()
        log.debug("building the ship model")
        self.sim = ShipSimulation(scenario, dt)
        # The rider boards a ship already in the full sea: the wave ramp is run here, before
        # the real-time loop, and every start resumes from that state.
        self.sim.spin_up()
        self._boarded = self.sim.snapshot()
        self.finished = False
        self.samples = 0
        self.plausible = PlausibilityCheck(settings.plausible)
        self._init_status(settings.stale_s)
        #: The motion of the newest sample :meth:`read` returned, (9,); None when the last
        #: read returned none (or before the first).
        self._latest: FloatArray | None = None
        self.lookahead = _Lookahead(self.sim)
        self._nodes = _Nodes()
        # The nodes in simulator steps: t, the step before each, the fraction of the step
        # after it (None: every node on a step), the steps spanned.
        self._grid: tuple[FloatArray, Any, Any, int] | None = None

    def start(self, now: float) -> None:
        self.sim.restore(self._boarded)
        self.plausible.reset()
        self._latest = None
        self.lookahead.clear()

    def read(self, now: float) -> Sample | None:
        f, w, e = self.sim.step()
        self.samples += 1
        self._last_heard = now
        why = self.plausible.check(self.sim.t, f, w, e)
        if why is not None:
            reason = why.reason
            self.rejected[reason] += 1
            self._warn(reason, why)
            self._latest = None
            return None
        self.accepted += 1
        self._last_ok = now
        self._latest = np.concatenate((f, w, e))
        return f.copy(), w.copy(), e.copy()

    def predict(self, horizon_s: float, dt: float) -> VehicleMotion | None:
        """The ship's motion over the next ``horizon_s`` [s], every ``dt`` [s].

        The simulator run ahead from its own state (the compiled step with its autopilot,
        schedules and deterministic sea): what the following :meth:`read` calls will return,
        exactly, as long as nothing outside changes the simulation. ``t[0] == 0`` is the
        sample the last :meth:`read` returned; nodes between the simulator's steps are
        interpolated linearly (nodes on its steps are its samples, bit for bit). The steps run
        ahead are kept (:class:`_Lookahead`): called every tick, a call costs about one step.
        Leaves the live simulation as it was.

        Returns
        -------
        VehicleMotion or None
            None before the first sample after :meth:`start` and when the last
            :meth:`read` returned none (an implausible sample).

        Raises
        ------
        SeacueError
            On a ``horizon_s`` or ``dt`` out of range (:func:`predict_nodes`).
        """
        t = self._nodes.get(horizon_s, dt)
        latest = self._latest
        if latest is None:
            return None
        if self._grid is None or self._grid[0] is not t:
            p = t / self.sim.dt  # the nodes in simulator steps
            k = np.rint(p)
            on_step = np.abs(p - k) < 1e-6  # a node within 1e-6 of a step is that step
            p[on_step] = k[on_step]
            i = np.floor(p).astype(np.intp)
            a = None if on_step.all() else (p - i)[:, None]
            self._grid = (t, i, a, math.ceil(p[-1]))
        _, i, a, n = self._grid
        rows = self.lookahead.window(latest, n)
        if a is None:
            out = rows[i]
        else:
            out = (1.0 - a) * rows[i] + a * rows[np.minimum(i + 1, rows.shape[0] - 1)]
        try:
            return _as_motion(t, out)
        except MotionDataError as exc:  # a diverged simulation: nothing to preview
            log.debug("ship source: no preview: %s", exc)
            return None

    def stats(self) -> dict[str, Any]:
        sim = self.sim
        psi = float(sim.state[sim.model.idx["psi"]])
        return {
            "kind": "ship",
            "samples": self.samples,
            "ship_time_s": sim.t,
            "autopilot": sim.scenario.autopilot,
            "heading_deg": math.degrees(psi) % 360.0,
            "course_deg": None if sim.course is None else math.degrees(sim.course) % 360.0,
            **self._status_stats(),
        }

    def close(self) -> None:
        pass


def _resolve_allow(allow: Any) -> list[tuple[str, int | None]]:
    """``"host"`` / ``"host:port"`` entries as (IPv4 address, port or None)."""
    out: list[tuple[str, int | None]] = []
    for entry in allow:
        host, sep, port_s = str(entry).rpartition(":")
        if not sep:
            host, port_s = port_s, ""
        port: int | None = None
        if port_s:
            try:
                port = int(port_s)
            except ValueError:
                raise ConfigError(
                    f'source.udp.allow: {entry!r}: expected "host" or "host:port"'
                ) from None
            if not 0 < port < 65536:
                raise ConfigError(f"source.udp.allow: {entry!r}: port out of 1..65535")
        try:
            ip = socket.gethostbyname(host)
        except OSError as exc:
            raise ConfigError(f"source.udp.allow: cannot resolve {host!r}: {exc}") from None
        out.append((ip, port))
    return out


class UdpSource(_Status):
    """An external ship simulator sending vehicle-motion input (v1, v2 or JSON lines) over UDP.

    Parameters
    ----------
    host, port : str, int
        Address to listen on (port 0: any free port; see :attr:`address`).
    settings : SourceSettings, optional
        ``allow``, ``key_file``, ``seq_forget_s``, ``read_budget_us``, ``read_max``,
        ``resample``, ``resample_delay_s``, ``extrapolate_max_s``, ``stale_s`` and
        ``plausible`` (default: the defaults).
    key : bytes, optional
        The shared key itself (overrides ``settings.key_file``; tests).

    Notes
    -----
    Each :meth:`read` takes the queued datagrams off the socket (at most :data:`DRAIN_MAX`),
    drops those from senders not allowed (``peer``), decodes the newest ones first, at most
    ``read_max`` of them and for at most ``read_budget_us`` (the older rest is dropped
    undecoded and counted as ``budget``), then applies the ordering, clock and plausibility
    rules to the decoded ones in arrival order and feeds the accepted ones to the
    :class:`~seacue.service.resample.Resampler`.

    With ``allow`` empty, the sender of the first accepted sample is latched (logged) and
    every other sender is refused as ``peer``; the latch is released after ``seq_forget_s``
    without an accepted sample, together with the last ``seq`` and time stamp.
    """

    name = "udp"

    def __init__(
        self,
        host: str,
        port: int,
        settings: SourceSettings | None = None,
        key: bytes | None = None,
    ) -> None:
        from seacue.wire import load_key

        settings = settings if settings is not None else _default_settings()
        self.settings = settings
        if key is None and settings.key_file:
            key = load_key(settings.key_file, "source.udp.key_file")
        self._allow = _resolve_allow(settings.allow)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, port))
        except OSError as exc:
            self.sock.close()
            raise ConfigError(f"source.udp.listen: cannot listen on {host}:{port}: {exc}") from None
        self.sock.setblocking(False)
        self.receiver = MotionInputReceiver(
            key, PlausibilityCheck(settings.plausible), settings.seq_forget_s
        )
        self._init_status(settings.stale_s)
        self.rejected = self.receiver.rejected
        self.mode = settings.resample
        self.resampler = Resampler(
            settings.resample,
            settings.resample_delay_s,
            settings.extrapolate_max_s,
            settings.stale_s,
        )
        self.forget_s = float(settings.seq_forget_s)
        self.budget_s = float(settings.read_budget_us) * 1e-6
        self.read_max = int(settings.read_max)
        self.keyed = key is not None
        self.finished = False
        self.datagrams = 0
        self.latched: tuple[str, int] | None = None
        self.read_time_max_s = 0.0

    @property
    def accepted(self) -> int:
        return self.receiver.accepted

    @accepted.setter
    def accepted(self, value: int) -> None:
        pass  # the receiver counts

    @property
    def address(self) -> tuple[str, int]:
        """The bound ``(host, port)``."""
        host, port = self.sock.getsockname()[0:2]
        return host, port

    def start(self, now: float) -> None:
        pass

    def _allowed(self, addr: tuple[str, int]) -> bool:
        if self._allow:
            ok = any(ip == addr[0] and (p is None or p == addr[1]) for ip, p in self._allow)
            if not ok:
                self.receiver.reject(
                    "peer",
                    f"peer: datagram from {addr[0]}:{addr[1]} refused; not in source.udp.allow "
                    f"({', '.join(self.settings.allow)})",
                )
            return ok
        if self.latched is not None and addr != self.latched:
            self.receiver.reject(
                "peer",
                f"peer: datagram from {addr[0]}:{addr[1]} refused; listening to "
                f"{self.latched[0]}:{self.latched[1]} only (set source.udp.allow to choose)",
            )
            return False
        return True

    def _forget(self, now: float) -> None:
        rx = self.receiver
        if rx.last_accept is not None and now - rx.last_accept > self.forget_s:
            rx.forget()
            self.resampler.reset()
            if self.latched is not None:
                log.info(
                    "motion input: nothing accepted from %s:%d for %.3g s "
                    "(source.udp.seq_forget_s); released, listening for any sender",
                    *self.latched,
                    self.forget_s,
                )
                self.latched = None
            else:
                log.info(
                    "motion input: nothing accepted for %.3g s; forgot the last seq and time",
                    self.forget_s,
                )

    def read(self, now: float) -> Sample | None:
        t_start = time.perf_counter()
        rx = self.receiver
        self._forget(now)
        batch: list[tuple[bytes, tuple[str, int]]] = []
        for _ in range(DRAIN_MAX):
            try:
                data, addr = self.sock.recvfrom(_RECV_BYTES)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as exc:  # e.g. ICMP errors surfacing on the socket
                log.debug("source socket: %s", exc)
                continue
            self.datagrams += 1
            self._last_heard = now
            if self._allowed(addr):
                batch.append((data, addr))
        # Decode the newest first, within the count and time budget.
        decoded: list[tuple[Any, tuple[str, int]]] = []
        k = len(batch)
        tried = 0
        t0 = time.perf_counter()
        while k > 0 and tried < self.read_max:
            if tried and time.perf_counter() - t0 > self.budget_s:
                break
            k -= 1
            tried += 1
            data, addr = batch[k]
            try:
                decoded.append((rx.decode(data), addr))
            except ProtocolError as exc:
                rx.reject(exc.reason, str(exc))
        if k:
            rx.rejected["budget"] += k
            rx.messages.setdefault(
                "budget",
                f"budget: {k} datagrams dropped undecoded in one tick (source.udp.read_max = "
                f"{self.read_max}, source.udp.read_budget_us = {self.budget_s * 1e6:g})",
            )
        for msg, addr in reversed(decoded):
            if not self._allow and self.latched is not None and addr != self.latched:
                self._allowed(addr)  # a second sender within the latching batch
                continue
            if rx.admit(msg, now) is None:
                continue
            if not self._allow and self.latched is None:
                self.latched = addr
                log.info(
                    "motion input: listening to %s:%d (the first sender; set source.udp.allow "
                    "to choose)",
                    *addr,
                )
            self._last_ok = now
            t_s = None if msg.t_us is None else msg.t_us * 1e-6
            self.resampler.push(t_s, now, msg.f, msg.omega, msg.euler)
        for reason, message in rx.messages.items():
            self._warn(reason, message)
        self.read_time_max_s = max(self.read_time_max_s, time.perf_counter() - t_start)
        if self.age(now) > self.stale_s:
            return None
        return self.resampler.sample(now)

    def stats(self) -> dict[str, Any]:
        return {
            "kind": "udp",
            "datagrams": self.datagrams,
            **self._status_stats(),
            "keyed": self.keyed,
            "sender": None if self.latched is None else f"{self.latched[0]}:{self.latched[1]}",
            "forgotten": self.receiver.forgotten,
            "input_period_s": self.resampler.period_s,
            "resample_delay_s": self.resampler.delay,
            "read_time_max_s": self.read_time_max_s,
        }

    def close(self) -> None:
        self.sock.close()


class ReplaySource(_Status):
    """Replay of a recorded :class:`VehicleMotion` (linear interpolation in time).

    Parameters
    ----------
    motion : VehicleMotion
        The recording.
    speed : float
        Time scale (2 = twice as fast).
    loop : bool
        Start again at the end instead of finishing.
    plausible : PlausibleSettings, optional
        Ranges the whole recording is checked against when loaded (default: the defaults).
    origin : str
        Where the recording came from, for the error message (its file).
    stale_s : float
        For :meth:`health` [s].

    Raises
    ------
    MotionDataError
        If a row of the recording is implausible: names ``origin``, the row and its time,
        and the key whose range it breaks.
    """

    name = "replay"
    mode = "replay"

    def __init__(
        self,
        motion: VehicleMotion,
        speed: float = 1.0,
        loop: bool = False,
        plausible: PlausibleSettings | None = None,
        origin: str = "the recording",
        stale_s: float = 0.25,
    ) -> None:
        if len(motion) < 2:
            raise SeacueError("a replay needs at least two samples")
        if plausible is None:
            plausible = _default_settings().plausible
        bad = PlausibilityCheck(plausible).check_series(
            motion.t, motion.f_body, motion.omega_body, motion.euler
        )
        if bad is not None:
            i, why = bad
            raise MotionDataError(
                f"{origin}: data row {i + 1} (t = {motion.t[i]:.6g} s) is not plausible: {why}"
            )
        self.motion = motion
        self.speed = float(speed)
        self.loop = bool(loop)
        self._t = motion.t - motion.t[0]
        euler = motion.euler.copy()
        euler[:, 2] = np.unwrap(euler[:, 2])
        self._data = np.hstack([motion.f_body, motion.omega_body, euler])
        self._start = 0.0
        self.finished = False
        self.samples = 0
        self.loops = 0
        self._tau: float | None = None  # the playback time of the newest sample read [s]
        self._nodes = _Nodes()
        self._init_status(stale_s)

    def start(self, now: float) -> None:
        self._start = now
        self._tau = None

    def _rows(self, tau: FloatArray) -> FloatArray:
        """The recording at playback times ``tau`` (m,) [s], (m, 9): linear interpolation,
        wrapped into the recording with ``loop``, else held at its last sample beyond it."""
        span = float(self._t[-1])
        if self.loop:
            tau = np.where(tau > span, tau - (tau // span) * span, tau)
        else:
            tau = np.minimum(tau, span)
        i = np.searchsorted(self._t, tau, side="right") - 1
        i = np.clip(i, 0, self._t.size - 2)
        a = ((tau - self._t[i]) / (self._t[i + 1] - self._t[i]))[:, None]
        out: FloatArray = (1.0 - a) * self._data[i] + a * self._data[i + 1]
        return out

    def read(self, now: float) -> Sample | None:
        if self.finished:
            return None
        tau = (now - self._start) * self.speed
        span = float(self._t[-1])
        if tau > span:
            if not self.loop:
                self.finished = True
                self._tau = None
                return None
            self.loops = int(tau // span)
        row = self._rows(np.array([tau]))[0]
        self._tau = tau
        self.samples += 1
        self.accepted += 1
        self._last_ok = self._last_heard = now
        return row[0:3], row[3:6], row[6:9]

    def predict(self, horizon_s: float, dt: float) -> VehicleMotion | None:
        """The recording's next ``horizon_s`` [s] of service time, every ``dt`` [s].

        Node ``t`` is what :meth:`read` returns at the time of the last read plus ``t``
        (playback time ``speed * t`` later, the same interpolation, wrapped with ``loop``);
        without ``loop``, the last sample holds beyond the end of the recording.

        Returns
        -------
        VehicleMotion or None
            None before the first :meth:`read` after :meth:`start` and once the replay has
            finished.

        Raises
        ------
        SeacueError
            On a ``horizon_s`` or ``dt`` out of range (:func:`predict_nodes`).
        """
        t = self._nodes.get(horizon_s, dt)
        if self._tau is None or self.finished:
            return None
        return _as_motion(t, self._rows(self._tau + self.speed * t))

    def stats(self) -> dict[str, Any]:
        return {
            "kind": "replay",
            "samples": self.samples,
            "loops": self.loops,
            "duration_s": float(self._t[-1]),
            **self._status_stats(),
        }

    def close(self) -> None:
        pass


def load_replay(settings: SourceSettings, rate_hz: float) -> VehicleMotion:
    """A recording as :class:`VehicleMotion`: a seacue VehicleMotion CSV, or an IMU log
    converted to body axes on a uniform grid at ``rate_hz`` (:mod:`seacue.imu.motion`)."""
    path, fmt = settings.file, settings.format
    if path is None:
        raise ConfigError('source.replay.file: required when source.kind = "replay"')
    if fmt in ("auto", "seacue"):
        try:
            return VehicleMotion.from_csv(path)
        except MotionDataError:
            if fmt == "seacue":
                raise
    from seacue.imu.motion import to_vehicle_motion
    from seacue.imu.readers import read_imu_log

    log_ = read_imu_log(path, format=fmt)
    if settings.mounting is None:
        raise ConfigError(
            f"source.replay.mounting: {path} is an IMU log ({log_.format}); say how the sensor "
            'sits in the vehicle, e.g. mounting = "FLU" (see docs/imu.md)'
        )
    return to_vehicle_motion(
        log_,
        mounting=settings.mounting,
        rate_hz=rate_hz,
        acc_sign=settings.acc_sign,
        specific_force=settings.specific_force,
    )


def make_source(settings: SourceSettings, dt: float) -> MotionSource:
    """The source of a :class:`~seacue.service.config.SourceSettings`."""
    if settings.kind == "ship":
        scenario = settings.scenario
        if scenario is None:  # the embedded default
            from seacue.ship.simulation import scenario_preset

            scenario = scenario_preset("seaway")
        return ShipSource(scenario, dt, settings)
    if settings.kind == "udp":
        host, port = settings.listen
        return UdpSource(host, port, settings=settings)
    if settings.kind == "replay":
        return ReplaySource(
            load_replay(settings, 1.0 / dt),
            settings.speed,
            settings.loop,
            plausible=settings.plausible,
            origin=str(settings.file),
            stale_s=settings.stale_s,
        )
    raise ConfigError(f"source.kind: unknown kind {settings.kind!r}")
