"""Wave preview benchmark: what a source's ``predict(horizon_s, dt)`` costs per tick.

Run: python benchmarks/preview.py [--ticks N] [--horizon S] [--rate HZ] [--out FILE]

Prints one JSON object:

- ``ship``: the built-in ship source on the service's default scenario (``seaway``: the
  6-DOF bulk carrier in a 64-component sea with wind, current and the heading autopilot) at
  ``--rate`` (default 100 Hz), one ``read`` and one ``predict(horizon, 1 / rate)`` per tick
  as the MPC asks, over ``--ticks`` ticks: the cost of a call (median, p99, max) [us], the
  first call (the whole horizon run ahead), the steps run ahead per call (about one: the
  run-ahead buffer is kept and extended), the cost of one simulator step and of one ``read``
  for comparison, and the same call with the buffer dropped before each call
  (``no_buffer``: every call runs the whole horizon, over fewer ticks) to show what keeping
  it saves. ``packaging_us`` is the part of a call spent building the ``VehicleMotion``
  (its validation), measured alone.
- ``replay``: a replay of a 60 s recording at the same rate and horizon: the cost of a call.

Timings are wall-clock on a possibly shared machine: read the medians. The run takes a few
seconds (bounded: at most 20,000 ticks).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import Any

import numpy as np

TICKS_MAX = 20_000


def _summary(seconds: list[float]) -> dict[str, float]:
    us = np.asarray(seconds) * 1e6
    return {
        "median_us": round(float(np.median(us)), 1),
        "p99_us": round(float(np.percentile(us, 99)), 1),
        "max_us": round(float(np.max(us)), 1),
        "n": int(us.size),
    }


def ship_section(ticks: int, horizon: float, rate: float) -> dict[str, Any]:
    from seacue.service.sources import ShipSource, _as_motion, predict_nodes
    from seacue.ship.simulation import scenario_preset

    dt = 1.0 / rate
    t0 = time.perf_counter()
    src = ShipSource(scenario_preset("seaway"), dt)
    build_s = time.perf_counter() - t0
    src.start(0.0)
    src.read(0.0)
    la = src.lookahead
    t0 = time.perf_counter()
    src.predict(horizon, dt)
    first_s = time.perf_counter() - t0
    steps0 = la.steps
    reads, calls = [], []
    for k in range(ticks):
        a = time.perf_counter()
        src.read(k * dt)
        b = time.perf_counter()
        m = src.predict(horizon, dt)
        calls.append(time.perf_counter() - b)
        reads.append(b - a)
        assert m is not None
    per_call = (la.steps - steps0) / ticks
    restarts = la.restarts
    # The simulator step alone, on a second source (not to disturb the first's buffer).
    other = ShipSource(scenario_preset("seaway"), dt)
    other.start(0.0)
    steps = []
    for _ in range(min(ticks, 2000)):
        a = time.perf_counter()
        other.sim.step()
        steps.append(time.perf_counter() - a)
    # Without the buffer: every call runs the whole horizon ahead.
    bare = []
    for k in range(max(ticks // 20, 20)):
        src.read(k * dt)
        la.clear()
        a = time.perf_counter()
        src.predict(horizon, dt)
        bare.append(time.perf_counter() - a)
    t = predict_nodes(horizon, dt)
    rows = np.zeros((t.size, 9))
    rows[:, 2] = -9.81
    pack = []
    for _ in range(min(ticks, 2000)):
        a = time.perf_counter()
        _as_motion(t, rows)
        pack.append(time.perf_counter() - a)
    return {
        "scenario": "seaway",
        "rate_hz": rate,
        "horizon_s": horizon,
        "nodes": int(t.size),
        "build_s": round(build_s, 3),
        "first_call_ms": round(first_s * 1e3, 3),
        "predict": _summary(calls),
        "steps_per_call": round(per_call, 4),
        "restarts": restarts,
        "step": _summary(steps),
        "read": _summary(reads),
        "no_buffer": _summary(bare),
        "packaging_us": _summary(pack)["median_us"],
    }


def replay_section(ticks: int, horizon: float, rate: float) -> dict[str, Any]:
    from seacue.motion import VehicleMotion
    from seacue.service.sources import ReplaySource

    dt = 1.0 / rate
    t = np.arange(0.0, 60.0, dt)
    f = np.zeros((t.size, 3))
    f[:, 0] = 0.5 * np.sin(0.7 * t)
    f[:, 2] = -9.81
    w = np.zeros((t.size, 3))
    w[:, 0] = 0.05 * np.cos(0.9 * t)
    src = ReplaySource(VehicleMotion(t, f, w, np.zeros((t.size, 3))), loop=True)
    src.start(0.0)
    calls = []
    for k in range(ticks):
        src.read(k * dt)
        a = time.perf_counter()
        src.predict(horizon, dt)
        calls.append(time.perf_counter() - a)
    return {"rate_hz": rate, "horizon_s": horizon, "predict": _summary(calls)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ticks", type=int, default=3000, help="ticks per case (default 3000)")
    ap.add_argument("--horizon", type=float, default=2.0, help="preview horizon [s] (2)")
    ap.add_argument("--rate", type=float, default=100.0, help="tick rate [Hz] (100)")
    ap.add_argument("--out", help="also write the JSON to this file")
    args = ap.parse_args(argv)
    if not 1 <= args.ticks <= TICKS_MAX:
        ap.error(f"--ticks must be in 1..{TICKS_MAX}")
    if not (math.isfinite(args.rate) and 1.0 <= args.rate <= 1000.0):
        ap.error("--rate must be in [1, 1000] Hz")
    if not (math.isfinite(args.horizon) and 0.0 < args.horizon <= 10.0):
        ap.error("--horizon must be in (0, 10] s")
    t0 = time.perf_counter()
    out: dict[str, Any] = {
        "ship": ship_section(args.ticks, args.horizon, args.rate),
        "replay": replay_section(args.ticks, args.horizon, args.rate),
    }
    out["wall_s"] = round(time.perf_counter() - t0, 2)
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
