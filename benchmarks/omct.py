"""The objective motion cueing test, full run, as JSON (one object on stdout).

Run: python benchmarks/omct.py [--config FILE] [--preset NAME | --set NAME] [--rate HZ]
     [--delay-ms MS] [--out DIR]

The ten OMCT tests at the twelve frequencies 10^(-1 + 0.2 k) rad/s and at the 8 frequencies
of the ship band (0.3-1.6 rad/s) through the whole chain (``seacue.tools.omct``: washout,
limit chain, transport delay, mock-rig actuators, forward kinematics), the same object as
``seacue omct --json``, plus ``wall_time_s`` and ``goal``: the default set's roll->roll at
the OMCT frequencies inside the ship band (0.398, 0.631, 1.0, 1.585 rad/s) against the goal
of gain 0.9-1.1 and phase within +-10 deg.

``--set`` runs a washout set of ``benchmarks/cueing.py`` through the same chain instead of the
config's washout: a classical preset (as ``--preset``), ``optimal`` (the LQ optimal washout),
``mpc`` or ``mpc-preview`` (the model-predictive washout without and with the known future as
its preview; at 100 Hz unless ``--rate`` says otherwise), by the OMCT setup's washout factory.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import importlib.util
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from seacue.tools.omct import STANDARD_OMEGA, WAVE_BAND, load_omct_setup, run_omct

#: The cueing goal on roll->roll inside the ship band: gain and phase bounds.
GOAL_GAIN = (0.9, 1.1)
GOAL_PHASE_DEG = 10.0


def goal(res: dict) -> dict:
    """roll->roll at the OMCT frequencies inside the wave band, against the goal."""
    lo, hi = WAVE_BAND
    points = [p for p in res["tests"]["roll->roll"] if lo <= p["omega_rad_s"] <= hi]
    ok = all(
        GOAL_GAIN[0] <= p["gain"] <= GOAL_GAIN[1] and abs(p["phase_deg"]) <= GOAL_PHASE_DEG
        for p in points
    )
    return {
        "test": "roll->roll",
        "gain_range": list(GOAL_GAIN),
        "phase_abs_max_deg": GOAL_PHASE_DEG,
        "points": points,
        "met": ok,
    }


def _cueing() -> Any:
    """The cueing benchmark beside this script (its washout sets)."""
    path = Path(__file__).resolve().with_name("cueing.py")
    spec = importlib.util.spec_from_file_location("seacue_bench_cueing", path)
    assert spec is not None and spec.loader is not None, path
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--config", metavar="FILE", help="service TOML (default: the defaults)")
    ap.add_argument("--preset", help="washout preset instead of the config's")
    ap.add_argument(
        "--set",
        dest="wset",
        metavar="NAME",
        help="a washout set of benchmarks/cueing.py instead of the config's (a preset, "
        "optimal, mpc, mpc-preview)",
    )
    ap.add_argument("--rate", type=float, metavar="HZ", help="tick rate (default the config's)")
    ap.add_argument("--delay-ms", type=float, metavar="MS", help="transport delay (one tick)")
    ap.add_argument("--out", metavar="DIR", help="also write the Bode PNGs here")
    args = ap.parse_args(argv)
    preset, cueing = args.preset, None
    if args.wset is not None:
        cueing = _cueing()
        if args.preset is not None or args.wset not in cueing.SETS:
            ap.error(f"--set: one of {', '.join(cueing.SETS)}, without --preset")
        if args.wset in cueing.CLASSICAL_PRESETS:
            preset, cueing = args.wset, None
    rate = args.rate
    if cueing is not None and rate is None:
        rate = cueing.omct_rate(args.wset, None)
    setup = load_omct_setup(args.config, preset, rate_hz=rate, delay_ms=args.delay_ms)
    if cueing is not None:
        factory = functools.partial(cueing.omct_washout, args.wset, setup.geometry)
        setup = dataclasses.replace(setup, washout=factory, preset=args.wset)
    t0 = time.perf_counter()
    res = run_omct(setup, STANDARD_OMEGA)
    res["wall_time_s"] = time.perf_counter() - t0
    res["goal"] = goal(res)
    if args.out:
        from seacue.tools.omctplots import plot_omct

        res["files"] = plot_omct(res, args.out)
    json.dump(res, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
