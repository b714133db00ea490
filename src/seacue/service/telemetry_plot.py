"""A PNG of a service run's telemetry (:func:`plot_telemetry`; needs matplotlib)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from seacue.arrays import FloatArray
from seacue.errors import SeacueError

__all__ = ["plot_telemetry"]

#: Colours of the phases shaded behind the cue gain.
_PHASE_COLORS = {
    "connecting": "0.85",
    "ready": "0.75",
    "engaging": "tab:olive",
    "soft_start": "tab:green",
    "park_fade": "tab:purple",
    "parking": "tab:brown",
    "parked": "0.6",
    "fault": "tab:red",
}


def _phase_spans(t: FloatArray, phase: NDArray[Any]) -> list[tuple[str, float, float]]:
    spans: list[tuple[str, float, float]] = []
    if t.size == 0:
        return spans
    start = 0
    for k in range(1, t.size + 1):
        if k == t.size or phase[k] != phase[start]:
            end = t[k] if k < t.size else t[-1]
            spans.append((str(phase[start]), float(t[start]), float(end)))
            start = k
    return spans


def plot_telemetry(
    columns: dict[str, NDArray[Any]],
    stroke: tuple[float, float],
    path: str | Path,
    title: str = "seacue run",
) -> Any:
    """PNG of a run: ship and platform attitude [deg]; the cue gain [0-1] with the phases;
    platform position [m]; commanded and measured actuator lengths against the stroke [m].

    Returns the matplotlib Figure (closed: for inspection).

    Raises
    ------
    SeacueError
        If matplotlib is not installed (``pip install seacue[plot]``).
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - matplotlib is in the dev extra
        raise SeacueError("plots need matplotlib: pip install 'seacue[plot]'") from None
    t = np.asarray(columns["t"], dtype=float)
    fig, axes = plt.subplots(
        4,
        1,
        figsize=(13, 11),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [3, 1.4, 2, 3]},
    )
    fig.suptitle(f"{title}: telemetry over {t[-1] - t[0] if t.size else 0.0:.1f} s")
    outside = {"loc": "upper left", "bbox_to_anchor": (1.005, 1.0), "fontsize": "small"}
    ax = axes[0]
    for name, color in (("roll", "tab:blue"), ("pitch", "tab:orange")):
        ax.plot(t, np.degrees(columns[name]), color=color, label=f"ship {name}")
        ax.plot(
            t, np.degrees(columns[f"pose_{name}"]), color=color, ls="--", label=f"platform {name}"
        )
    ax.set_ylabel("angle [deg]")
    ax.set_title("Ship attitude (solid) and platform attitude (dashed)")
    ax.legend(**outside)
    ax = axes[1]
    phase = columns.get("phase")
    if phase is not None and phase.dtype == object:
        seen: set[str] = set()
        for name, a, b in _phase_spans(t, phase):
            if name == "running" or name not in _PHASE_COLORS:
                continue
            ax.axvspan(
                a,
                b,
                color=_PHASE_COLORS[name],
                alpha=0.3,
                lw=0,
                label=None if name in seen else f"phase {name}",
            )
            seen.add(name)
    ax.plot(t, columns["cue_gain"], color="k", lw=1.2, label="cue gain")
    ax.set_ylim(-0.05, 1.1)
    ax.set_ylabel("cue gain [0-1]")
    ax.set_title("Cue gain (1 = full cue, 0 = neutral); shaded: the phases other than running")
    ax.legend(**outside)
    ax = axes[2]
    for name in ("pose_x", "pose_y", "pose_z"):
        ax.plot(t, columns[name], label=name.replace("pose_", "platform "))
    ax.set_ylabel("position [m]")
    ax.set_title("Platform position (limited pose)")
    ax.legend(**outside)
    ax = axes[3]
    for i in range(1, 7):
        line = ax.plot(t, columns[f"cmd_l{i}"], lw=1.0, label=f"l{i} commanded")[0]
        ax.plot(t, columns[f"fb_l{i}"], lw=1.0, ls=":", color=line.get_color())
    ax.plot([], [], color="0.3", ls=":", lw=1.0, label="measured (same colour)")
    for k, v in enumerate(stroke):
        ax.axhline(v, color="k", lw=1.5, label="stroke limits" if k == 0 else None)
    ax.set_ylabel("actuator length [m]")
    ax.set_xlabel("time [s]")
    ax.set_title("Commanded (solid) and measured (dotted) actuator lengths")
    ax.legend(**outside)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return fig
