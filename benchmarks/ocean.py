"""Cost of the FFT ocean against numpy's inverse real FFT of the same size, as one JSON object.

Run: python benchmarks/ocean.py [--n 256] [--reps 400] [--points 64]

The reference (``numpy.fft.irfft2`` of an n x n field) is timed interleaved with each measured
call, so a load change on a shared machine hits both alike; medians and 90th percentiles in
milliseconds, and the ratio of each median to the reference median of the same block.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from seacue.ship import OceanSurface


def ocean_timings(n: int = 256, reps: int = 400, points: int = 64) -> dict[str, object]:
    """The measurements, as a dict (also used by ``benchmarks/ship.py``)."""
    args = argparse.Namespace(n=n, reps=reps, points=points)
    ocean = OceanSurface.from_sea_state(3.0, 10.0, heading_deg=30.0, n=n, size=2000.0, seed=1)
    rng = np.random.default_rng(2)
    spec = rng.standard_normal((n, n // 2 + 1)) + 1j * rng.standard_normal((n, n // 2 + 1))
    x, y = rng.uniform(-5000.0, 5000.0, (2, args.points))
    reference = lambda: np.fft.irfft2(spec, s=(n, n))  # noqa: E731
    cases = {
        "height": ocean.height,
        "height_slopes_choppy": lambda t: ocean.frame(t, slopes=True, choppy=True),
        "sample_fft": lambda t: ocean.sample(t, x, y),
        # Last: its BLAS threads keep spinning after each call and slow what follows.
        "sample_direct": lambda t: ocean.sample(t, x, y, method="direct"),
    }
    res: dict[str, object] = {
        "n": n,
        "reps": args.reps,
        "sample_points": args.points,
        "cpu_count": os.cpu_count(),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "note": "shared machine: absolute times are noisy; each case is timed interleaved "
        "with the numpy_irfft2 reference and its ratio is to that block's reference median",
    }
    refs = []
    for name, fn in cases.items():
        for i in range(10):  # warm-up (plan caches, page faults)
            reference()
            fn(0.1 * i)
        ref_t = np.empty(args.reps)
        case_t = np.empty(args.reps)
        for i in range(args.reps):
            t0 = time.perf_counter_ns()
            reference()
            t1 = time.perf_counter_ns()
            fn(0.1 * i)
            t2 = time.perf_counter_ns()
            ref_t[i] = (t1 - t0) / 1e6
            case_t[i] = (t2 - t1) / 1e6
        ref = float(np.median(ref_t))
        refs.append(ref)
        med = float(np.median(case_t))
        res[name] = {
            "median_ms": round(med, 4),
            "p90_ms": round(float(np.percentile(case_t, 90)), 4),
            "reference_median_ms": round(ref, 4),
            "ratio_to_numpy_irfft2": round(med / ref, 2),
        }
    res["numpy_irfft2_median_ms"] = round(float(np.median(refs)), 4)
    res["targets_ms"] = {"height": 1.5, "height_slopes_choppy": 5.0}
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=256, help="grid points per side (default 256)")
    ap.add_argument("--reps", type=int, default=400, help="timed repetitions (default 400)")
    ap.add_argument("--points", type=int, default=64, help="points for sample() (default 64)")
    args = ap.parse_args()
    print(json.dumps(ocean_timings(args.n, args.reps, args.points), indent=2))


if __name__ == "__main__":
    main()
