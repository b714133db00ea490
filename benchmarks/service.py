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

Goals (issue 6): compute p99 under 200 us with the classical washout; at 500 Hz, period
jitter p99 under 0.5 ms and deadline misses under 0.1 %. The machine may be shared: the load
average is reported with the figures.

Run: python benchmarks/service.py [--seconds S] [--ticks N] [--rates 100,250,500] [--realtime]

With ``--realtime`` each rate runs a second time the way a rig installation would set it up:
the service pinned to CPU 0 under ``SCHED_FIFO`` (``service.realtime_priority``,
``service.cpu``) and the mock rig pinned to CPU 1.
"""

from __future__ import annotations

import os
import sys

# Run as a script, this file's folder comes first on sys.path, and benchmarks/platform.py
# would then shadow the standard library's ``platform`` (which numpy imports): drop it.
if sys.path and os.path.abspath(sys.path[0]) == os.path.dirname(os.path.abspath(__file__)):
    sys.path.pop(0)

import argparse
import json
import struct
import time
from dataclasses import replace

import numpy as np

from seacue.cueing import ClassicalWashout
from seacue.cueing.washfast import compiled_washout
from seacue.platform import StewartGeometry
from seacue.platform.codec import Phase
from seacue.platform.mockproc import MockRigProcess
from seacue.platform.native import Fault, Feedback, RigState, encode_feedback
from seacue.service.config import ServiceConfig
from seacue.service.runner import ServiceRunner
from seacue.service.sources import ShipSource
from seacue.ship.simulation import scenario_preset

GEOM = StewartGeometry.default()


class _EchoRig:
    """An in-process stand-in for a native rig that costs next to nothing: it answers every
    command with an ENGAGED feedback that acknowledges its seq (so the tick is timed without
    a rig simulation or a network)."""

    def __init__(self) -> None:
        self.inbox: list[bytes] = []
        self.t_us = 0
        self.lengths = tuple(GEOM.home_lengths.tolist())

    def send(self, data: bytes) -> None:
        seq = struct.unpack_from("<I", data, 4)[0]
        self.t_us += 1000
        self.inbox.append(
            encode_feedback(Feedback(seq, self.t_us, RigState.ENGAGED, Fault.NONE, 0, self.lengths))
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
    runner = ServiceRunner(ServiceConfig(), transport=_EchoRig())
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
        "cue_gain_during_timing": runner._fade.gain,
        "goal_p99_us": 200.0,
    }


def run_at(rate_hz: float, seconds: float, realtime: bool) -> dict[str, object]:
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
        if realtime and hasattr(os, "sched_setaffinity") and (os.cpu_count() or 1) > 1:
            os.sched_setaffinity(rig.proc.pid, {1})  # the mock rig on the other core
        runner = ServiceRunner(cfg)
        try:
            res = runner.run()
        finally:
            runner.transport.close()
        sched = runner.scheduler
        n = min(sched.ticks, sched._jitter.size)
        late = sched._jitter[:n] * 1e3  # ms
        period = np.diff(late)  # actual period minus nominal [ms]
        rig.stop()
    t = res["timing"]
    return {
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
    args = ap.parse_args()
    out: dict[str, object] = {
        "cpu_count": os.cpu_count(),
        "load_average_1min_start": round(os.getloadavg()[0], 2),
        "compute": compute(args.ticks),
        "runs": [run_at(float(r), args.seconds, False) for r in args.rates.split(",")],
        "runs_realtime": [run_at(float(r), args.seconds, True) for r in args.rates.split(",")]
        if args.realtime
        else None,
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
