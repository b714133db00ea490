"""The cueing benchmark's report: the side-by-side comparison of the sets, the MPC goal, tables.

Part of ``benchmarks/cueing.py`` (loaded by it; see its notes for the results' layout): pure
bookkeeping on the results dict, ``results[case]["rates"][rate][set] = entry``, and the
Markdown tables (:func:`summary`, :func:`markdown`, :func:`side_by_side`).

The comparison is taken at :data:`COMPARE_RATE_HZ` (100 Hz, the one rate the MPC runs at, so
that every set is compared on the same cases; where the run has no 100 Hz case, at the first
rate of the results). Per set (:func:`comparison`), over the cases at that rate: the mean per
axis of ``nrmse``, ``rmse``, ``correlation``, ``lag_s`` and ``phase_deg``; ``mean_nrmse`` (the
mean perceived RMSE, defined below); the mean over cases and axes of the correct, false,
missing and spurious shares; ``stroke_use_peak`` (the largest stroke use of any case),
``stroke_use_rms`` (the rms over every kept sample of every case of the per-sample stroke use,
the cases having equal lengths); ``acceleration_peak`` (the largest head-point acceleration of
any case and axis [m/s^2]) and ``angular_acceleration_peak`` [rad/s^2]; ``violations`` (the
cases with any actuator length outside its stroke: stroke use above 1) and
``outside_samples`` (their samples, summed); and for the MPC the solver statistics summed over
the cases (``solves``, ``fallbacks``) with ``solve_ms_median`` the median of the cases' medians
and ``solve_ms_p99`` the largest of their 99th percentiles (the cases run in separate
processes, so the pooled percentiles are not available; the largest p99 bounds them).

Mean perceived RMSE of a set: the mean, over the cases at 100 Hz and over the six axes
``f_x, f_y, f_z, roll_rate, pitch_rate, yaw_rate``, of the per-axis ``nrmse`` (the perceived
RMSE over the vehicle's perceived standard deviation, which makes the axes commensurable):
``(1 / (6 N)) sum_cases sum_axes nrmse``. An axis whose ``nrmse`` is null (a vehicle axis
without perceived motion: null for every set alike) is left out of the mean. In the goal
(:func:`mpc_goal`) the means of the sets compared are over the cases all of them ran.

The MPC goal: the best classical set is the classical preset (``ship``, ``ship-classical``,
``flight``, those of the run) with the lowest mean perceived RMSE; ``mpc`` must cut it by at
least 25 % (``reduction = 1 - mean_mpc / mean_best``), ``mpc-preview`` by at least 40 %, each
with a peak stroke use at most the best classical set's and no constraint violation (the
issue's "at no more stroke use and with no constraint violation", applied to both).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.vestibular.thresholds import REID_NAHON_1985

AXES = ("f_x", "f_y", "f_z", "roll_rate", "pitch_rate", "yaw_rate")
CLASSICAL_SETS = tuple(CLASSICAL_PRESETS)
MPC_SETS = ("mpc", "mpc-preview")
#: The sets: the classical presets, the LQ optimal washout, the MPC without and with preview.
SETS = (*CLASSICAL_SETS, "optimal", *MPC_SETS)
#: The MPC runs at this rate only, and the sets are compared at it [Hz].
COMPARE_RATE_HZ = 100.0
#: The least reduction of the best classical set's mean perceived RMSE, per MPC set.
MPC_GOALS = {"mpc": 0.25, "mpc-preview": 0.40}
MPC_GOAL_TEXT = (
    "MPC cuts the mean perceived RMSE of the best classical set by at least 25 % at no more "
    "stroke use and with no constraint violation; MPC with preview at least 40 %"
)
PER_AXIS = ("nrmse", "rmse", "correlation", "lag_s", "phase_deg")
SHARES = ("correct_share", "false_share", "missing_share", "spurious_share")


def _r(v: Any, nd: int = 4) -> Any:
    if v is None:
        return None
    x = float(v)
    return round(x, nd) if math.isfinite(x) else None


def _fmt(v: Any, spec: str = ".2f") -> str:
    return "-" if v is None else format(v, spec)


def _mean(values: list[Any]) -> float | None:
    v = [x for x in values if x is not None]
    return float(np.mean(v)) if v else None


def compare_key(results: dict[str, Any]) -> str | None:
    """The rate key the sets are compared at: ``"100"`` where a case ran at 100 Hz, else the
    first rate key of the results (None: no results)."""
    keys = [k for c in results.values() for k in c["rates"]]
    want = f"{COMPARE_RATE_HZ:g}"
    return want if want in keys else (keys[0] if keys else None)


def by_set(results: dict[str, Any], key: str | None) -> dict[str, dict[str, Any]]:
    """``{set: {case: entry}}`` at rate ``key``, the sets in the order of :data:`SETS`
    (others after)."""
    out: dict[str, dict[str, Any]] = {}
    for case, c in results.items():
        for name, e in c["rates"].get(key, {}).items():
            out.setdefault(name, {})[case] = e
    order = {n: i for i, n in enumerate(SETS)}
    return dict(sorted(out.items(), key=lambda kv: order.get(kv[0], len(SETS))))


def _values(entries: list[dict[str, Any]], key: str) -> Iterator[Any]:
    for e in entries:
        for a in AXES:
            yield e["axes"][a].get(key)


def mean_nrmse(entries: list[dict[str, Any]]) -> float | None:
    """The mean perceived RMSE of a set over ``entries`` (module notes)."""
    return _mean(list(_values(entries, "nrmse")))


def _violations(entries: list[dict[str, Any]]) -> int:
    return sum(
        1
        for e in entries
        if e["workspace"]["stroke_use"] > 1.0 or (e["workspace"].get("outside_share") or 0.0) > 0
    )


def _peak(entries: list[dict[str, Any]], key: str) -> float | None:
    vals = [
        v
        for e in entries
        for v in (e.get("platform_kinematics", {}).get(key) or [])
        if v is not None
    ]
    return max(vals) if vals else None


def _stats(entries: list[dict[str, Any]]) -> dict[str, Any] | None:
    st = [e["stats"] for e in entries if e.get("stats")]
    if not st:
        return None
    med = [s["solve_ms_median"] for s in st if s.get("solve_ms_median") is not None]
    p99 = [s["solve_ms_p99"] for s in st if s.get("solve_ms_p99") is not None]
    return {
        "solves": sum(s.get("solves", 0) for s in st),
        "fallbacks": sum(s.get("fallbacks", 0) for s in st),
        "solve_ms_median": _r(np.median(med)) if med else None,
        "solve_ms_p99": _r(max(p99)) if p99 else None,
    }


def summarise_set(entries: list[dict[str, Any]]) -> dict[str, Any]:
    """One set's row of the comparison over ``entries`` (module notes)."""
    rms = [e["workspace"].get("stroke_use_rms") for e in entries]
    rms_v = [x for x in rms if x is not None]
    return {
        "cases": len(entries),
        "mean_nrmse": _r(mean_nrmse(entries)),
        "axes": {
            a: {k: _r(_mean([e["axes"][a].get(k) for e in entries])) for k in PER_AXIS}
            for a in AXES
        },
        "shares": {k: _r(_mean(list(_values(entries, k)))) for k in SHARES},
        "stroke_use_peak": _r(max(e["workspace"]["stroke_use"] for e in entries)),
        "stroke_use_rms": _r(math.sqrt(np.mean(np.square(rms_v)))) if rms_v else None,
        "acceleration_peak": _r(_peak(entries, "acceleration_peak")),
        "angular_acceleration_peak": _r(_peak(entries, "angular_acceleration_peak")),
        "violations": _violations(entries),
        "outside_samples": sum(e["workspace"].get("outside_samples") or 0 for e in entries),
        "stats": _stats(entries),
    }


def comparison(results: dict[str, Any]) -> dict[str, Any]:
    """The side-by-side comparison: ``rate_hz`` and per set its row (module notes)."""
    key = compare_key(results)
    sets = by_set(results, key)
    return {"rate_hz": key, "sets": {n: summarise_set(list(es.values())) for n, es in sets.items()}}


def mpc_goal(results: dict[str, Any]) -> dict[str, Any]:
    """The MPC goal block (module notes): ``best_classical``, ``mean_nrmse`` per set compared,
    and per MPC set its ``reduction``, ``stroke_use``, ``violations`` and the flags
    ``reduction_met``, ``stroke_met``, ``no_violation`` and ``met``; an MPC set not in the run
    is ``None``. ``met``: both MPC sets met their goal (``None`` unless both ran)."""
    key = compare_key(results)
    sets = by_set(results, key)
    classical = [n for n in CLASSICAL_SETS if n in sets]
    out: dict[str, Any] = {
        "goal": MPC_GOAL_TEXT,
        "definition": "mean perceived RMSE: the mean over the cases at 100 Hz (all the sets "
        "compared ran) and over the six axes of nrmse",
        "rate_hz": key,
        "best_classical": None,
        "mean_nrmse": {},
        **dict.fromkeys(MPC_SETS),
        "met": None,
    }
    if not classical:
        return out
    compared = classical + [n for n in MPC_SETS if n in sets]
    common = [c for c in sets[classical[0]] if all(c in sets[n] for n in compared)]
    out["cases"] = len(common)
    rows = {n: [sets[n][c] for c in common] for n in compared}
    means = {n: mean_nrmse(rows[n]) for n in compared}
    out["mean_nrmse"] = {n: _r(m) for n, m in means.items()}
    ranked = [n for n in classical if means[n] is not None]
    if not ranked:
        return out
    best = min(ranked, key=lambda n: means[n])
    m_best = means[best]
    assert m_best is not None
    su_best = max(e["workspace"]["stroke_use"] for e in rows[best])
    out["best_classical"] = best
    out["best_classical_stroke_use"] = _r(su_best)
    flags = []
    for name, need in MPC_GOALS.items():
        m = means.get(name)
        if name not in rows or m is None:
            continue
        red = 1.0 - m / m_best if m_best > 0.0 else None
        su = max(e["workspace"]["stroke_use"] for e in rows[name])
        viol = _violations(rows[name])
        res = {
            "mean_nrmse": _r(m),
            "reduction": _r(red),
            "goal_reduction": need,
            "stroke_use": _r(su),
            "violations": viol,
            "reduction_met": red is not None and red >= need,
            "stroke_met": su <= su_best,
            "no_violation": viol == 0,
        }
        res["met"] = res["reduction_met"] and res["stroke_met"] and res["no_violation"]
        out[name] = res
        flags.append(res["met"])
    out["met"] = all(flags) if flags and len(flags) == len(MPC_GOALS) else None
    return out


def _omct_cells(o: dict[str, Any] | None) -> tuple[str, str]:
    if not o:
        return "-", "-"
    pts = o["roll->roll"]
    return (
        " ".join(_fmt(p["gain"]) for p in pts),
        " ".join(_fmt(p["phase_deg"], ".1f") for p in pts) + f" ({_fmt(o['rate_hz'], 'g')} Hz)",
    )


def side_by_side(out: dict[str, Any]) -> str:
    """The comparison as two Markdown tables (per axis; shares, stroke, acceleration,
    violations, OMCT and solver) and the notes on skipped sets and the MPC goal."""
    comp = out.get("comparison") or comparison(out["results"])
    omct = (out.get("goals") or {}).get("omct_sets") or {}
    rows = comp["sets"]
    six = "fx fy fz p q r"
    lines = [
        f"Side by side at {comp['rate_hz']} Hz (means over the cases; mean nRMSE over cases "
        "and the six axes)",
        "",
        f"| set | cases | mean nRMSE | nRMSE {six} | RMSE {six} | corr {six} | lag s {six} | "
        f"phase deg {six} |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows.items():
        ax = s["axes"]
        cols = [
            " ".join(_fmt(ax[a][k], spec) for a in AXES)
            for k, spec in (
                ("nrmse", ".2f"),
                ("rmse", ".2g"),
                ("correlation", ".2f"),
                ("lag_s", ".2f"),
                ("phase_deg", ".0f"),
            )
        ]
        lines.append(
            f"| {name} | {s['cases']} | {_fmt(s['mean_nrmse'], '.3f')} | " + " | ".join(cols) + " |"
        )
    lines += [
        "",
        "| set | correct | false | missing | spurious | stroke peak | stroke rms | acc peak "
        "m/s^2 | violations (samples) | OMCT roll->roll gain at 0.40 0.63 1.0 1.58 rad/s | "
        "phase deg | MPC solves, fallbacks, median / p99 ms |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows.items():
        sh = s["shares"]
        shares = " | ".join(
            _fmt(None if sh[k] is None else 100 * sh[k], ".1f") + " %" for k in SHARES
        )
        gain, phase = _omct_cells(omct.get(name))
        st = s["stats"]
        solver = (
            "-"
            if not st
            else f"{st['solves']}, {st['fallbacks']}, {_fmt(st['solve_ms_median'])} / "
            f"{_fmt(st['solve_ms_p99'])}"
        )
        lines.append(
            f"| {name} | {shares} | {_fmt(s['stroke_use_peak'])} | {_fmt(s['stroke_use_rms'])} | "
            f"{_fmt(s['acceleration_peak'])} | {s['violations']} ({s['outside_samples']}) | "
            f"{gain} | {phase} | {solver} |"
        )
    skipped = out.get("skipped") or {}
    if skipped:
        lines += [
            "",
            "Skipped (the MPC runs at 100 Hz only): "
            + "; ".join(
                f"{name} at {', '.join(f'{r} Hz ({n} case runs)' for r, n in by_rate.items())}"
                for name, by_rate in skipped.items()
            ),
        ]
    g = (out.get("goals") or {}).get("mpc")
    if g:
        lines += ["", "Goal 5 (MPC): " + mpc_goal_line(g)]
    return "\n".join(lines)


def mpc_goal_line(g: dict[str, Any]) -> str:
    """The MPC goal in one line."""
    if g.get("best_classical") is None:
        return "no classical set in the run: not evaluated"
    best = g["best_classical"]
    parts = [
        f"best classical {best}: mean nRMSE {_fmt(g['mean_nrmse'][best], '.3f')}, stroke use "
        f"{_fmt(g['best_classical_stroke_use'])}"
    ]
    for name in MPC_SETS:
        r = g.get(name)
        if r is None:
            parts.append(f"{name}: not run")
            continue
        red = None if r["reduction"] is None else 100 * r["reduction"]
        parts.append(
            f"{name}: {_fmt(r['mean_nrmse'], '.3f')} (reduction {_fmt(red, '.1f')} %, goal "
            f"{100 * r['goal_reduction']:.0f} %), stroke use "
            f"{_fmt(r['stroke_use'])}, violations {r['violations']}: "
            + ("met" if r["met"] else "not met")
        )
    return "; ".join(parts)


def entries(results: dict[str, Any]):
    """(case, rate key, set, entry) over ``results[case]["rates"][rate][set]``."""
    for case, c in results.items():
        for rate, by_set in c["rates"].items():
            for name, e in by_set.items():
                yield case, c, rate, name, e


def summary(out: dict[str, Any]) -> str:
    """A Markdown table per set and group of cases (each sea state over both ships and three
    directions, the manoeuvres over both ships), at each rate: the mean nRMSE and correlation
    per axis, the largest false and missing shares, the largest peak ratio and stroke use; then
    the side-by-side comparison of the sets (:func:`side_by_side`)."""
    bounds = np.concatenate(
        [np.asarray(REID_NAHON_1985.specific_force), REID_NAHON_1985.angular_velocity]
    )
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for _case, c, rate, name, e in entries(out["results"]):
        group = c.get("sea") or "manoeuvres"
        groups.setdefault((group, rate, name), []).append(e)
    lines = [
        "| cases | Hz | set | nRMSE fx fy fz p q r | corr fx fy fz p q r | false max | "
        "missing max | peak / bound max | stroke use max |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for (group, rate, name), es in groups.items():
        nr = " ".join(_fmt(_mean([e["axes"][a]["nrmse"] for e in es])) for a in AXES)
        co = " ".join(_fmt(_mean([e["axes"][a]["correlation"] for e in es])) for a in AXES)
        fs = [e["axes"][a]["false_share"] or 0.0 for e in es for a in AXES]
        ms = [e["axes"][a]["missing_share"] or 0.0 for e in es for a in AXES]
        ratios = [
            e["axes"][a]["platform_peak"] / (e["axes"][a]["vehicle_peak"] + float(bounds[j]))
            for e in es
            for j, a in enumerate(AXES)
            if e["axes"][a]["platform_peak"] is not None
            and e["axes"][a]["vehicle_peak"] is not None
        ]
        su = max(e["workspace"]["stroke_use"] for e in es)
        lines.append(
            f"| {group} ({len(es)}) | {rate} | {name} | {nr} | {co} | "
            f"{100 * max(fs):.1f} % | {100 * max(ms):.1f} % | "
            f"{_fmt(max(ratios) if ratios else None)} | {_fmt(su)} |"
        )
    return "\n".join([*lines, "", side_by_side(out)])


def markdown(out: dict[str, Any]) -> str:
    """A Markdown summary: the grouped table of :func:`summary`, then per case, rate and set
    the nRMSE and correlation per axis, the largest false and missing shares, the largest peak
    ratio and the stroke use; then the goals."""
    lines = [
        summary(out),
        "",
        "| case | Hz | set | nRMSE fx fy fz p q r | corr fx fy fz p q r | false max | "
        "missing max | peak / bound max | stroke use |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    bounds = np.concatenate(
        [np.asarray(REID_NAHON_1985.specific_force), REID_NAHON_1985.angular_velocity]
    )
    for case, _c, rate, name, e in entries(out["results"]):
        ax = [e["axes"][a] for a in AXES]
        nr = " ".join(_fmt(a["nrmse"]) for a in ax)
        co = " ".join(_fmt(a["correlation"]) for a in ax)
        fs = [a["false_share"] for a in ax if a["false_share"] is not None]
        ms = [a["missing_share"] for a in ax if a["missing_share"] is not None]
        ratios = [
            a["platform_peak"] / (a["vehicle_peak"] + float(bounds[j]))
            for j, a in enumerate(ax)
            if a["platform_peak"] is not None and a["vehicle_peak"] is not None
        ]
        lines.append(
            f"| {case} | {rate} | {name} | {nr} | {co} | "
            f"{_fmt(100 * max(fs) if fs else None, '.1f')} % | "
            f"{_fmt(100 * max(ms) if ms else None, '.1f')} % | "
            f"{_fmt(max(ratios) if ratios else None)} | {_fmt(e['workspace']['stroke_use'])} |"
        )
    g = out["goals"]
    lines += [
        "",
        f"Goal 1 (peaks): {g['peaks']['violations']} violations, worst "
        f"{json.dumps(g['peaks']['worst'])}",
        "Goal 2 (heave): " + json.dumps(g["heave"]["by_set"]),
        "Goal 3 (false cues): " + json.dumps(g["false_cues"]["false_share"]),
        "Goal 4 (OMCT roll->roll): " + json.dumps(g["omct"]),
        "Goal 4 per set (OMCT roll->roll met): "
        + json.dumps({k: v["met"] for k, v in (g.get("omct_sets") or {}).items()}),
    ]
    return "\n".join(lines)
