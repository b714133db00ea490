"""``seacue rig jog``: one DOF or one actuator moved slowly and sinusoidally through the whole
safety chain, for commissioning a rig (wiring, actuator order and signs, one axis at a time).

:func:`jog_cue` builds the pose as a function of time that
:class:`~seacue.service.runner.ServiceRunner` takes in place of its source and washout
(``cue=``); the runner then engages the rig, blends the motion in over the soft start, limits
it, passes it through the last gate and parks at the end, exactly as ``seacue run`` does.
:class:`JogSource` stands in for the source (always fresh, nothing to read).

A DOF jog moves one pose component, ``A sin(2 pi t / T)``, the others held at neutral. An
actuator jog moves one actuator, ``l_i = l_home,i + A sin(2 pi t / T)``, the others held at
their home lengths; the pose is the forward kinematics of those lengths (the inverse
kinematics of the limit chain then gives them back). Amplitudes whose motion leaves the
workspace (the stroke less the service's margin, or the codec's envelope) are refused before
anything moves.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.errors import ConfigError, KinematicsError
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics, inverse_kinematics
from seacue.service.config import ServiceConfig
from seacue.service.runner import ServiceRunner

__all__ = ["DOF_NAMES", "JogRunner", "JogSource", "jog_cue", "jog_path", "run_jog"]


#: Pose components by name, in pose order; the last three are angles.
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


class JogSource:
    """The motion source of a jog: always fresh, no vehicle motion (the cue is the pose)."""

    name = "jog"
    mode = "jog"
    finished = False
    accepted = 1
    rejected: dict[str, int] = {}  # noqa: RUF012 - never written: nothing is ever rejected

    def __init__(self) -> None:
        self._sample = (np.array([0.0, 0.0, -9.80665]), np.zeros(3), np.zeros(3))

    def start(self, now: float) -> None:
        pass

    def read(self, now: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        return self._sample

    def age(self, now: float) -> float:
        return 0.0

    def health(self, now: float) -> str:
        return "ok"

    def stats(self) -> dict[str, Any]:
        return {"kind": "jog", "accepted": 1, "rejected": {}}

    def close(self) -> None:
        pass


def jog_path(
    geometry: StewartGeometry,
    dof: str | None = None,
    amplitude: float = 0.0,
    actuator: int | None = None,
    amplitude_m: float = 0.0,
    period_s: float = 10.0,
) -> Callable[[float], FloatArray]:
    """The jog pose as a function of time ``t`` [s] (see the module docstring).

    Parameters
    ----------
    geometry : StewartGeometry
        The rig.
    dof : str, optional
        One of :data:`DOF_NAMES`; then ``amplitude`` is in metres (surge, sway, heave) or
        radians (roll, pitch, yaw).
    actuator : int, optional
        Actuator number 1..6; then ``amplitude_m`` [m] is its length amplitude.
    period_s : float
        Period of the sine [s].

    Raises
    ------
    ConfigError
        If neither or both of ``dof`` and ``actuator`` are given, or a value is out of range.
    """
    if (dof is None) == (actuator is None):
        raise ConfigError("jog: give either a DOF (--dof) or an actuator (--actuator)")
    if not (math.isfinite(period_s) and 1.0 <= period_s <= 600.0):
        raise ConfigError(f"jog: --period-s must be in [1, 600] s, got {period_s}")
    w = 2.0 * math.pi / period_s
    if dof is not None:
        if dof not in DOF_NAMES:
            raise ConfigError(f"jog: --dof must be one of {', '.join(DOF_NAMES)}, got {dof!r}")
        if not (math.isfinite(amplitude) and amplitude > 0.0):
            raise ConfigError(f"jog: --amplitude must be > 0, got {amplitude}")
        k = DOF_NAMES.index(dof)

        def dof_pose(t: float) -> FloatArray:
            q = np.zeros(6)
            q[k] = amplitude * math.sin(w * t)
            return q

        return dof_pose
    assert actuator is not None
    if not (isinstance(actuator, int) and 1 <= actuator <= 6):
        raise ConfigError(f"jog: --actuator must be 1..6, got {actuator!r}")
    if not (math.isfinite(amplitude_m) and amplitude_m > 0.0):
        raise ConfigError(f"jog: --amplitude-m must be > 0 m, got {amplitude_m}")
    home = geometry.home_lengths
    i = actuator - 1
    guess: list[FloatArray | None] = [None]

    def actuator_pose(t: float) -> FloatArray:
        lengths = home.copy()
        lengths[i] += amplitude_m * math.sin(w * t)
        q = forward_kinematics(geometry, lengths, guess=guess[0])
        guess[0] = q
        return q

    return actuator_pose


def jog_cue(
    geometry: StewartGeometry,
    band: tuple[float, float],
    pose_box: FloatArray | None = None,
    samples: int = 400,
    **kw: Any,
) -> Callable[[float], FloatArray]:
    """:func:`jog_path`, checked over one period: every pose's lengths inside ``band`` [m]
    and every pose inside ``pose_box`` (6, 2) [m, rad] where given.

    Raises
    ------
    ConfigError
        Naming the amplitude and the limit it would break.
    """
    path = jog_path(geometry, **kw)
    period = float(kw.get("period_s", 10.0))
    lo, hi = band
    what = (
        f"--dof {kw['dof']} --amplitude {kw.get('amplitude')}"
        if kw.get("dof") is not None
        else f"--actuator {kw.get('actuator')} --amplitude-m {kw.get('amplitude_m')}"
    )
    for t in np.linspace(0.0, period, samples):
        try:
            q = path(float(t))
        except KinematicsError as exc:
            raise ConfigError(f"jog: {what} leaves the workspace ({exc})") from None
        lengths = inverse_kinematics(geometry, q)
        if lengths.min() < lo or lengths.max() > hi:
            raise ConfigError(
                f"jog: {what} leaves the workspace: lengths reach "
                f"[{lengths.min():.4f}, {lengths.max():.4f}] m, allowed [{lo:.4f}, {hi:.4f}] m "
                "(the stroke less limits.stroke_margin_m); use a smaller amplitude"
            )
        if pose_box is not None and (np.any(q < pose_box[:, 0]) or np.any(q > pose_box[:, 1])):
            raise ConfigError(
                f"jog: {what} leaves the codec's envelope at pose {np.round(q, 4).tolist()}"
            )
    return path


def run_jog(
    cfg: ServiceConfig,
    status: Callable[[str], None] | None = None,
    cycles: int = 3,
    transport: Any = None,
    **jog_kw: Any,
) -> dict[str, Any]:
    """Run a jog: engage, soft start, ``cycles`` periods of the jog path, fade, park.

    Parameters
    ----------
    cfg : ServiceConfig
        The service config (its rig, link, limits and engage settings are used; its source
        and washout are not).
    status : callable, optional
        Receives a line every ``cfg.status_interval_s`` with the commanded and measured
        lengths side by side.
    cycles : int
        Periods of the sine to run (after the soft start).
    transport : RigTransport, optional
        Overrides the configured link (tests).
    **jog_kw
        ``dof`` and ``amplitude``, or ``actuator`` and ``amplitude_m``, and ``period_s``
        (:func:`jog_path`).

    Returns
    -------
    dict
        The service summary plus ``jog``: what was asked, and per actuator the range of the
        commanded and of the measured lengths [m] and the correlation of the two (a swapped
        or reversed actuator shows as a range on the wrong actuator or a negative
        correlation).

    Raises
    ------
    ConfigError
        If the amplitude leaves the workspace (nothing is sent then).
    """
    if not (isinstance(cycles, int) and 1 <= cycles <= 100):
        raise ConfigError(f"jog: --cycles must be 1..100, got {cycles!r}")
    period = float(jog_kw.get("period_s", 10.0))
    duration = cfg.engage.soft_start_s + cycles * period
    cfg = dataclasses.replace(cfg, duration_s=duration)
    holder: dict[str, Callable[[float], FloatArray]] = {}

    def cue(t: float) -> FloatArray:
        return holder["path"](t)

    with JogRunner(cfg, source=JogSource(), transport=transport, cue=cue) as runner:
        holder["path"] = jog_cue(cfg.geometry, runner.band, runner.pose_box, **jog_kw)
        if status is not None:
            runner.status_cb = lambda _line: status(runner.jog_line())
        res = runner.run()
    res["jog"] = {**{k: v for k, v in jog_kw.items() if v is not None}, **runner.jog_report()}
    res["jog"]["cycles"] = cycles
    return res


class JogRunner(ServiceRunner):
    """A :class:`~seacue.service.runner.ServiceRunner` that also keeps the commanded and
    measured lengths of every tick of the jog, for the side-by-side line and the report."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._cmd: list[FloatArray] = []
        self._meas: list[FloatArray] = []

    def tick(self, now: float, mono: float) -> Any:
        sp = super().tick(now, mono)
        st = self.feedback.last
        if self.phase in ("soft_start", "running") and st is not None and st.lengths is not None:
            self._cmd.append(self.session.sent.lengths.copy())
            self._meas.append(np.asarray(st.lengths, dtype=np.float64))
        return sp

    def jog_line(self) -> str:
        """Commanded and measured lengths side by side [m]."""
        st = self.feedback.last
        cmd = " ".join(f"{v:.4f}" for v in self.session.sent.lengths)
        meas = "-"
        if st is not None and st.lengths is not None:
            meas = " ".join(f"{v:.4f}" for v in st.lengths)
        return (
            f"jog t {self._now:6.1f} s | {self.phase} | cue {self.cue_gain:.2f} | "
            f"cmd {cmd} | measured {meas}"
        )

    def jog_report(self) -> dict[str, Any]:
        """Per actuator: the range of the commanded and measured lengths [m], their
        correlation (None for an actuator that did not move), the largest difference [m]."""
        if len(self._cmd) < 3:
            return {"samples": len(self._cmd)}
        c = np.array(self._cmd)
        m = np.array(self._meas)
        corr: list[float | None] = []
        for i in range(6):
            moved = float(c[:, i].std()) > 1e-6 and float(m[:, i].std()) > 1e-6
            corr.append(float(np.corrcoef(c[:, i], m[:, i])[0, 1]) if moved else None)
        return {
            "samples": len(c),
            "commanded_range_m": (c.max(axis=0) - c.min(axis=0)).round(6).tolist(),
            "measured_range_m": (m.max(axis=0) - m.min(axis=0)).round(6).tolist(),
            "correlation": corr,
            "largest_difference_m": float(np.abs(c - m).max()),
        }
