"""Real-time service benchmark, as one JSON object.

1. ``compute``: per-tick compute time of the built-in ship source (the ``seaway`` scenario,
   compiled) with the default classical washout as the service runs it (compiled,
   ``washout_compiled``; the Python class is timed beside it,
   ``source_and_python_washout_us``), and of a whole service tick (source, washout,
   limits, inverse kinematics, rate limiter, rig session, codec, feedback decoding) with the
   network replaced by an in-process stand-in that answers each command at once, over
   ``--ticks`` ticks: median and 99th percentile [us].
2. ``runs``: ``seacue``'s service loop for ``--seconds`` at 100, 250 and 500 Hz against a
   ``seacue mock-rig`` process over loopback UDP: wake-up latency (actual wake minus due
   time) and period jitter (actual period minus nominal) p50 / p99 / max [ms], deadline
   misses and their share, and the tick compute p50 / p99 [us].

3. ``flood`` (``--flood`` adds it, ``--flood-only`` runs only it): the service at
   ``--flood-rate-hz`` (500 Hz) with a UDP source fed by a legitimate sender at 100 Hz
   (vehicle-motion input v1, in sequence), against a mock rig; once the cue is fully in, three
   equal windows of ``--flood-seconds`` / 3 each: no flood, a junk flood (bad-CRC datagrams)
   and a valid-looking flood (well-formed JSON lines without seq, and v1 datagrams with an old
   seq, from another peer), each at ``--flood-datagrams-hz`` from another process. Per window:
   ticks, slots (ticks due), deadline misses and their share, the share of the slots skipped
   after late ticks, and the share of the legitimate samples that got through (the
   samples the service's input receiver accepted whose time stamp is the sender's).

4. ``runs_mpc`` (``--mpc`` adds it, ``--mpc-only`` runs only it): the service at 100 Hz with
   the model-predictive washout (``[washout] algorithm = "mpc"``), the ship source, without
   and with the wave preview (``[washout.mpc] preview``), for ``--seconds`` against a mock
   rig: as ``runs``, with the MPC's solver counters and solve time p50 / p99 / max (the
   summary's ``washout``), on the default rig (``--mpc-max-velocity`` sets another ``[rig]
   max_velocity`` [m/s]). The mock rig's servo (20 ms behind commands 10 ms apart) flags
   actuators commanded faster than about 0.27 m/s; the MPC keeps its actuator speeds within
   ``actuator_speed_use_max`` (0.5) of ``max_velocity``.

Goals (issue 6): compute p99 under 200 us with the classical washout; at 500 Hz, period
jitter p99 under 0.5 ms and deadline misses under 0.1 %. The machine may be shared: the load
average is reported with the figures.

Run: python benchmarks/service.py [--seconds S] [--ticks N] [--rates 100,250,500] [--realtime]
[--mpc | --mpc-only] [--mpc-max-velocity M_S] [--flood | --flood-only] [--flood-seconds S]
[--flood-rate-hz HZ] [--flood-datagrams-hz N]

With ``--realtime`` each rate runs a second time the way a rig installation would set it up:
the service pinned to CPU 0 under ``SCHED_FIFO`` (``service.realtime_priority``,
``service.cpu``) and the mock rig pinned to CPU 1.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import socket
import struct
import subprocess
import sys
import threading
import time
import zlib
from dataclasses import replace

import numpy as np

from seacue.cueing import ClassicalWashout, MPCParams
from seacue.cueing.compiled import compiled_washout
from seacue.link.native import Fault, Feedback, RigState, encode_feedback
from seacue.link.session import Phase
from seacue.platform import StewartGeometry
from seacue.rigsim.process import MockRigProcess
from seacue.service.config import ServiceConfig
from seacue.service.motioninput import encode_motion
from seacue.service.runner import ServiceRunner
from seacue.service.sources import ShipSource
from seacue.ship.simulation import scenario_preset

GEOM = StewartGeometry.default()


class _EchoRig:
    """An in-process stand-in for a native rig that costs next to nothing: it answers every
    command with an ENGAGED feedback that acknowledges its seq and reports the commanded
    lengths as measured (a rig that follows exactly, so the following-error check is quiet;
    the tick is timed without a rig simulation or a network)."""

    def __init__(self) -> None:
        self.inbox: list[bytes] = []
        self.t_us = 0

    def send(self, data: bytes) -> None:
        seq = struct.unpack_from("<I", data, 4)[0]
        lengths = struct.unpack_from("<6f", data, 20)
        self.t_us += 1000
        self.inbox.append(
            encode_feedback(Feedback(seq, self.t_us, RigState.ENGAGED, Fault.NONE, 0, lengths))
        )

    def receive(self, max_messages: int = 64) -> list[bytes]:
        out, self.inbox = self.inbox, []
        return out

    def close(self) -> None:
        pass


def _pct(a: np.ndarray) -> dict[str, float]:
    return {
        "p50": float(np.percentile(a, 50)),
        "p99": float(np.percentile(a, 99)),
        "max": float(a.max()),
    }


def compute(ticks: int) -> dict[str, object]:
    dt = 0.01
    src = ShipSource(scenario_preset("seaway"), dt)
    src.start(0.0)
    # The washout as the service runs it (compiled where a C compiler is available) and the
    # Python class beside it, interleaved in the same run.
    py = ClassicalWashout(None, dt)
    wo = compiled_washout(ClassicalWashout(None, dt)) or py
    for _ in range(200):
        f, w, e = src.read(0.0)
        wo.step(f, w, e)
        py.step(f, w, e)
    t_sw = np.empty(ticks)
    t_py = np.empty(ticks)
    for i in range(ticks):
        t0 = time.perf_counter_ns()
        f, w, e = src.read(0.0)
        wo.step(f, w, e)
        t_sw[i] = (time.perf_counter_ns() - t0) / 1e3
        t0 = time.perf_counter_ns()
        f, w, e = src.read(0.0)
        py.step(f, w, e)
        t_py[i] = (time.perf_counter_ns() - t0) / 1e3
    # A whole tick with the rig session running (network replaced by an in-process rig).
    with ServiceRunner(ServiceConfig(), transport=_EchoRig()) as runner:
        runner.session.request_engage()
        k = 0
        while runner.session.phase is not Phase.RUNNING and k < 10_000:
            runner.tick(k * dt, k * dt)
            k += 1
        for _ in range(int(6.0 / dt)):  # through the 5 s soft start
            runner.tick(k * dt, k * dt)
            k += 1
        t_tick = np.empty(ticks)
        for i in range(ticks):
            t0 = time.perf_counter_ns()
            runner.tick(k * dt, k * dt)
            t_tick[i] = (time.perf_counter_ns() - t0) / 1e3
            k += 1
    return {
        "ticks": ticks,
        "source_and_washout_us": _pct(t_sw),
        "washout_compiled": wo is not py,
        "source_and_python_washout_us": _pct(t_py),
        "whole_tick_no_network_us": _pct(t_tick),
        "cue_gain_during_timing": runner.cue_gain,
        "goal_p99_us": 200.0,
    }


def run_at(
    rate_hz: float,
    seconds: float,
    realtime: bool,
    washout: str = "classical",
    max_velocity: float | None = None,
) -> dict[str, object]:
    """One run against a mock rig process; ``washout``: ``"classical"`` (the default set),
    ``"mpc"`` or ``"mpc-preview"``; ``max_velocity``: the service's ``[rig]`` one [m/s]."""
    with MockRigProcess() as rig:
        base = ServiceConfig()
        cfg = replace(
            base,
            rate_hz=rate_hz,
            duration_s=seconds,
            status_interval_s=0.0,
            link=replace(base.link, url=f"udp://127.0.0.1:{rig.port}"),
            realtime_priority=50 if realtime else 0,
            cpu=0 if realtime else -1,
        )
        if washout != "classical":
            cfg = replace(
                cfg,
                washout_algorithm="mpc",
                washout_mpc=MPCParams(preview=washout == "mpc-preview"),
            )
        if max_velocity is not None:
            cfg = replace(cfg, geometry=replace(cfg.geometry, max_velocity=max_velocity))
        if realtime and hasattr(os, "sched_setaffinity") and (os.cpu_count() or 1) > 1:
            os.sched_setaffinity(rig.proc.pid, {1})  # the mock rig on the other core
        with ServiceRunner(cfg) as runner:
            res = runner.run()
        sched = runner.scheduler
        late = sched.wake_latencies_s() * 1e3  # ms
        period = np.diff(late)  # actual period minus nominal [ms]
        rig.stop()
    t = res["timing"]
    out: dict[str, object] = {
        "rate_hz": rate_hz,
        "ticks": res["ticks"],
        "deadline_misses": res["deadline_misses"],
        "miss_share": res["deadline_misses"] / max(1, res["ticks"]),
        "wake_latency_ms": _pct(late),
        "period_jitter_ms": _pct(np.abs(period)),
        "compute_us": {"p50": t["compute_p50_us"], "p99": t["compute_p99_us"]},
        "rig_final_state": res["rig_final_state"],
        "held_unsafe": res["held_unsafe"],
        "scheduling": res["scheduling"],
    }
    if washout != "classical":
        out["washout"] = washout
        out["rig_max_velocity"] = cfg.geometry.max_velocity
        out["stop_reason"] = res["stop_reason"]
        out["session_error"] = res["session_error"]
        out["rate_limited_ticks"] = res["rate_limited_ticks"]
        out["max_stroke_use"] = res["max_stroke_use"]
        out["solver"] = res["washout"]["solver"]
        out["preview"] = res["washout"]["preview"]
    return out


class _Legit(threading.Thread):
    """The legitimate simulator: v1 datagrams at ``rate_hz``, in sequence, a slow roll; the
    sample's time stamp (``t_us``) identifies it. Records ``(send time, t_us)``."""

    def __init__(self, port: int, rate_hz: float = 100.0, max_s: float = 120.0) -> None:
        super().__init__(daemon=True)
        self.addr = ("127.0.0.1", port)
        self.period = 1.0 / rate_hz
        self.max_s = max_s
        self.halt = threading.Event()
        self.sent: list[tuple[float, int]] = []
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))

    def run(self) -> None:
        t0 = time.monotonic()
        k = 0
        while not self.halt.is_set() and time.monotonic() - t0 < self.max_s:
            t = time.monotonic() - t0
            roll = 0.05 * math.sin(0.6 * t)
            t_us = (k + 1) * 10_000 + 7  # (never the flood's time stamp, 3)
            f = (0.0, -9.80665 * math.sin(roll), -9.80665 * math.cos(roll))
            data = encode_motion(k + 1, t_us, f, (0.03 * math.cos(0.6 * t), 0, 0), (roll, 0, 0))
            self.sock.sendto(data, self.addr)
            self.sent.append((time.monotonic(), t_us))
            k += 1
            time.sleep(max(0.0, t0 + k * self.period - time.monotonic()))
        self.sock.close()


def _junk() -> list[bytes]:
    d = bytearray(encode_motion(1, 0, (0, 0, -9.8), (0, 0, 0), (0, 0, 0)))
    d[-1] ^= 0xFF  # bad CRC
    return [bytes(d)]


def _valid_looking() -> list[bytes]:
    line = b'{"f": [0.5, 0.0, -9.8], "omega": [0.0, 0.0, 0.0], "euler": [0.1, 0.0, 0.0]}\n'
    body = struct.pack("<4sIQ9f", b"SQM1", 1, 3, 0.5, 0.0, -9.8, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0)
    return [line, body + struct.pack("<I", zlib.crc32(body))]  # old seq 1


#: The flooder, run as its own process (in this one it would compete with the service loop for
#: the interpreter): argv = port, datagrams per second, seconds, hex datagrams...
_FLOODER = """
import socket, sys, time
port, rate, seconds = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
data = [bytes.fromhex(h) for h in sys.argv[4:]]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.1", 0))
t0 = time.monotonic()
n = 0
while time.monotonic() - t0 < seconds:
    due = int((time.monotonic() - t0) * rate)
    while n < due:
        try:
            s.sendto(data[n % len(data)], ("127.0.0.1", port))
        except OSError:
            pass
        n += 1
    time.sleep(0.0005)
print(n)
"""


def _flood(port: int, datagrams: list[bytes], rate: float, seconds: float) -> int:
    """Flood ``port`` from another process; returns the number of datagrams sent."""
    out = subprocess.run(
        [sys.executable, "-c", _FLOODER, str(port), str(rate), str(seconds)]
        + [d.hex() for d in datagrams],
        capture_output=True,
        text=True,
        timeout=seconds + 30.0,
        check=True,
    )
    return int(out.stdout.strip() or 0)


def flood_run(rate_hz: float, seconds: float, datagrams_hz: float) -> dict[str, object]:
    """The flood case (module docstring, 3.)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        src_port = s.getsockname()[1]
    with MockRigProcess(["--ramp-speed", "0.5"]) as rig:
        base = ServiceConfig()
        cfg = replace(
            base,
            rate_hz=rate_hz,
            duration_s=0.0,
            status_interval_s=0.0,
            source=replace(
                base.source, kind="udp", listen=("127.0.0.1", src_port), resample="hold"
            ),
            link=replace(base.link, url=f"udp://127.0.0.1:{rig.port}"),
            engage=replace(base.engage, soft_start_s=1.0, park_fade_s=0.5),
        )
        runner = ServiceRunner(cfg)
        accepted: list[int] = []
        src = runner.source
        receiver = getattr(src, "receiver", None)
        if receiver is not None:  # count the legitimate samples the receiver admitted
            admit = receiver.admit  # (the source decodes, then admits: the last check)

            def _admit(msg: object, *a: object, **kw: object) -> object:
                out = admit(msg, *a, **kw)
                if out is not None and getattr(out, "t_us", None) is not None:
                    accepted.append(int(out.t_us))
                return out

            receiver.admit = _admit  # type: ignore[method-assign]
        legit = _Legit(src_port)
        windows: list[dict[str, object]] = []

        def drive() -> None:
            t_end = time.monotonic() + 60.0
            while time.monotonic() < t_end and not (
                runner.session.phase is Phase.RUNNING and runner.cue_gain >= 1.0
            ):
                time.sleep(0.05)
            span = seconds / 3.0
            for name, data in (
                ("none", None),
                ("junk", _junk()),
                ("valid_looking", _valid_looking()),
            ):
                sched = runner.scheduler
                t0, k0, m0 = time.monotonic(), sched.ticks, sched.deadline_misses
                n = _flood(src_port, data, datagrams_hz, span) if data else 0
                if not data:
                    time.sleep(span)
                windows.append(
                    {
                        "flood": name,
                        "t": (t0, time.monotonic()),
                        "datagrams": n,
                        "ticks": sched.ticks - k0,
                        "slots": round((time.monotonic() - t0) * rate_hz),
                        "deadline_misses": sched.deadline_misses - m0,
                    }
                )
            runner.request_stop("end of the flood case")

        legit.start()
        driver = threading.Thread(target=drive, daemon=True)
        driver.start()
        try:
            with runner:
                res = runner.run()
        finally:
            legit.halt.set()
            legit.join(5)
            driver.join(5)
        rig.stop()
    got = set(accepted)
    out_windows = []
    for w in windows:
        t0, t1 = w.pop("t")  # type: ignore[misc]
        mine = [tu for ts, tu in legit.sent if t0 <= ts < t1 - 0.05]  # (in flight at the end)
        through = sum(1 for tu in mine if tu in got)
        ticks = int(w["ticks"])  # type: ignore[arg-type]
        out_windows.append(
            {
                **w,
                "flood_rate_hz": round(int(w["datagrams"]) / (t1 - t0), 1),  # type: ignore[arg-type]
                "miss_share": int(w["deadline_misses"]) / max(1, ticks),  # type: ignore[arg-type]
                "slots_skipped_share": 1.0 - ticks / max(1, int(w["slots"])),  # type: ignore[arg-type]
                "legit_sent": len(mine),
                "legit_through": through,
                "legit_share": through / max(1, len(mine)),
            }
        )
    return {
        "rate_hz": rate_hz,
        "legit_rate_hz": 100.0,
        "counted_by": "input receiver" if receiver is not None else "nothing (no receiver)",
        "windows": out_windows,
        "rig_final_state": res["rig_final_state"],
        "exit_code": res["exit_code"],
        "source": res["source"],
        "input_rejected": res.get("input_rejected"),
        "deadline_misses_total": res["deadline_misses"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="length of each run [s]")
    ap.add_argument("--ticks", type=int, default=5000, help="ticks for the compute timing")
    ap.add_argument("--rates", default="100,250,500", help="comma-separated rates [Hz]")
    ap.add_argument(
        "--realtime",
        action="store_true",
        help="also run each rate pinned to CPU 0 under SCHED_FIFO 50, the mock rig on "
        "CPU 1 (needs the right to set real-time priority)",
    )
    ap.add_argument("--mpc", action="store_true", help="also run the MPC cases at 100 Hz")
    ap.add_argument("--mpc-only", action="store_true", help="run only the MPC cases")
    ap.add_argument(
        "--mpc-max-velocity",
        type=float,
        default=None,
        help="MPC cases: the service's [rig] max_velocity [m/s] (module notes)",
    )
    ap.add_argument("--flood", action="store_true", help="also run the input flood case")
    ap.add_argument("--flood-only", action="store_true", help="run only the input flood case")
    ap.add_argument(
        "--flood-seconds", type=float, default=20.0, help="flood case: three windows [s]"
    )
    ap.add_argument("--flood-rate-hz", type=float, default=500.0, help="flood case: service rate")
    ap.add_argument(
        "--flood-datagrams-hz",
        type=float,
        default=20_000.0,
        help="flood case: flood datagrams per second",
    )
    args = ap.parse_args()
    mpc = None
    if args.mpc or args.mpc_only:
        mpc = [
            run_at(100.0, args.seconds, False, case, args.mpc_max_velocity)
            for case in ("mpc", "mpc-preview")
        ]
    if args.mpc_only:
        out_m = {
            "cpu_count": os.cpu_count(),
            "load_average_1min_start": round(os.getloadavg()[0], 2),
            "runs_mpc": mpc,
            "goal_miss_share": 0.001,
            "load_average_1min_end": round(os.getloadavg()[0], 2),
        }
        print(json.dumps(out_m, indent=2))
        return
    if args.flood_only or args.flood:
        flood = flood_run(args.flood_rate_hz, args.flood_seconds, args.flood_datagrams_hz)
    if args.flood_only:
        out_f = {
            "cpu_count": os.cpu_count(),
            "load_average_1min_start": round(os.getloadavg()[0], 2),
            "flood": flood,
            "load_average_1min_end": round(os.getloadavg()[0], 2),
        }
        print(json.dumps(out_f, indent=2))
        return
    out: dict[str, object] = {
        "cpu_count": os.cpu_count(),
        "load_average_1min_start": round(os.getloadavg()[0], 2),
        "compute": compute(args.ticks),
        "runs": [run_at(float(r), args.seconds, False) for r in args.rates.split(",")],
        "runs_realtime": [run_at(float(r), args.seconds, True) for r in args.rates.split(",")]
        if args.realtime
        else None,
        "flood": flood if args.flood else None,
        "runs_mpc": mpc,
        "goals": {
            "compute_p99_us": 200.0,
            "jitter_p99_ms_at_500hz": 0.5,
            "miss_share_at_500hz": 0.001,
        },
        "load_average_1min_end": round(os.getloadavg()[0], 2),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
