"""Solve time of the model-predictive washout per sample, and how it splits.

Run: python benchmarks/mpc.py [--case NAME] [--duration S] [--rate HZ] [--horizon S]
[--out FILE]

Steps :class:`seacue.cueing.mpc.MPCWashout` (its defaults, the default rig) sample by sample
over a cueing-benchmark case (default the rough beam sea on the bulk carrier, the hardest on
the constraints) at 100 Hz, with the reference held and with the known future as preview, and
reports per sample, in milliseconds, the median, p99 and largest of

- ``step``: the whole :meth:`~seacue.cueing.mpc.MPCWashout.step` (the classical fallback run
  alongside, the reference, the linearised length constraints, the QP and the bookkeeping);
- ``solve``: the optimisation (reference + linearisation + QP), what the time budget bounds;
- ``qp``: the QP solver's call alone (CasADi's ``qpsol`` with qpOASES);
- ``model``: ``solve - qp``, the prediction model's evaluation (the vehicle reference over the
  horizon, the length Jacobians at the constrained nodes);

the problem's size (intervals, variables, constraint rows), the fallbacks, and the goal of the
cueing work: p99 of ``step`` under 5 ms on a 2-core machine so that 100 Hz runs in real time.
The first 100 samples (warm-up: the first solves build the active set) are left out. Times
are wall-clock on a shared machine: compare runs made together.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.motion import VehicleMotion
from seacue.tools.cases import case_motion, cueing_cases

GOAL_P99_MS = 5.0
WARMUP = 100


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="bulk-160/rough/beam", help="a cueing-benchmark case")
    ap.add_argument("--duration", type=float, default=60.0, help="seconds of the case [s]")
    ap.add_argument("--rate", type=float, default=100.0, help="sample rate [Hz]")
    ap.add_argument("--horizon", type=float, default=None, help="horizon_s (default: MPCParams)")
    ap.add_argument("--out", type=Path, default=None, help="write the JSON here too")
    a = ap.parse_args(argv)
    if not 1.0 <= a.duration <= 600.0:
        ap.error("--duration must be within 1-600 s")
    if not 10.0 <= a.rate <= 1000.0:
        ap.error("--rate must be within 10-1000 Hz")
    return a


def _stats(ms: np.ndarray) -> dict[str, float]:
    return {
        "median": round(float(np.median(ms)), 4),
        "p99": round(float(np.percentile(ms, 99)), 4),
        "max": round(float(np.max(ms)), 4),
    }


def time_run(motion: VehicleMotion, params: MPCParams, dt: float, preview: bool) -> dict[str, Any]:
    """Step the washout over ``motion``; the timing figures (module notes)."""
    wo = MPCWashout(params, dt)
    n = len(motion)
    f, w, e, t = motion.f_body, motion.omega_body, motion.euler, motion.t
    steps = np.empty(n)
    for i in range(n):
        prev = None
        if preview:
            sl = slice(i, min(n, i + int(wo.horizon_s / dt) + 2))
            prev = VehicleMotion(t[sl] - t[i], f[sl], w[sl], e[sl])
        t0 = time.perf_counter()
        wo.step(f[i], w[i], e[i], preview=prev)
        steps[i] = time.perf_counter() - t0
    solve = np.asarray(wo.stats["solve_s"])[WARMUP:] * 1e3
    qp = np.asarray(wo.stats["qp_s"])[WARMUP:] * 1e3
    m = min(solve.size, qp.size)
    return {
        "preview": preview,
        "samples": n - WARMUP,
        "step_ms": _stats(steps[WARMUP:] * 1e3),
        "solve_ms": _stats(solve),
        "qp_ms": _stats(qp),
        "model_ms": _stats(solve[:m] - qp[:m]),
        "fallbacks": wo.stats["fallbacks"],
        "overruns": wo.stats["overruns"],
        "failures": wo.stats["failures"],
        "goal_p99_met": bool(np.percentile(steps[WARMUP:] * 1e3, 99) < GOAL_P99_MS),
    }


def main(argv: list[str] | None = None) -> dict[str, Any]:
    a = parse_args(argv)
    case = next((c for c in cueing_cases("all") if c.name == a.case), None)
    if case is None:
        names = ", ".join(c.name for c in cueing_cases("all"))
        raise SystemExit(f"unknown case {a.case!r}; valid: {names}")
    dt = 1.0 / a.rate
    motion = case_motion(case, a.rate, a.duration)
    base = MPCParams() if a.horizon is None else MPCParams(horizon_s=a.horizon)
    params = MPCParams.from_dict({"time_budget_s": 10.0}, base=base)  # time every solve
    probe = MPCWashout(params, dt)
    n_rows = int(probe._lbg.size)  # the QP's constraint rows (both sides of each bound)
    out: dict[str, Any] = {
        "case": a.case,
        "rate_hz": a.rate,
        "duration_s": a.duration,
        "cpus": os.cpu_count(),
        "horizon_s": round(probe.horizon_s, 4),
        "intervals": probe.model.n,
        "variables": int(probe._nv + 1),
        "constraint_rows": n_rows,
        "goal_p99_ms": GOAL_P99_MS,
        "runs": [time_run(motion, params, dt, pv) for pv in (False, True)],
    }
    text = json.dumps(out, indent=2)
    print(text)
    if a.out is not None:
        a.out.write_text(text + "\n")
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
