"""Washout presets on the cueing cases: perceived error, false and missing cues, peaks, goals.

Run: python benchmarks/cueing.py [--rates 100,500] [--sets ship,optimal,mpc] [--cases all]
[--duration S] [--quick] [--jobs N] [--out FILE] [--markdown]

The cases are those of :mod:`seacue.tools.cases`: the 160 m bulk carrier (``bulk-160``) and the
KVLCC2 tanker at full scale (``kvlcc2``), the 6-DOF ship model with its seakeeping response,
steering gear and heading autopilot, motion at the default bridge. Sea cases: the built-in sea
states calm, moderate and rough, each at three wave directions for the ship held on course
north by the autopilot (wave direction = the direction the waves travel toward: bow quarter
225 deg, beam 270 deg, stern quarter 300 deg), after the sea's ramp. Manoeuvres in calm water
at the service speed: a 35 deg turning circle, a 20/20 zig-zag, a speed change (propeller rate
to 50 % and back) and a heading change (+30 deg by the autopilot). 300 s each, time from 0.

Every sea case runs at every rate of ``--rates`` (default 100 and 500 Hz); the manoeuvres run at
the first rate listed only. Each runs through every washout set of ``--sets`` (default all), one
run on the same cases, metric and rig: the classical presets of
:data:`seacue.cueing.presets.CLASSICAL_PRESETS` (``ship``, ``ship-classical``, ``flight``; the
compiled washout where it builds, the same contract as
:class:`~seacue.cueing.classical.ClassicalWashout`), ``optimal`` (the LQ optimal washout,
:class:`~seacue.cueing.optimal.OptimalWashout` with the defaults of ``OptimalParams``), ``mpc``
(the model-predictive washout, ``seacue.cueing.mpc.MPCWashout`` with its defaults on the
benchmark's rig, the reference held constant over the horizon) and ``mpc-preview`` (the same
with the wave preview: ``run(..., preview=True)`` gives every step the series' own known
future). The two MPC sets run at 100 Hz only (:data:`COMPARE_RATE_HZ`): at other rates they are
skipped, listed under ``skipped`` and in the tables. Each set is evaluated by
:func:`seacue.tools.evaluate.evaluate_washout` on the default rig with the first 30 s skipped
(the washout's start-up).

Reported per case, rate and set, per axis ``f_x, f_y, f_z, roll_rate, pitch_rate, yaw_rate``
(the perception report of :func:`seacue.vestibular.perceived_error`, felt at its default head
point): ``nrmse`` (the report's perceived RMSE over the vehicle's perceived standard
deviation: 0 perfect, 1 as bad as no motion), ``rmse``, ``correlation``, ``lag_s``,
``phase_deg``, the disjoint time shares ``correct_share``, ``false_share``, ``missing_share``
and ``spurious_share``, ``vehicle_peak`` and ``platform_peak``; the platform's acceleration and
jerk, peak and rms (``platform_kinematics``), and the stroke use (``workspace``: its peak,
99th percentile and rms over time, and the samples with a length outside the stroke,
``outside_share`` and ``outside_samples``); for the MPC sets also ``stats``, its solver's
``solves``, ``fallbacks`` and solve time per tick ``solve_ms_median``, ``solve_ms_p99`` and
``solve_ms_max`` [ms].

``comparison`` is the side-by-side table of the sets at 100 Hz over the same cases
(``benchmarks/cueing_report.py``): per set the mean per axis of nRMSE, RMSE, correlation, lag
and phase, the mean perceived RMSE, the correct / false / missing / spurious shares, the peak and
rms stroke use, the peak acceleration, the constraint violations (cases with a length outside
the stroke) and the MPC's solver statistics; beside it the OMCT of each set
(``goals.omct_sets``).

``goals`` checks the goals of the cueing work on these results: (1) ``peaks``: every platform
peak (specific force deviation, angular velocity) at most the vehicle's peak plus the
perception threshold of the axis (Reid & Nahon 1985), the violations and the worst ratio;
(2) ``heave``: the heave (f_z) correlation on the moderate and rough seas per set (the least
over cases and rates) and the largest stroke use there; (3) ``false_cues``: the largest false
share per set over every case and axis (goal: under 1 %) and the largest missing share; (4)
``omct``: the default ``ship`` set's roll->roll gain and phase of the objective motion cueing
test (:mod:`seacue.tools.omct`, the whole chain at the first rate) at the standard frequencies
inside the ship band, 0.398, 0.631, 1.0 and 1.585 rad/s (goal: gain 0.9-1.1, phase within
+-10 deg); ``omct_sets``: the same roll->roll points for every set of the run (the classical
ones as the ship set, ``optimal`` and the MPC through the same chain by the OMCT setup's washout
factory; the MPC at 100 Hz, the others at the first rate), each with the verdict of the same
goal; (5) ``mpc``: the issue's goal on the MPC: "MPC cuts the mean perceived RMSE of the best
classical set by at least 25 % at no more stroke use and with no constraint violation; MPC with
preview at least 40 %". The mean perceived RMSE of a set is the mean over the cases at 100 Hz
and over the six axes of ``nrmse`` (``(1 / (6 N)) sum_cases sum_axes nrmse``, null axes left
out); the best classical set is the classical preset with the lowest; reported: each set's
mean, the reductions ``1 - mean_mpc / mean_best`` of ``mpc`` and ``mpc-preview``, their peak
stroke use against the best classical set's, their violations and the pass/fail flags (see
``benchmarks/cueing_report.py``).

Progress goes to stderr, one line per case, and at the end the side-by-side tables; the JSON
to stdout or ``--out``. ``--quick`` runs a short subset (two sea cases at every rate and two
manoeuvres, 60 s) for a smoke run; the OMCT points run in full even then (each point skips the
transient its washout's poles call for: about 130 s of the chain at 0.4 rad/s for the optimal
washout, and for a washout that gives no poles, the vestibular models' bound,
:mod:`seacue.tools.omctwashout`).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import functools
import importlib.util
import json
import logging
import math
import multiprocessing
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.compiled import compiled_washout
from seacue.cueing.optimal import OptimalWashout
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.platform import StewartGeometry
from seacue.platform.kinematics import inverse_kinematics
from seacue.platform.workspace import Workspace
from seacue.tools.cases import CASE_SETS, CueingCase, case_motion, cueing_cases
from seacue.tools.evaluate import evaluate_washout
from seacue.vestibular.thresholds import REID_NAHON_1985


def _sibling(name: str) -> Any:
    """A module beside this script (the benchmarks are scripts, not a package)."""
    path = Path(__file__).resolve().with_name(name)
    spec = importlib.util.spec_from_file_location(f"seacue_bench_{path.stem}", path)
    assert spec is not None and spec.loader is not None, path
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


_report = _sibling("cueing_report.py")
AXES: tuple[str, ...] = _report.AXES
#: Every set: the classical presets, ``optimal``, ``mpc`` and ``mpc-preview``.
SETS: tuple[str, ...] = _report.SETS
MPC_SETS: tuple[str, ...] = _report.MPC_SETS
#: The MPC sets run at this rate only [Hz].
COMPARE_RATE_HZ: float = _report.COMPARE_RATE_HZ
comparison = _report.comparison
mpc_goal = _report.mpc_goal
side_by_side = _report.side_by_side
summary = _report.summary
markdown = _report.markdown
_entries = _report.entries
SKIP_S = 30.0
DEFAULT_RATES = (100.0, 500.0)
QUICK_CASES = (
    "bulk-160/rough/beam",
    "kvlcc2/moderate/bow-quarter",
    "bulk-160/turning-35",
    "kvlcc2/zigzag-20",
)
QUICK_DURATION_S = 60.0
#: Per-axis entries taken from the perception report (absent ones are reported as null).
AXIS_KEYS = (
    "nrmse",
    "rmse",
    "correlation",
    "lag_s",
    "phase_deg",
    "coherence",
    "peak_omega_rad_s",
    "band_gain",
    "correct_share",
    "false_share",
    "missing_share",
    "spurious_share",
    "quiet_share",
    "vehicle_peak",
    "platform_peak",
    "vehicle_rms",
    "platform_rms",
)
KINEMATICS_KEYS = (
    "acceleration_peak",
    "acceleration_rms",
    "jerk_peak",
    "jerk_rms",
    "angular_acceleration_peak",
)
HEAVE_SEAS = ("moderate", "rough")
FALSE_SHARE_GOAL = 0.01

log = logging.getLogger("benchmarks.cueing")


def _rates(text: str) -> tuple[float, ...]:
    try:
        rates = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"rates must be numbers [Hz], got {text!r}") from None
    if not rates or not all(math.isfinite(r) and 1.0 <= r <= 2000.0 for r in rates):
        raise argparse.ArgumentTypeError(f"rates must be in [1, 2000] Hz, got {text!r}")
    return tuple(dict.fromkeys(rates))


def _sets(text: str) -> tuple[str, ...]:
    names = [v.strip() for v in text.split(",") if v.strip()]
    bad = [n for n in names if n not in SETS]
    if not names or bad:
        raise argparse.ArgumentTypeError(
            f"unknown set {', '.join(bad) or repr(text)}; valid: {', '.join(SETS)}"
        )
    return tuple(n for n in SETS if n in names)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    """The command line (see the module notes)."""
    ap = argparse.ArgumentParser(
        description=(__doc__ or "").split("\n\n")[0],
        epilog="Cases: seacue.tools.cases; goals and fields: the module docstring.",
    )
    ap.add_argument(
        "--rates",
        type=_rates,
        default=DEFAULT_RATES,
        help="washout and ship rates [Hz], comma-separated (default 100,500); the sea cases "
        "run at every rate, the manoeuvres at the first",
    )
    ap.add_argument(
        "--sets",
        type=_sets,
        default=SETS,
        help=f"washout sets, comma-separated (default all: {', '.join(SETS)}; the MPC sets "
        "at 100 Hz only)",
    )
    ap.add_argument("--cases", choices=CASE_SETS, default="all", help="case set (default all)")
    ap.add_argument(
        "--duration", type=float, default=None, help="seconds per case (default 300, quick 60)"
    )
    ap.add_argument(
        "--quick", action="store_true", help=f"a short subset: {', '.join(QUICK_CASES)}"
    )
    ap.add_argument(
        "--jobs", type=int, default=1, help="worker processes, one (case, rate) each (default 1)"
    )
    ap.add_argument("--out", type=Path, default=None, help="write the JSON here (default stdout)")
    ap.add_argument("--markdown", action="store_true", help="also print a Markdown summary")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error(f"--jobs must be >= 1, got {args.jobs}")
    if args.duration is None:
        args.duration = QUICK_DURATION_S if args.quick else 300.0
    if not (math.isfinite(args.duration) and args.duration > SKIP_S + 10.0):
        ap.error(f"--duration must be > {SKIP_S + 10.0:g} s (the first {SKIP_S:g} s are skipped)")
    return args


def selected_cases(which: str, quick: bool) -> tuple[CueingCase, ...]:
    """The cases of the run: ``which`` (seas, manoeuvres, all), the quick subset if asked."""
    cases = cueing_cases(which)
    return tuple(c for c in cases if c.name in QUICK_CASES) if quick else cases


def case_rates(case: CueingCase, rates: tuple[float, ...]) -> tuple[float, ...]:
    """Rates a case runs at: a sea case at every rate, a manoeuvre at the first."""
    return rates if case.kind == "sea" else rates[:1]


class _SteppedRun:
    """``run`` over a compiled washout step (until the compiled object has its own)."""

    def __init__(self, compiled: Any) -> None:
        self.compiled = compiled

    def run(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> np.ndarray:
        f, w = np.asarray(f_body, float), np.asarray(omega_body, float)
        e = None if euler is None else np.asarray(euler, float)
        self.compiled.reset()
        step = self.compiled.step
        out = np.empty((f.shape[0], 6))
        for k in range(f.shape[0]):
            out[k] = step(f[k], w[k], None if e is None else e[k])
        return out


class _PreviewRun:
    """``run`` with the wave preview: every step gets the series' own known future
    (``run(..., preview=True)``); everything else is the wrapped washout's."""

    uses_preview = True

    def __init__(self, washout: Any) -> None:
        self.washout = washout

    def __getattr__(self, name: str) -> Any:
        if name == "washout":  # not set yet (copying): no recursion
            raise AttributeError(name)
        return getattr(self.washout, name)

    def run(
        self, f_body: ArrayLike, omega_body: ArrayLike, euler: ArrayLike | None = None
    ) -> np.ndarray:
        return np.asarray(self.washout.run(f_body, omega_body, euler, preview=True))


#: The MPC's time budget offline [s] (see :func:`make_washout`).
OFFLINE_BUDGET_S = 1.0


def make_washout(name: str, dt: float, geometry: StewartGeometry | None = None) -> tuple[Any, str]:
    """The washout of set ``name`` (:data:`SETS`) at ``dt`` [s] with a ``run`` method, and which
    it is (``"compiled"``, ``"compiled-step"``, ``"python"`` or ``"mpc"``). ``geometry``: the
    rig the MPC constrains its actuator lengths to (None: its default)."""
    if name == "optimal":
        return OptimalWashout(None, dt), "python"
    if name in MPC_SETS:
        from seacue.cueing.mpc import MPCParams, MPCWashout

        # Offline, the cue is what is compared: no solve falls back for being late on a
        # shared machine (the real-time figures are benchmarks/mpc.py's and `seacue run`'s).
        mpc = MPCWashout(MPCParams(time_budget_s=OFFLINE_BUDGET_S), dt, geometry=geometry)
        return (mpc if name == "mpc" else _PreviewRun(mpc)), "mpc"
    if name not in CLASSICAL_PRESETS:
        raise ValueError(f"unknown set {name!r}; valid: {', '.join(SETS)}")
    ref = ClassicalWashout(CLASSICAL_PRESETS[name], dt)
    cw = compiled_washout(ClassicalWashout(CLASSICAL_PRESETS[name], dt))
    if cw is None:
        return ref, "python"
    if hasattr(cw, "run"):
        return cw, "compiled"
    return _SteppedRun(cw), "compiled-step"


def _r(v: Any, nd: int = 4) -> Any:
    if v is None:
        return None
    if isinstance(v, (list, tuple)):
        return [_r(x, nd) for x in v]
    x = float(v)
    return round(x, nd) if math.isfinite(x) else None


def summarise(report: dict[str, Any]) -> dict[str, Any]:
    """One evaluation (:func:`evaluate_washout`) as the benchmark's entry: per axis, the
    platform kinematics and the workspace."""
    per = report["perception"]
    pf, pw = per["specific_force"], per["angular_velocity"]
    axes: dict[str, dict[str, Any]] = {}
    for j, axis in enumerate(AXES):
        src, i = (pf, j) if j < 3 else (pw, j - 3)
        entry: dict[str, Any] = {}
        for key in AXIS_KEYS:
            vals = src.get(key)
            entry[key] = None if vals is None else vals[i]
        axes[axis] = {k: _r(v) for k, v in entry.items()}
    kin = per.get("platform_kinematics", {})
    ws = report["workspace"]
    return {
        "axes": axes,
        "platform_kinematics": {k: _r(kin.get(k)) for k in KINEMATICS_KEYS},
        "workspace": {
            "stroke_use": _r(ws["stroke_use"]),
            "stroke_use_p99": _r(ws["stroke_use_p99"]),
            "outside_share": _r(ws["outside_share"]),
        },
    }


def stroke_series(geometry: StewartGeometry, poses: ArrayLike) -> dict[str, Any]:
    """The per-sample stroke use of ``poses`` (n, 6): its rms over time and the samples with a
    length outside the stroke (stroke use above 1)."""
    use = np.asarray(Workspace(geometry).stroke_use(inverse_kinematics(geometry, poses)))
    return {
        "stroke_use_rms": _r(math.sqrt(float(np.mean(use**2)))),
        "outside_samples": int(np.count_nonzero(use > 1.0)),
    }


def solver_stats(washout: Any) -> dict[str, Any] | None:
    """The MPC's ``stats`` (``solves``, ``fallbacks``, ``solve_s`` per tick [s]) as
    ``solves``, ``fallbacks``, ``solve_ms_median``, ``solve_ms_p99``, ``solve_ms_max`` [ms];
    None for a washout without ``stats``."""
    st = getattr(washout, "stats", None)
    if not st:
        return None
    solve = 1e3 * np.asarray(st.get("solve_s", ()), dtype=float)
    some = solve.size > 0
    return {
        "solves": int(st.get("solves", 0)),
        "fallbacks": int(st.get("fallbacks", 0)),
        "solve_ms_median": _r(np.median(solve)) if some else None,
        "solve_ms_p99": _r(np.percentile(solve, 99)) if some else None,
        "solve_ms_max": _r(np.max(solve)) if some else None,
    }


def goals(results: dict[str, Any]) -> dict[str, Any]:
    """The goals block from the results (see the module notes)."""
    bounds = np.concatenate(
        [np.asarray(REID_NAHON_1985.specific_force), REID_NAHON_1985.angular_velocity]
    )
    violations: list[dict[str, Any]] = []
    worst: dict[str, Any] = {"ratio": None}
    heave: dict[str, dict[str, Any]] = {}
    false: dict[str, dict[str, Any]] = {}
    missing: dict[str, dict[str, Any]] = {}
    for case, c, rate, name, e in _entries(results):
        for j, axis in enumerate(AXES):
            a = e["axes"][axis]
            vp, pp = a.get("vehicle_peak"), a.get("platform_peak")
            if vp is not None and pp is not None:
                bound = vp + float(bounds[j])
                ratio = pp / bound
                where = {
                    "ratio": _r(ratio),
                    "case": case,
                    "set": name,
                    "rate_hz": rate,
                    "axis": axis,
                    "platform": pp,
                    "bound": _r(bound),
                }
                if worst["ratio"] is None or ratio > worst["ratio"]:
                    worst = where
                if pp > bound:
                    violations.append(where)
            for key, store in (("false_share", false), ("missing_share", missing)):
                v = a.get(key)
                cur = store.get(name)
                if v is not None and (cur is None or v > cur["max"]):
                    store[name] = {"max": v, "case": case, "rate_hz": rate, "axis": axis}
        if c.get("sea") in HEAVE_SEAS:
            corr = e["axes"]["f_z"].get("correlation")
            h = heave.setdefault(name, {"min_correlation": None, "stroke_use": None})
            if corr is not None and (h["min_correlation"] is None or corr < h["min_correlation"]):
                h.update(min_correlation=corr, case=case, rate_hz=rate)
            su = e["workspace"]["stroke_use"]
            if h["stroke_use"] is None or su > h["stroke_use"]:
                h["stroke_use"] = su
    violations.sort(key=lambda v: -v["ratio"])
    for f in false.values():
        f["met"] = bool(f["max"] < FALSE_SHARE_GOAL)
    return {
        "peaks": {
            "goal": "platform peak <= vehicle peak + perception threshold (Reid & Nahon 1985), "
            "every set, rate, case and axis",
            "met": not violations,
            "violations": len(violations),
            "worst": worst,
            "list": violations,
        },
        "heave": {
            "goal": "f_z correlation >= 0.8 on the moderate and rough seas, no more stroke",
            "by_set": heave,
        },
        "false_cues": {
            "goal": f"false share < {FALSE_SHARE_GOAL:g} for every case and axis; missing "
            "share reported",
            "false_share": false,
            "missing_share": missing,
        },
        "omct": None,  # filled by omct_goal (it runs the chain, not these results)
        "omct_sets": None,  # filled by omct_goal per set
        "mpc": mpc_goal(results),
    }


#: The standard OMCT frequencies inside the ship band [rad/s] (10^(-1 + 0.2 k), k = 3..6).
OMCT_OMEGAS = tuple(10.0 ** (-1.0 + 0.2 * k) for k in (3, 4, 5, 6))


def omct_washout(name: str, geometry: StewartGeometry, dt: float) -> Any:
    """The washout of set ``name`` at ``dt`` [s] for ``geometry`` (an OMCT washout factory
    with ``functools.partial``)."""
    return make_washout(name, dt, geometry)[0]


def omct_rate(name: str, rate_hz: float | None) -> float | None:
    """The rate the OMCT of set ``name`` runs at [Hz]: the MPC's 100 Hz, else ``rate_hz``."""
    return COMPARE_RATE_HZ if name in MPC_SETS else rate_hz


def omct_goal(rate_hz: float, name: str = "ship") -> dict[str, Any]:
    """Roll->roll of set ``name`` (default the ship set) through the whole chain at
    ``rate_hz``: a classical preset as the service config's washout, the others by the
    setup's washout factory (:mod:`seacue.tools.omctwashout`)."""
    from seacue.service.config import ServiceConfig
    from seacue.tools.omct import omct_setup, run_point

    cfg = ServiceConfig()
    if name in CLASSICAL_PRESETS:
        cfg = dataclasses.replace(cfg, washout=CLASSICAL_PRESETS[name])
    setup = omct_setup(cfg, preset=name, rate_hz=rate_hz)
    if name not in CLASSICAL_PRESETS:
        factory = functools.partial(omct_washout, name, setup.geometry)
        setup = dataclasses.replace(setup, washout=factory)
    points = []
    for omega in OMCT_OMEGAS:
        r = run_point(setup, "roll", omega)["outputs"]["roll->roll"]
        points.append(
            {"omega_rad_s": _r(omega), "gain": _r(r["gain"]), "phase_deg": _r(r["phase_deg"])}
        )
    met = all(0.9 <= p["gain"] <= 1.1 and abs(p["phase_deg"]) <= 10.0 for p in points)
    return {
        "goal": f"{name} set roll->roll gain 0.9-1.1 and phase within +-10 deg at the standard "
        "frequencies inside the ship band",
        "set": name,
        "rate_hz": rate_hz,
        "roll->roll": points,
        "met": met,
    }


def run_case(
    case: CueingCase, rate: float, sets: tuple[str, ...], duration: float, geom: StewartGeometry
) -> tuple[dict[str, Any], dict[str, Any]]:
    """One case at one rate through every set: entries by set and the timings [s] (with
    ``skipped``, the MPC sets not run at this rate, and ``set_s``, each set's time [s])."""
    t0 = time.perf_counter()
    motion = case_motion(case, rate, duration)
    t1 = time.perf_counter()
    keep = motion.t >= motion.t[0] + SKIP_S
    out: dict[str, Any] = {}
    kinds = set()
    skipped: list[str] = []
    set_s: dict[str, float] = {}
    for name in sets:
        if name in MPC_SETS and rate != COMPARE_RATE_HZ:
            skipped.append(name)
            continue
        ts = time.perf_counter()
        wo, kind = make_washout(name, 1.0 / rate, geom)
        kinds.add(kind)
        rep = evaluate_washout(wo, motion, geom, skip_s=SKIP_S)
        entry = summarise(rep)
        entry["workspace"].update(stroke_series(geom, rep["poses"][keep]))
        stats = solver_stats(wo)
        if stats is not None:
            entry["stats"] = stats
        out[name] = entry
        set_s[name] = round(time.perf_counter() - ts, 2)
    t2 = time.perf_counter()
    return out, {
        "motion_s": round(t1 - t0, 2),
        "washout_s": round(t2 - t1, 2),
        "washout": sorted(kinds),
        "set_s": set_s,
        "skipped": skipped,
    }


def _task(job: tuple[CueingCase, float, tuple[str, ...], float]) -> tuple[Any, Any]:
    case, rate, sets, duration = job
    return run_case(case, rate, sets, duration, StewartGeometry.default())


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the benchmark; the JSON object (also printed or written)."""
    args = parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    start = time.perf_counter()
    cases = selected_cases(args.cases, args.quick)
    jobs = [(c, r, args.sets, args.duration) for c in cases for r in case_rates(c, args.rates)]
    results: dict[str, Any] = {
        c.name: {
            "ship": c.ship,
            "kind": c.kind,
            "sea": c.sea,
            "direction": c.direction,
            "manoeuvre": c.manoeuvre,
            "rates": {},
            "timing": {},
        }
        for c in cases
    }
    if args.jobs > 1:
        pool = concurrent.futures.ProcessPoolExecutor(
            args.jobs, mp_context=multiprocessing.get_context("spawn")
        )
        done = pool.map(_task, jobs)
    else:
        pool = None
        done = map(_task, jobs)
    skipped: dict[str, dict[str, int]] = {}
    try:
        for (case, rate, _, _), (by_set, tm) in zip(jobs, done, strict=True):
            key = f"{rate:g}"
            results[case.name]["rates"][key] = by_set
            results[case.name]["timing"][key] = tm
            for name in tm["skipped"]:
                per = skipped.setdefault(name, {})
                per[key] = per.get(key, 0) + 1
            note = f", skipped {', '.join(tm['skipped'])}" if tm["skipped"] else ""
            print(
                f"{case.name} @ {key} Hz: motion {tm['motion_s']:.1f} s, "
                f"{len(by_set)} sets {tm['washout_s']:.1f} s ({', '.join(tm['washout'])})" + note,
                file=sys.stderr,
                flush=True,
            )
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    g = goals(results)
    g["omct"] = omct_goal(args.rates[0])
    g["omct_sets"] = {
        name: g["omct"] if name == "ship" else omct_goal(omct_rate(name, args.rates[0]), name)
        for name in args.sets
    }
    wall = time.perf_counter() - start
    out = {
        "ships": "bulk-160 and kvlcc2 at full scale: the 6-DOF ship model (MMG, wave loads, "
        "seakeeping response, steering gear, heading autopilot), default bridge",
        "rig": "StewartGeometry.default()",
        "duration_s": args.duration,
        "skip_s": SKIP_S,
        "rates_hz": list(args.rates),
        "sets": list(args.sets),
        "cases": args.cases,
        "quick": args.quick,
        "jobs": args.jobs,
        "axes": list(AXES),
        "wave_direction": "toward which the waves travel [deg]; ship heading north",
        "thresholds": {
            "specific_force": list(REID_NAHON_1985.specific_force),
            "angular_velocity_deg": list(REID_NAHON_1985.angular_velocity_deg),
        },
        "mpc_rate_hz": COMPARE_RATE_HZ,
        "skipped": skipped,
        "results": results,
        "comparison": comparison(results),
        "goals": g,
        "wall_s": round(wall, 1),
    }
    text = json.dumps(out, indent=1)
    if args.out is None:
        print(text)
    else:
        args.out.write_text(text + "\n")
    if args.markdown:
        print(markdown(out))
    print(side_by_side(out), file=sys.stderr)
    print(f"wall time {wall:.1f} s", file=sys.stderr)
    return out


if __name__ == "__main__":
    main()
