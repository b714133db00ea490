"""Tools of the attack tests: the recording stand-in rig as a process, its record and the
motion it received, configs for ``seacue run``, and senders of crafted input."""

from __future__ import annotations

import json
import math
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seacue.frames import G
from seacue.platform import StewartGeometry
from seacue.service.motioninput import encode_motion

GEOM = StewartGeometry.default()
STANDIN = Path(__file__).with_name("standin.py")

#: float32 carries a length of about 1 m to within half an ulp, 2^-24 m = 6e-8 m; a step (a
#: difference of two values) is then exact to 1.2e-7 m and a second difference to 2.4e-7 m.
#: Moog DOF go through the rig's inverse kinematics from float32 angles and metres (0.4 rad
#: to within 1.5e-8 rad, which moves a 1 m actuator by about as much): 1e-6 m covers both
#: with margin.
F32_TOL_M = 1e-6


def template_tol_m(bits: int = 16, span_m: float = GEOM.stroke[1] - GEOM.stroke[0]) -> float:
    """Quantisation of a template value [m]: one count is ``span / (2^bits - 1)``; each value is
    rounded to within half a count, so a second difference (three values) is off by at most
    two counts."""
    return 2.0 * span_m / (2**bits - 1)


class StandInRig:
    """``tests/service/standin.py`` as a child process on a free loopback port.

    Parameters
    ----------
    protocol : str
        ``native``, ``moog`` or ``template``.
    behaviour : str
        ``normal``, ``stuck`` or ``silent-after-engage``.
    extra : list of str
        More options (``--silent-after``, ``--value-range``, ...).
    """

    def __init__(self, protocol="native", behaviour="normal", extra=(), max_duration=60.0):
        self._dir = tempfile.TemporaryDirectory(prefix="seacue-standin-")
        d = Path(self._dir.name)
        self.record_path = d / "record.jsonl"
        port_file = d / "port"
        self._err = (d / "stderr").open("wb")
        self.proc = subprocess.Popen(
            [
                sys.executable,
                str(STANDIN),
                "--protocol",
                protocol,
                "--behaviour",
                behaviour,
                "--port-file",
                str(port_file),
                "--record",
                str(self.record_path),
                "--max-duration",
                str(max_duration),
                *extra,
            ],
            stdout=subprocess.PIPE,
            stderr=self._err,
        )
        deadline = time.monotonic() + 20.0
        while not port_file.exists():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.proc.kill()
                raise RuntimeError(f"stand-in rig did not start: {(d / 'stderr').read_text()}")
            time.sleep(0.02)
        self.port = int(port_file.read_text())
        self.summary: dict | None = None
        self.frames: list[dict] | None = None

    def records(self) -> list[dict]:
        """What the rig received so far."""
        return load_record(self.record_path)

    def stop(self, timeout=15.0) -> list[dict]:
        """SIGTERM, wait, and return the whole record (idempotent)."""
        if self.frames is None:
            if self.proc.poll() is None:
                self.proc.send_signal(signal.SIGTERM)
            try:
                out, _ = self.proc.communicate(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                out, _ = self.proc.communicate()
            self.summary = json.loads(out) if out.strip() else {}
            self.frames = load_record(self.record_path)
            self._err.close()
            self._dir.cleanup()
        return self.frames

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def load_record(path) -> list[dict]:
    """The stand-in's record: one dict per frame (a last line cut short is skipped)."""
    out = []
    for line in Path(path).read_text().splitlines():
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            pass
    return out


@dataclass
class Motion:
    """What a stream of length frames did at the rig.

    Attributes
    ----------
    t : (N,) receive times [s]; lengths : (N, 6) [m]
    step : (N-1,) largest actuator step between consecutive frames [m]
    v_nominal : (N-1,) step over the nominal period [m/s]
    v_actual : (N-1,) step over the actual receive interval [m/s]
    accel : (N-2,) largest second difference over the nominal period squared [m/s^2]
    """

    t: np.ndarray
    lengths: np.ndarray
    dt: float
    step: np.ndarray = field(init=False)
    v_nominal: np.ndarray = field(init=False)
    v_actual: np.ndarray = field(init=False)
    accel: np.ndarray = field(init=False)

    def __post_init__(self):
        d = np.diff(self.lengths, axis=0)
        self.step = np.max(np.abs(d), axis=1) if len(d) else np.zeros(0)
        self.v_nominal = self.step / self.dt
        interval = np.maximum(np.diff(self.t), 1e-6)
        self.v_actual = self.step / interval if len(d) else np.zeros(0)
        dd = np.diff(self.lengths, 2, axis=0)
        self.accel = np.max(np.abs(dd), axis=1) / self.dt**2 if len(dd) else np.zeros(0)

    @property
    def n(self) -> int:
        return len(self.t)

    def nonfinite(self) -> int:
        return int(np.count_nonzero(~np.all(np.isfinite(self.lengths), axis=1)))

    def out_of_stroke(self, geom=GEOM) -> int:
        lo, hi = geom.stroke
        bad = np.any((self.lengths < lo) | (self.lengths > hi), axis=1)
        return int(np.count_nonzero(bad))

    def at_stroke_end(self, margin=0.005, geom=GEOM) -> int:
        """Frames with an actuator within ``margin`` + 1 mm of a stroke end (the service keeps
        ``stroke_margin_m`` = 5 mm from each end; a limited pose lands on that margin)."""
        lo, hi = geom.stroke
        near = margin + 1e-3
        bad = np.any((self.lengths < lo + near) | (self.lengths > hi - near), axis=1)
        return int(np.count_nonzero(bad))

    def worst_step(self) -> str:
        if not len(self.step):
            return "no steps"
        k = int(np.argmax(self.step))
        interval = self.t[k + 1] - self.t[k]
        return (
            f"largest per-frame step {self.step[k]:.4f} m at t {self.t[k + 1]:.3f} s "
            f"({self.v_nominal[k]:.2f} m/s over the nominal {1e3 * self.dt:.1f} ms, "
            f"{self.v_actual[k]:.2f} m/s over the actual {1e3 * interval:.1f} ms)"
        )

    def worst_accel(self) -> str:
        if not len(self.accel):
            return "no accelerations"
        return f"largest per-frame acceleration {self.accel.max():.3f} m/s^2"


def motion(frames, dt, addr=None, t_from=-math.inf, t_to=math.inf) -> Motion:
    """The :class:`Motion` of the length frames (``kind == "lengths"``) in ``frames``, from
    ``addr`` only if given, received in [t_from, t_to]."""
    sel = [
        f
        for f in frames
        if f.get("kind") == "lengths"
        and (addr is None or tuple(f["addr"]) == tuple(addr))
        and t_from <= f["t"] <= t_to
    ]
    t = np.array([f["t"] for f in sel], dtype=float)
    lengths = np.array([f["lengths"] for f in sel], dtype=float).reshape(-1, 6)
    return Motion(t, lengths, dt)


def states(frames) -> list[str]:
    """The rig's states in the order they were seen (consecutive repeats merged)."""
    out: list[str] = []
    for f in frames:
        s = f.get("state")
        if s is not None and (not out or out[-1] != s):
            out.append(s)
    return out


def senders(frames) -> set[tuple]:
    return {tuple(f["addr"]) for f in frames if "addr" in f}


def check_motion(m: Motion, geom=GEOM, tol=F32_TOL_M, what="") -> list[str]:
    """Every way the frames broke the rig's limits: NaN, out of stroke, a step above
    ``v_max * dt + tol``, a second difference above ``a_max * dt^2 + 2 tol`` (messages)."""
    bad = []
    if m.n < 2:
        return [f"{what}: only {m.n} length frames reached the rig"]
    if m.nonfinite():
        bad.append(f"{what}: {m.nonfinite()} frames with a non-finite length")
    if m.out_of_stroke(geom):
        bad.append(f"{what}: {m.out_of_stroke(geom)} frames outside the stroke {geom.stroke}")
    v_lim = geom.max_velocity * m.dt + tol
    over_v = int(np.count_nonzero(m.step > v_lim))
    if over_v:
        bad.append(
            f"{what}: {over_v} of {m.n - 1} frame steps above v_max*dt = {v_lim:.6f} m; "
            f"{m.worst_step()}"
        )
    a_lim = geom.max_acceleration * m.dt**2 + 2 * tol
    over_a = int(np.count_nonzero(m.accel * m.dt**2 > a_lim))
    if over_a:
        bad.append(
            f"{what}: {over_a} frames with a second difference above a_max*dt^2 = "
            f"{a_lim:.3e} m; {m.worst_accel()} (rig a_max {geom.max_acceleration} m/s^2)"
        )
    return bad


# -- configs ------------------------------------------------------------------------------------


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def _toml(tables: dict, prefix="") -> list[str]:
    lines = []
    scalars = {k: v for k, v in tables.items() if not isinstance(v, dict)}
    if prefix:
        lines.append(f"[{prefix}]")
    lines += [f"{k} = {json.dumps(v)}" for k, v in scalars.items()]
    for k, v in tables.items():
        if isinstance(v, dict):
            lines += _toml(v, f"{prefix}.{k}" if prefix else k)
    return lines


def config(path, rig_port, source_port, telemetry=None, **tables) -> Path:
    """A service config for the attack tests (100 Hz, UDP source, native rig, short soft
    start and fades, as ``write_service_config``); ``tables`` are merged into it, e.g.
    ``link={"protocol": "moog"}, moog={"envelope_lo": [...]}``."""
    base = {
        "service": {"rate_hz": 100.0, "status_interval_s": 0.0, "duration_s": 0.0},
        "source": {
            "kind": "udp",
            "stale_s": 0.25,
            "fade_s": 0.5,
            "udp": {"listen": f"127.0.0.1:{source_port}"},
        },
        "link": {"url": f"udp://127.0.0.1:{rig_port}", "feedback_timeout_s": 0.5},
        "engage": {"soft_start_s": 1.0, "park_fade_s": 0.5, "park_timeout_s": 8.0},
    }
    if telemetry is not None:
        base["telemetry"] = {"file": str(telemetry)}
    doc = _merge(base, tables)
    Path(path).write_text("\n".join(_toml(doc)) + "\n")
    return Path(path)


def finish(proc, timeout=40.0):
    """Wait for ``seacue run``; (exit code, --json summary or None, stderr). Kills it on a
    timeout (never leaves a service running) and raises."""
    try:
        out, err = proc.communicate(timeout=timeout)
    except BaseException:
        proc.kill()
        proc.communicate()
        raise
    res = None
    if out.strip():
        try:
            res = json.loads(out.decode())
        except json.JSONDecodeError:
            res = None
    return proc.returncode, res, err.decode(errors="replace")


def key(res: dict | None, name: str):
    """``res[name]``, with an assertion message that says the summary lacks the key."""
    assert res is not None, "no --json summary was printed"
    assert name in res, (
        f"the --json summary has no key {name!r} (issue 10, Names); it has {sorted(res)}"
    )
    return res[name]


def wait_for(pred, timeout, step=0.05) -> bool:
    """Poll ``pred()`` until true or ``timeout`` [s]."""
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if pred():
            return True
        time.sleep(step)
    return bool(pred())


def first_time(frames, pred) -> float | None:
    for f in frames:
        if pred(f):
            return f["t"]
    return None


# -- senders ------------------------------------------------------------------------------------


class Sender(threading.Thread):
    """Sends ``frame(t, k)`` at ``rate_hz`` to ``port`` from its own socket until stopped or
    ``max_s``; ``paused`` suspends it; ``extra`` datagrams go out once each, interleaved.
    Subclasses override :meth:`frame`; this one sends a slow roll as vehicle-motion input v1
    (``amp`` [rad], period ``period_s`` [s])."""

    def __init__(
        self, port, rate_hz=100.0, max_s=60.0, amp=0.05, period_s=10.0, seq0=0, pitch_amp=0.0
    ):
        super().__init__(daemon=True)
        self.addr = ("127.0.0.1", port)
        self.period = 1.0 / rate_hz
        self.max_s = max_s
        self.amp = amp
        self.pitch_amp = pitch_amp
        self.w = 2 * math.pi / period_s
        self.paused = threading.Event()
        self.extra: list[bytes] = []
        self.sent = 0
        self.seq = seq0
        self.log: list[float] = []
        self._halt = threading.Event()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.local = self.sock.getsockname()

    def pose(self, t):
        """Roll ``amp sin(w t)`` and pitch ``pitch_amp cos(w t)`` [rad], at rest otherwise:
        specific force of gravity, the body rates of the Euler rates (small angles)."""
        wt = self.w * t
        roll, pitch = self.amp * math.sin(wt), self.pitch_amp * math.cos(wt)
        p, q = self.amp * self.w * math.cos(wt), -self.pitch_amp * self.w * math.sin(wt)
        cp = math.cos(pitch)
        f = (G * math.sin(pitch), -G * cp * math.sin(roll), -G * cp * math.cos(roll))
        return f, (p, q, 0.0), (roll, pitch, 0.0)

    def frame(self, t):
        f, w, e = self.pose(t)
        self.seq += 1
        return encode_motion(self.seq, int(t * 1e6), f, w, e)

    def run(self):
        t0 = time.monotonic()
        self.t0 = t0
        k = 0
        while not self._halt.is_set() and time.monotonic() - t0 < self.max_s:
            t = time.monotonic() - t0
            if not self.paused.is_set():
                self.sock.sendto(self.frame(t), self.addr)
                self.sent += 1
                self.log.append(time.monotonic())
            while self.extra:
                self.sock.sendto(self.extra.pop(0), self.addr)
            k += 1
            time.sleep(max(0.0, t0 + k * self.period - time.monotonic()))

    def stop(self):
        self._halt.set()
        if self.is_alive():
            self.join(5)
        self.sock.close()


class JsonSender(Sender):
    """The same roll as JSON lines, with ``t`` (the sender's clock [s]) and optionally seq."""

    def __init__(self, port, with_seq=False, **kw):
        super().__init__(port, **kw)
        self.with_seq = with_seq

    def frame(self, t):
        f, w, e = self.pose(t)
        obj = {"t": round(t, 6), "f": list(f), "omega": list(w), "euler": list(e)}
        if self.with_seq:
            self.seq += 1
            obj["seq"] = self.seq
        return (json.dumps(obj) + "\n").encode()


def flood(port, datagrams, rate_hz, seconds, halt=None, sock=None):
    """Send ``datagrams`` (cycled) at ``rate_hz`` for ``seconds`` from a fresh socket (or
    from ``sock``, which is left open), in bursts of 1 ms; returns the number sent."""
    own = sock is None
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM) if own else sock
    if own:
        s.bind(("127.0.0.1", 0))
    t0 = time.monotonic()
    n = 0
    try:
        while time.monotonic() - t0 < seconds and not (halt is not None and halt.is_set()):
            due = int((time.monotonic() - t0) * rate_hz)
            while n < due:
                try:
                    s.sendto(datagrams[n % len(datagrams)], ("127.0.0.1", port))
                except OSError:
                    pass
                n += 1
            time.sleep(0.001)
    finally:
        if own:
            s.close()
    return n
