"""Plots of a washout: Bode diagrams of every linear channel and step responses (PNG).

Any washout of the common contract (classical, optimal, model-predictive) can be plotted: the
step responses need only its ``run``. The Bode diagrams need a linear washout: the classical
one's channel filters (:func:`bode_figure`), or the optimal one's whole discrete filter, an LTI
state space ``a_d, b_d, c_d, d_d`` from the vehicle input to the pose
(:func:`lti_bode_figure`, :func:`lti_response_at`). The model-predictive washout has no
frequency response (a constrained QP per sample: nonlinear, and its output depends on the
amplitude and the workspace left); :func:`plot_washout` says so instead of drawing one.

:func:`plot_washout` writes ``bode.png`` (magnitude and phase of each channel's filters, with
the band of wave periods 4-20 s shaded), ``steps.png`` (the whole washout's response to a step
in surge specific force, in lateral specific force, in yaw rate and in roll angle, with its
limits and rate limits active; position [m] and attitude [deg] on their own axes) and
``vestibular.png`` (otolith and canal step responses). Only the channels a set has are drawn
(:func:`active_channels`: the flight set has no attitude channel; with the attitude channel
the rotational channel carries yaw only). It returns the gain and phase of each of those
channels at a 10 s wave period. :func:`bode_figure`, :func:`steps_figure` and
:func:`vestibular_figure` return the figures themselves.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from seacue.cueing.classical import ClassicalWashout
from seacue.filters import ContinuousFilter
from seacue.frames import G
from seacue.tools.plotting import pyplot
from seacue.vestibular.models import CanalModel, OtolithModel

__all__ = [
    "NO_FREQUENCY_RESPONSE",
    "active_channels",
    "bode_figure",
    "channel_response_at",
    "lti_bode_figure",
    "lti_pairs",
    "lti_response_at",
    "plot_washout",
    "step_tests",
    "steps_figure",
    "vestibular_figure",
]

#: Wave band shaded in the Bode plots [rad/s] (periods 20 s to 4 s).
WAVE_BAND = (2 * math.pi / 20.0, 2 * math.pi / 4.0)


_AXES = {
    "acceleration": ("x", "y", "z"),
    "tilt": ("x", "y"),
    "rate": ("roll", "pitch", "yaw"),
    "attitude": ("roll", "pitch"),
}
_TITLES = {
    "acceleration": "translational high-pass (3rd order),\nspecific force -> acceleration",
    "tilt": "tilt coordination low-pass,\nspecific force -> tilt",
    "rate": "rotational high-pass (2nd order),\nangular rate -> angular rate",
    "attitude": "attitude channel washout (1st order),\nangle -> angle",
}
#: Line styles of the axes in one panel (so that no curve hides another).
_STYLES = (
    {"ls": "-", "lw": 2.6, "alpha": 0.8},
    {"ls": "--", "lw": 1.8},
    {"ls": ":", "lw": 1.8},
)


def active_channels(washout: ClassicalWashout) -> dict[str, tuple[str, ...]]:
    """The channels and axes a parameter set has: an axis whose gain is zero is not there;
    the attitude channel only when ``attitude_channel`` is on, and then the rotational
    channel carries yaw only (roll and pitch rates do not enter it)."""
    p = washout.params

    def on(name: str, gains: tuple[float, ...], allowed: tuple[str, ...] | None = None):
        axes = _AXES[name]
        return tuple(
            ax
            for ax, k in zip(axes, gains, strict=True)
            if k > 0 and (allowed is None or ax in allowed)
        )

    tilt = p.force_scale[:2] if p.tilt_scale is None else p.tilt_scale
    out = {
        "acceleration": on("acceleration", p.force_scale),
        "tilt": on("tilt", tilt) if p.tilt_limit_deg > 0 else (),
        "rate": on("rate", p.rate_scale, ("yaw",) if p.attitude_channel else None),
        "attitude": on("attitude", p.attitude_scale) if p.attitude_channel else (),
    }
    return {name: axes for name, axes in out.items() if axes}


def _filters(washout: ClassicalWashout) -> dict[str, dict[str, ContinuousFilter]]:
    ch = washout.channel_filters()
    return {
        name: {ax: ch[name][_AXES[name].index(ax)] for ax in axes}
        for name, axes in active_channels(washout).items()
    }


def channel_response_at(washout: ClassicalWashout, omega: float) -> dict[str, Any]:
    """Gain [-] and phase [deg] at ``omega`` [rad/s] of each channel filter the set has
    (:func:`active_channels`)."""
    out: dict[str, Any] = {}
    for name, filters in _filters(washout).items():
        out[name] = {}
        for ax, f in filters.items():
            v = complex(f.frequency_response(np.array([omega]))[0])
            out[name][ax] = {"gain": abs(v), "phase_deg": math.degrees(math.atan2(v.imag, v.real))}
    return out


def step_tests(washout: Any, duration_s: float = 60.0) -> dict[str, np.ndarray]:
    """The whole washout's responses (limits active) to four steps applied at t = 1 s.

    Returns ``t`` and, each (n, 6) poses: ``surge`` (1 m/s^2 of forward specific force),
    ``sway`` (1 m/s^2 to starboard), ``yaw_rate`` (0.1 rad/s), ``roll`` (a 5 deg list given
    as an attitude input, with its 0.1 s roll-rate ramp).
    """
    dt = washout.dt
    t = np.arange(0.0, duration_s, dt)
    n = t.size
    on = t >= 1.0
    rest = np.tile([0.0, 0.0, -G], (n, 1))
    zero = np.zeros((n, 3))
    out: dict[str, np.ndarray] = {"t": t}
    f = rest.copy()
    f[on, 0] += 1.0
    out["surge"] = washout.run(f, zero, zero)
    f = rest.copy()
    f[on, 1] += 1.0
    out["sway"] = washout.run(f, zero, zero)
    w = zero.copy()
    w[on, 2] = 0.1
    out["yaw_rate"] = washout.run(rest, w, zero)
    roll = np.radians(5.0) * np.clip((t - 1.0) / 0.1, 0.0, 1.0)
    euler = np.column_stack([roll, np.zeros(n), np.zeros(n)])
    w = np.column_stack([np.gradient(roll, t), np.zeros(n), np.zeros(n)])
    f = np.column_stack([np.zeros(n), -G * np.sin(roll), -G * np.cos(roll)])
    out["roll"] = washout.run(f, w, euler)
    return out


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.allclose(a, b, rtol=1e-9, atol=1e-12))


def bode_figure(washout: ClassicalWashout, name: str = "") -> Any:
    """Bode diagrams (gain [dB], phase [deg] against frequency [rad/s]) of every channel the
    set has, one column per channel; axes with identical filters are drawn once and named
    together (``x = y``). Returns the Figure (the caller saves and closes it)."""
    plt = pyplot()
    filters = _filters(washout)
    w = np.logspace(-3, 2, 600)
    ncol = max(1, len(filters))
    fig, axes = plt.subplots(
        2, ncol, figsize=(4.6 * ncol, 7), sharex=True, squeeze=False, layout="constrained"
    )
    fig.suptitle(
        f"Washout {name or '(unnamed set)'}: Bode diagrams of each channel's filters "
        "(without the channel's scale and limits)"
    )
    for j, (ch, per_axis) in enumerate(filters.items()):
        ax_mag, ax_ph = axes[0, j], axes[1, j]
        groups: list[tuple[list[str], np.ndarray]] = []
        for ax_name, f in per_axis.items():
            h = f.frequency_response(w)
            for g in groups:
                if _same(g[1], h):
                    g[0].append(ax_name)
                    break
            else:
                groups.append(([ax_name], h))
        for k, (names, h) in enumerate(groups):
            style = _STYLES[k % len(_STYLES)]
            label = " = ".join(names)
            ax_mag.semilogx(w, 20 * np.log10(np.maximum(np.abs(h), 1e-12)), label=label, **style)
            ph = np.degrees(np.unwrap(np.angle(h)))
            ph -= 360.0 * np.round(ph[-1] / 360.0)  # high-frequency end within (-180, 180]
            ax_ph.semilogx(w, ph, label=label, **style)
        for a in (ax_mag, ax_ph):
            a.axvspan(*WAVE_BAND, color="tab:cyan", alpha=0.15, lw=0, label="wave periods 4-20 s")
            a.grid(True, which="both", alpha=0.3)
        ax_mag.set_ylim(-60, 10)
        ax_mag.set_ylabel("gain [dB]")
        ax_ph.set_ylabel("phase [deg]")
        ax_mag.set_title(_TITLES[ch], fontsize="medium")
        ax_mag.legend(fontsize="small", loc="lower right" if ch != "tilt" else "lower left")
        ax_ph.set_xlabel("frequency [rad/s]")
    return fig


#: Step tests: key, title, inputs.
_STEPS = (
    ("surge", "1 m/s^2 forward specific force"),
    ("sway", "1 m/s^2 starboard specific force"),
    ("yaw_rate", "0.1 rad/s yaw rate"),
    ("roll", "5 deg list (attitude input)"),
)
_DOF = ("x", "y", "z", "roll", "pitch", "yaw")


def steps_figure(washout: Any, name: str = "", duration_s: float = 60.0) -> Any:
    """The whole washout's step responses (:func:`step_tests`): one column per step, the
    platform position [m] above and its attitude [deg] below; degrees of freedom that stay
    at zero are named in the legend's title, not drawn. Returns the Figure."""
    plt = pyplot()
    st = step_tests(washout, duration_s)
    t = st["t"]
    fig, axes = plt.subplots(
        2, len(_STEPS), figsize=(17, 7.5), sharex=True, squeeze=False, layout="constrained"
    )
    if isinstance(washout, ClassicalWashout):
        what = "limits active, "
    elif _is_lti(washout):
        what = "a linear filter, "
    else:
        what = "constraints active, "
    fig.suptitle(
        f"Washout {name or '(unnamed set)'}: platform response to steps at t = 1 s "
        f"({what}{1.0 / washout.dt:g} Hz)"
    )
    for j, (key, title) in enumerate(_STEPS):
        pose = st[key]
        for row, cols, unit in ((0, (0, 1, 2), "position [m]"), (1, (3, 4, 5), "angle [deg]")):
            ax = axes[row, j]
            still = []
            k = 0
            for c in cols:
                y = pose[:, c] if c < 3 else np.degrees(pose[:, c])
                if float(np.max(np.abs(y))) < 1e-9:
                    still.append(_DOF[c])
                    continue
                ax.plot(t, y, label=_DOF[c], **_STYLES[k % len(_STYLES)])
                k += 1
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_ylabel(unit)
            ax.grid(True, alpha=0.3)
            if k == 0:
                ax.plot([], [], " ", label="no translation" if row == 0 else "no rotation")
            ax.legend(
                fontsize="small",
                title=f"zero: {', '.join(still)}" if still and k else None,
                title_fontsize="small",
                loc="best",
            )
            if row == 0:
                ax.set_title(f"step: {title}", fontsize="medium")
            else:
                ax.set_xlabel("time [s]")
    return fig


def vestibular_figure() -> Any:
    """Step responses of the vestibular models (otolith, semicircular canals); they do not
    depend on the washout set. Returns the Figure."""
    plt = pyplot()
    tv = np.arange(0.0, 60.0, 0.01)
    ones = np.ones((tv.size, 3))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained")
    fig.suptitle("Vestibular models (Reid & Nahon 1985 parameters): responses to unit steps")
    oto = OtolithModel().simulate(tv, ones)
    can = CanalModel().simulate(tv, ones)
    models = (
        (oto, ("x", "y", "z"), "otolith", "specific force"),
        (can, ("roll", "pitch", "yaw"), "semicircular canals", "angular velocity"),
    )
    for ax, (y, labels, model, what) in zip(axes, models, strict=True):
        groups: list[tuple[list[str], np.ndarray]] = []
        for j, lab in enumerate(labels):
            for g in groups:
                if _same(g[1], y[:, j]):
                    g[0].append(lab)
                    break
            else:
                groups.append(([lab], y[:, j]))
        for k, (names, yy) in enumerate(groups):
            ax.plot(tv, yy, label=" = ".join(names), **_STYLES[k % len(_STYLES)])
        ax.set_title(f"{model}: unit step of {what} at t = 0", fontsize="medium")
        ax.set_ylabel("sensed, per unit of input [-]")
    axes[1].axhline(0.0, color="k", lw=0.8)
    for a in axes:
        a.set_xlabel("time [s]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize="small")
    return fig


#: What :func:`plot_washout` says of a washout without a frequency response.
NO_FREQUENCY_RESPONSE = (
    "no frequency response: the model-predictive washout solves a constrained QP each sample "
    "(nonlinear; its output depends on the amplitude and on the workspace left), so only its "
    "step responses are drawn"
)

#: The optimal washout's input and pose names, in the order of its state space.
_IN = ("f_x", "f_y", "f_z", "p", "q", "r")
_OUT = ("x", "y", "z", "roll", "pitch", "yaw")
#: Panels of the LTI Bode figure: (inputs are forces, outputs are positions), title, unit.
_LTI_PANELS = (
    ((True, True), "specific force -> position", "m/(m/s^2)"),
    ((True, False), "specific force -> angle (tilt)", "rad/(m/s^2)"),
    ((False, False), "angular rate -> angle", "rad/(rad/s)"),
    ((False, True), "angular rate -> position", "m/(rad/s)"),
)


def _is_lti(washout: Any) -> bool:
    return all(hasattr(washout, k) for k in ("a_d", "b_d", "c_d", "d_d", "dt"))


def _lti_response(washout: Any, w: np.ndarray) -> np.ndarray:
    """``H(e^{j w dt})`` (n_w, 6, 6) of the washout's discrete state space (pose x input)."""
    a, b, c, d = washout.a_d, washout.b_d, washout.c_d, washout.d_d
    z = np.exp(1j * np.asarray(w, dtype=np.float64) * washout.dt)
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(zk * eye - a, b) + d for zk in z])


def lti_pairs(washout: Any) -> dict[str, list[tuple[int, int]]]:
    """The (pose, input) entries of a linear washout's filter that are not zero, by panel
    (:data:`_LTI_PANELS` title): an entry whose gain stays below 1e-9 of the largest at every
    frequency is left out."""
    h = np.abs(_lti_response(washout, np.logspace(-3, 1, 40)))
    peak = h.max(axis=0)
    tol = 1e-9 * float(peak.max())
    out: dict[str, list[tuple[int, int]]] = {}
    for (force_in, pos_out), title, _unit in _LTI_PANELS:
        pairs = [
            (i, j)
            for j in (range(3) if force_in else range(3, 6))
            for i in (range(3) if pos_out else range(3, 6))
            if peak[i, j] > tol
        ]
        if pairs:
            out[title] = pairs
    return out


def lti_response_at(washout: Any, omega: float) -> dict[str, Any]:
    """Gain [the panel's unit] and phase [deg] at ``omega`` [rad/s] of each non-zero entry
    of a linear washout's filter (:func:`lti_pairs`), keyed ``"f_x -> x"``."""
    h = _lti_response(washout, np.array([omega]))[0]
    out: dict[str, Any] = {}
    for title, pairs in lti_pairs(washout).items():
        out[title] = {}
        for i, j in pairs:
            v = complex(h[i, j])
            out[title][f"{_IN[j]} -> {_OUT[i]}"] = {
                "gain": abs(v),
                "phase_deg": math.degrees(math.atan2(v.imag, v.real)),
            }
    return out


def lti_bode_figure(washout: Any, name: str = "") -> Any:
    """Bode diagrams of a linear washout's whole filter (the optimal washout's discrete state
    space, from the vehicle input's deviation from rest to the pose): one column per kind of
    entry (:data:`_LTI_PANELS`: one unit per axis), gain [dB re 1 of the column's unit] and
    phase [deg] against frequency [rad/s] up to the Nyquist frequency. Returns the Figure."""
    plt = pyplot()
    panels = lti_pairs(washout)
    units = {title: unit for _k, title, unit in _LTI_PANELS}
    w = np.logspace(-3, math.log10(0.99 * math.pi / washout.dt), 600)
    h = _lti_response(washout, w)
    ncol = max(1, len(panels))
    fig, axes = plt.subplots(
        2, ncol, figsize=(4.6 * ncol, 7), sharex=True, squeeze=False, layout="constrained"
    )
    fig.suptitle(
        f"Washout {name or '(unnamed set)'}: Bode diagrams of its filter, vehicle input to "
        f"platform pose ({1.0 / washout.dt:g} Hz, Tustin)"
    )
    for col, (title, pairs) in enumerate(panels.items()):
        ax_mag, ax_ph = axes[0, col], axes[1, col]
        for k, (i, j) in enumerate(pairs):
            style = _STYLES[k % len(_STYLES)]
            label = f"{_IN[j]} -> {_OUT[i]}"
            hij = h[:, i, j]
            ax_mag.semilogx(w, 20 * np.log10(np.maximum(np.abs(hij), 1e-12)), label=label, **style)
            ph = np.degrees(np.unwrap(np.angle(hij)))
            ph -= 360.0 * np.round(ph[0] / 360.0)  # the low-frequency end within (-180, 180]
            ax_ph.semilogx(w, ph, label=label, **style)
        for a in (ax_mag, ax_ph):
            a.axvspan(*WAVE_BAND, color="tab:cyan", alpha=0.15, lw=0, label="wave periods 4-20 s")
            a.grid(True, which="both", alpha=0.3)
        ax_mag.set_ylabel(f"gain [dB re 1 {units[title]}]")
        ax_ph.set_ylabel("phase [deg]")
        ax_mag.set_title(title, fontsize="medium")
        ax_mag.legend(fontsize="small", loc="best")
        ax_ph.set_xlabel("frequency [rad/s]")
    return fig


def plot_washout(
    washout: Any, out_dir: str | Path, name: str = "", duration_s: float | None = None
) -> dict[str, Any]:
    """Write ``bode.png`` (linear washouts only), ``steps.png`` and ``vestibular.png`` into
    ``out_dir``; ``name`` (a preset or a parameter file) goes into the titles.

    Parameters
    ----------
    washout : ClassicalWashout, OptimalWashout or MPCWashout
        Any washout with ``run`` and ``dt``.
    out_dir : str or Path
    name : str
    duration_s : float, optional
        Length of each step test [s] (default 60 s; 20 s for a washout without a frequency
        response, the model-predictive one, which solves a QP every sample).

    Returns
    -------
    dict
        ``files``; ``kind`` (``"classical"``, ``"linear"`` or ``"nonlinear"``); ``channels``
        (the classical set's :func:`active_channels`, or the optimal filter's non-zero entries
        by panel); ``at_10s_period`` (:func:`channel_response_at` or :func:`lti_response_at`;
        empty for the model-predictive washout); ``frequency_response`` (None, or why there is
        none); ``step_duration_s``.
    """
    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    omega_10 = 2 * math.pi / 10.0
    figures: list[tuple[str, Any]] = []
    why: str | None = None
    if isinstance(washout, ClassicalWashout):
        kind = "classical"
        channels: dict[str, list[Any]] = {k: list(v) for k, v in active_channels(washout).items()}
        at_10 = channel_response_at(washout, omega_10)
        figures.append(("bode.png", bode_figure(washout, name)))
    elif _is_lti(washout):
        kind = "linear"
        channels = {
            t: [f"{_IN[j]} -> {_OUT[i]}" for i, j in pairs]
            for t, pairs in lti_pairs(washout).items()
        }
        at_10 = lti_response_at(washout, omega_10)
        figures.append(("bode.png", lti_bode_figure(washout, name)))
    else:
        kind, channels, at_10, why = "nonlinear", {}, {}, NO_FREQUENCY_RESPONSE
    if duration_s is None:
        duration_s = 60.0 if why is None else 20.0
    figures.append(("steps.png", steps_figure(washout, name, duration_s)))
    figures.append(("vestibular.png", vestibular_figure()))
    files = []
    for fname, fig in figures:
        path = out / fname
        fig.savefig(path, dpi=100)
        plt.close(fig)
        files.append(str(path))
    return {
        "files": files,
        "kind": kind,
        "channels": channels,
        "at_10s_period": at_10,
        "frequency_response": why,
        "step_duration_s": duration_s,
    }
