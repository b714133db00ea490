"""What ``seacue config check`` finds in a service config beyond its keys and ranges.

:func:`parse_config <seacue.service.config.parse_config>` checks each key on its own. The
checks here look at what the run will open and at how the tables fit together:

- :func:`open_checks <seacue.service.openchecks.open_checks>`: every file and port the run
  opens at start and the rig codec, built as the run builds it. ``seacue run`` runs these
  first and refuses to start on an error, so the two agree.
- :func:`cross_checks`: codec envelopes and value ranges against the workspace and the
  washout's output limits (naming a pose the codec's range cuts), the park timeout
  against the park ramp of a rig without feedback, the frame rate a Moog MBC expects.
- :func:`rig_checks`: the service's ``[rig]`` limits and protocol tables against the rig's
  own configuration (a ``seacue mock-rig`` config), and for the Moog protocol against the
  published 6DOF2000E figures.

Each finding has a level (``"error"`` or ``"warning"``), the config keys it is about and one
sentence saying what happens at run time.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.cueing.choice import WashoutChoice
from seacue.cueing.mpc import MPCParams
from seacue.cueing.optimal import OptimalParams
from seacue.cueing.params import ClassicalParams
from seacue.errors import SeacueError
from seacue.service.config import ServiceConfig
from seacue.service.openchecks import Finding, open_checks
from seacue.service.plausible import PlausibleSettings
from seacue.service.rigfile import RigConfig

__all__ = [
    "MOOG_A_MAX_MPS2",
    "MOOG_V_MAX_M_S",
    "Finding",
    "check_config",
    "cross_checks",
    "mpc_actuator_speed",
    "open_checks",
    "optimal_l1_gains",
    "rig_checks",
    "washout_bounds",
]

log = logging.getLogger(__name__)

G = 9.80665
#: Rough 6DOF2000E linear rate [m/s] and acceleration [m/s^2] (0.5 m/s, 0.6 g): figures from
#: memory in public notes, not from a Moog datasheet (CDS7238 has the real ones).
MOOG_V_MAX_M_S = 0.5
MOOG_A_MAX_MPS2 = 0.6 * G

_POSE_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
_ROTATION = (False, False, False, True, True, True)


def _err(keys: tuple[str, ...], message: str) -> Finding:
    return Finding("error", keys, message)


def _warn(keys: tuple[str, ...], message: str) -> Finding:
    return Finding("warning", keys, message)


def _fmt(name: str, v: float) -> str:
    if _ROTATION[_POSE_NAMES.index(name)]:
        return f"{math.degrees(v):+.1f} deg"
    return f"{v:+.3f} m"


# -- how the tables fit together ------------------------------------------------------------------


def _rate_channel_gain(wn: float, zeta: float) -> float:
    """The L1 norm of the rotational high-pass ``s / (s^2 + 2 zeta wn s + wn^2)`` (the angle
    it makes from an angular rate): the largest angle per unit of a bounded rate [s]."""
    from scipy import signal

    t = np.linspace(0.0, 40.0 / (zeta * wn) + 40.0 / wn, 20001)
    _, h = signal.impulse(([1.0, 0.0], [1.0, 2.0 * zeta * wn, wn * wn]), T=t)
    return float(np.trapezoid(np.abs(h), t))


def _classical_bounds(params: ClassicalParams) -> tuple[list[float], list[str]]:
    w = "washout.classical"
    bounds = [float(v) for v in params.position_limit]
    why = [f"{w}.position_limit"] * 3
    rot = [
        params.rate_limit[i] * _rate_channel_gain(params.hp_rate_wn[i], params.hp_rate_zeta[i])
        for i in range(3)
    ]
    tilt = math.radians(params.tilt_limit_deg)
    for i in range(2):
        if params.attitude_channel:
            bounds.append(tilt + math.radians(params.attitude_limit_deg[i]))
            why.append(f"{w}.tilt_limit_deg + attitude_limit_deg")
        else:
            bounds.append(tilt + rot[i])
            why.append(f"{w}.tilt_limit_deg + rate_limit")
    bounds.append(rot[2])
    why.append(f"{w}.rate_limit")
    return bounds, why


#: The impulse response of the optimal washout's filter is summed until its terms are this
#: small against the sum [-] (or :data:`L1_MAX_S` of it).
L1_TOL = 1e-9
L1_MAX_S = 3600.0


def optimal_l1_gains(params: OptimalParams, dt: float) -> FloatArray:
    """The induced infinity-norm gains of the optimal washout's discrete filter, (6, 6): entry
    ``(i, j)`` is the sum of the magnitudes of its impulse response from input ``j`` (the
    deviation of ``f_x, f_y, f_z`` [m/s^2] from rest, ``omega`` [rad/s]) to pose ``i`` [m,
    rad], so that ``|pose_i| <= sum_j L1_ij max|u_j|`` for any input (the bound is reached by
    an input of the signs of the impulse response reversed in time)."""
    from seacue.cueing.optimal import OptimalWashout

    wo = OptimalWashout(params, dt)
    a, b, c, d = wo.a_d, wo.b_d, wo.c_d, wo.d_d
    total = np.abs(d).copy()
    x = b.copy()  # A^(m-1) B
    for _ in range(int(L1_MAX_S / dt)):
        h = np.abs(c @ x)
        total += h
        if float(h.max()) <= L1_TOL * max(float(total.max()), 1e-300):
            break
        x = a @ x
    return np.asarray(total)


def _optimal_bounds(
    params: OptimalParams, dt: float, inputs: PlausibleSettings | None
) -> tuple[list[float], list[str]]:
    w = "washout.optimal"
    if inputs is None:
        return [math.inf] * 6, [f"{w} (a linear filter: no bound without an input bound)"] * 6
    umax = np.array(
        [inputs.f_max_mps2, inputs.f_max_mps2, inputs.f_max_mps2 + G, *[inputs.omega_max_rad_s] * 3]
    )
    gains = optimal_l1_gains(params, dt)
    bounds = [float(v) for v in gains @ umax]
    why = [f"{w} (its filter's L1 gain times source.plausible f_max_mps2, omega_max_rad_s)"] * 6
    return bounds, why


def _mpc_bounds(params: MPCParams, fallback: ClassicalParams) -> tuple[list[float], list[str]]:
    w = "washout.mpc"
    own = [*params.position_limit, *np.radians(params.angle_limit_deg).tolist()]
    keys = [f"{w}.position_limit"] * 3 + [f"{w}.angle_limit_deg"] * 3
    fb, fb_why = _classical_bounds(fallback)
    bounds, why = [], []
    for i in range(6):
        if fb[i] > own[i]:
            bounds.append(fb[i])
            why.append(f"{fb_why[i]} (the fallback; {keys[i]} otherwise)")
        else:
            bounds.append(float(own[i]))
            why.append(keys[i])
    return bounds, why


def washout_bounds(
    params: ClassicalParams | OptimalParams | MPCParams | WashoutChoice,
    dt: float = 0.01,
    inputs: PlausibleSettings | None = None,
    fallback: ClassicalParams | None = None,
) -> tuple[list[float], list[str]]:
    """The largest magnitude of each pose DOF the washout can command, whatever its input,
    and what sets it.

    Classical: surge, sway and heave ``position_limit`` (the workspace limiter's bound); roll
    and pitch the tilt (``tilt_limit_deg``) plus the attitude channel's soft limit
    (``attitude_limit_deg``) or, without the attitude channel, the rotational channel; yaw the
    rotational channel, ``rate_limit`` times the L1 norm of its high-pass (ignoring the
    Euler-rate transformation, so a bound to about ``1 / cos(pitch)``).

    Optimal: a linear filter has no bound of its own; with ``inputs`` (the ranges every input
    sample must lie in, ``[source.plausible]``) the bound is the filter's induced
    infinity-norm gain (:func:`optimal_l1_gains`, at the sample time ``dt`` [s]) times the
    largest input deviation from rest (``f_max_mps2`` on ``f_x, f_y``, ``f_max_mps2 + g`` on
    ``f_z``, ``omega_max_rad_s``), reached by a worst-case input; without, infinite.

    Model-predictive: its constraints ``position_limit`` and ``angle_limit_deg`` (softened by a
    slack with an exact penalty: the run reports the largest used, ``violation_max``), or the
    classical fallback's bound where that is larger (a failed or late solve blends into the
    classical washout's output; ``fallback``, default the ship preset, or the choice's
    classical set).

    Returns
    -------
    (list of float, list of str)
        Bounds in pose order [m, m, m, rad, rad, rad] and the keys behind each.
    """
    if isinstance(params, WashoutChoice):
        choice = params
        if choice.algorithm == "optimal":
            return _optimal_bounds(choice.optimal, dt, inputs)
        if choice.algorithm == "mpc":
            return _mpc_bounds(choice.mpc, choice.classical)
        return _classical_bounds(choice.classical)
    if isinstance(params, OptimalParams):
        return _optimal_bounds(params, dt, inputs)
    if isinstance(params, MPCParams):
        from seacue.cueing.presets import CLASSICAL_PRESETS

        return _mpc_bounds(params, CLASSICAL_PRESETS["ship"] if fallback is None else fallback)
    return _classical_bounds(params)


def _reach(cfg: ServiceConfig) -> list[tuple[str, float, str]]:
    """Per DOF and sign, the largest single-DOF pose both the washout and the workspace
    allow (the washout alone with ``limits.pose_limiter = false``): ``(name, signed value,
    what limits it)``."""
    from seacue.platform.workspace import Workspace

    exc = Workspace(cfg.geometry, margin=cfg.limits.stroke_margin_m).excursions(tol=1e-5)
    bounds, why = washout_bounds(cfg.washout_choice, cfg.dt, cfg.source.plausible)
    out = []
    for i, name in enumerate(_POSE_NAMES):
        for k, sign in ((0, -1.0), (1, 1.0)):
            ws = abs(exc[name][k])
            if bounds[i] < ws or not cfg.limits.pose_limiter:  # nothing else bounds it then
                out.append((name, sign * bounds[i], f"the washout ({why[i]})"))
            else:
                out.append((name, sign * ws, "the workspace (rig, limits.stroke_margin_m)"))
    return out


def _merge(
    found: list[tuple[str, float, str, str, str]],
    level: str,
    codec: str,
    tail: str,
    washout_key: str = "washout.classical",
) -> list[Finding]:
    """One finding per DOF from rows ``(name, value, what limits it, key, the codec's end)``
    of both signs; ``codec`` names what refuses (the envelope, the value range);
    ``washout_key`` the washout's table."""
    out = []
    for name in _POSE_NAMES:
        rows = [r for r in found if r[0] == name]
        if not rows:
            continue
        whats = list(dict.fromkeys(r[2] for r in rows))
        if len(rows) == 2 and abs(rows[0][1] + rows[1][1]) < 1e-12 and len(whats) == 1:
            poses = "+-" + _fmt(name, abs(rows[0][1]))[1:]
        else:
            poses = " and ".join(_fmt(name, r[1]) for r in rows)
        ends = " and ".join(dict.fromkeys(r[4] for r in rows))
        keys = tuple(dict.fromkeys(r[3] for r in rows))
        out.append(
            Finding(
                level,
                (*keys, "rig", washout_key),
                f"a {name} of {poses} is reachable (limited by {' and '.join(whats)}) but "
                f"outside {codec} ({ends}): {tail}",
            )
        )
    return out


def _moog_envelope(cfg: ServiceConfig, reach: list[tuple[str, float, str]]) -> list[Finding]:
    from seacue.link.moog import DOF_ORDER

    m = cfg.moog
    found = []
    for name, v, what in reach:
        pose = np.zeros(6)
        pose[_POSE_NAMES.index(name)] = v
        dof = m.pose_to_dof(pose)
        bad = m.outside_envelope(dof)
        if not bad:
            continue
        j = DOF_ORDER.index(bad[0])
        lo, hi = m.envelope[j]
        end = lo if dof[j] - m.neutral[j] < 0 else hi
        key = "moog.envelope_lo" if end == lo else "moog.envelope_hi"
        unit_end = f"{math.degrees(end):+.1f} deg" if j in (0, 1, 4) else f"{end:+.3f} m"
        found.append((name, v, what, key, f"{bad[0]} {unit_end} about neutral"))
    return _merge(
        found,
        "warning",
        "the Moog envelope",
        "the limits clip such poses to the envelope (the cue is cut there; nothing is refused "
        "or held); widen the envelope if the MBC allows it, or narrow the washout limits",
        f"washout.{cfg.washout_algorithm}",
    )


def _template_range(cfg: ServiceConfig, reach: list[tuple[str, float, str]]) -> list[Finding]:
    from seacue.platform.kinematics import inverse_kinematics

    vr = cfg.template.value_range
    if vr is None:
        return []
    vlo, vhi = min(vr), max(vr)
    g = cfg.geometry
    m = cfg.limits.stroke_margin_m
    ulo, uhi = g.stroke[0] + m, g.stroke[1] - m
    if vlo <= ulo and vhi >= uhi:
        return []
    found = []
    for name, v, what in reach:
        pose = np.zeros(6)
        pose[_POSE_NAMES.index(name)] = v
        lengths = inverse_kinematics(g, pose)
        lo, hi = float(lengths.min()), float(lengths.max())
        if lo < vlo or hi > vhi:
            bad = lo if lo < vlo else hi
            found.append(
                (
                    name,
                    v,
                    what,
                    "template.value_range",
                    f"needs a length of {bad:.4f} m",
                )
            )
    out = _merge(
        found,
        "warning",
        f"template.value_range [{vlo:g}, {vhi:g}] m",
        "the limits keep every length inside the range, so such poses are scaled back toward "
        "neutral (the cue is cut there; nothing is refused or held)",
        f"washout.{cfg.washout_algorithm}",
    )
    if not out:
        out.append(
            _warn(
                ("template.value_range", "rig.stroke", "limits.stroke_margin_m"),
                f"template.value_range [{vlo:g}, {vhi:g}] m is narrower than the usable stroke "
                f"[{ulo:g}, {uhi:g}] m: no single-DOF pose the washout makes needs more, but "
                "a combined one is scaled back toward neutral",
            )
        )
    return out


def _ramp_speed() -> float:
    from seacue.link.session import RigSession

    default = RigSession.__dataclass_fields__["ramp_speed"].default
    assert isinstance(default, float)
    return default


def _park_ramp(cfg: ServiceConfig) -> list[Finding]:
    from seacue.service.runner import make_codec

    try:
        if make_codec(cfg).has_feedback:
            return []
    except SeacueError:
        return []  # reported by open_checks
    g = cfg.geometry
    v = _ramp_speed()
    park = g.park_lengths
    normal = float(np.max(np.abs(g.home_lengths - park))) / v
    m = cfg.limits.stroke_margin_m
    worst = max(float(np.max(g.stroke[1] - m - park)), float(np.max(park - g.stroke[0] - m))) / v
    t = cfg.engage.park_timeout_s
    if t < normal:
        return [
            _err(
                ("engage.park_timeout_s",),
                f"engage.park_timeout_s {t:g} s is shorter than the park ramp of a rig without "
                f"feedback ({normal:.1f} s from neutral to the park lengths at {v:g} m/s): the "
                "run would end before the rig is parked",
            )
        ]
    if t < worst:
        return [
            _warn(
                ("engage.park_timeout_s",),
                f"engage.park_timeout_s {t:g} s is shorter than the longest park ramp of a rig "
                f"without feedback ({worst:.1f} s from a stroke end at {v:g} m/s), as after a "
                "fault mid-motion",
            )
        ]
    return []


def _preview(cfg: ServiceConfig) -> list[Finding]:
    """A wave preview asked of a source that cannot predict (the UDP source)."""
    if cfg.washout_algorithm != "mpc" or not cfg.washout_mpc.preview:
        return []
    if cfg.source.kind in ("ship", "replay"):
        return []
    return [
        _warn(
            ("washout.mpc.preview", "source.kind"),
            f"washout.mpc.preview is on but the {cfg.source.kind} source cannot predict its "
            "motion: the model-predictive washout holds its reference over the horizon",
        )
    ]


def mpc_actuator_speed(cfg: ServiceConfig) -> float:
    """The fastest actuator speed [m/s] the MPC's velocity constraints allow at neutral: the
    largest row of ``|J| v_max`` with ``J`` the length Jacobian at neutral
    (:func:`seacue.platform.kinematics.length_jacobian`) and ``v_max`` the MPC's
    ``velocity_limit`` and ``angular_velocity_limit_deg`` (a box in pose rates; any corner of
    it can be commanded)."""
    from seacue.platform.kinematics import length_jacobian

    p = cfg.washout_mpc
    jac = length_jacobian(cfg.geometry, np.zeros(6))
    vmax = np.array([*p.velocity_limit, *np.radians(p.angular_velocity_limit_deg)])
    return float(np.max(np.abs(jac) @ vmax))


def _mpc_speed(cfg: ServiceConfig) -> list[Finding]:
    """The MPC's velocity box against the rig's actuator speed."""
    if cfg.washout_algorithm != "mpc":
        return []
    v = mpc_actuator_speed(cfg)
    vmax = cfg.geometry.max_velocity
    if v <= vmax:
        return []
    return [
        _warn(
            (
                "washout.mpc.velocity_limit",
                "washout.mpc.angular_velocity_limit_deg",
                "rig.max_velocity",
            ),
            f"the MPC's velocity limits allow actuator speeds up to {v:.2f} m/s (at neutral), "
            f"above rig.max_velocity {vmax:g} m/s: where its plan goes faster, the actuator "
            "rate limiter cuts it (the MPC does not know) and the cue differs from the plan",
        )
    ]


def cross_checks(cfg: ServiceConfig) -> list[Finding]:
    """How the tables fit together (see the module docstring).

    Parameters
    ----------
    cfg : ServiceConfig

    Returns
    -------
    list of Finding
    """
    out: list[Finding] = []
    proto = cfg.link.protocol
    if proto == "moog" and cfg.moog.mode == "dof":
        out += _moog_envelope(cfg, _reach(cfg))
    if proto == "template":
        out += _template_range(cfg, _reach(cfg))
    out += _park_ramp(cfg)
    out += _preview(cfg)
    out += _mpc_speed(cfg)
    if proto == "moog" and abs(cfg.rate_hz - 60.0) > 1e-9:
        out.append(
            _warn(
                ("service.rate_hz", "link.protocol"),
                f"service.rate_hz is {cfg.rate_hz:g} Hz; a 6DOF2000E is driven at a fixed 60 Hz "
                "in the public host code (MCIS), and the MBC latches LOW_IDLE_RATE when frames "
                "come too slowly: confirm the rate in its documentation",
            )
        )
    return out


# -- the rig's own configuration ------------------------------------------------------------------


def _fields(obj: Any) -> dict[str, Any]:
    return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}


def rig_checks(
    cfg: ServiceConfig, rig: RigConfig | None = None, rig_origin: str = "rig config"
) -> list[Finding]:
    """The service's ``[rig]`` limits and protocol tables against the rig's own.

    Parameters
    ----------
    cfg : ServiceConfig
    rig : RigConfig, optional
        A mock rig's configuration (:func:`seacue.service.rigfile.load_rig_config`);
        None: only the published 6DOF2000E figures, for the Moog protocol.
    rig_origin : str
        The rig file's name, for the messages.

    Returns
    -------
    list of Finding
    """
    out: list[Finding] = []
    g = cfg.geometry
    if rig is not None:
        r = rig.geometry
        for key, unit in (("max_velocity", "m/s"), ("max_acceleration", "m/s^2")):
            mine, theirs = getattr(g, key), getattr(r, key)
            if mine > theirs * (1.0 + 1e-9):
                out.append(
                    _err(
                        (f"rig.{key}", f"{rig_origin}: rig.{key}"),
                        f"rig.{key} {mine:g} {unit} exceeds the rig's {theirs:g} {unit} "
                        f"({rig_origin}): the service would command actuators faster than the "
                        "rig can follow",
                    )
                )
        if g.stroke[0] < r.stroke[0] or g.stroke[1] > r.stroke[1]:
            out.append(
                _err(
                    ("rig.stroke", f"{rig_origin}: rig.stroke"),
                    f"rig.stroke {list(g.stroke)} m reaches beyond the rig's {list(r.stroke)} m "
                    f"({rig_origin})",
                )
            )
        mine_f, theirs_f = _fields(g), _fields(r)
        skip = {"max_velocity", "max_acceleration", "stroke"}
        differ = sorted(
            k
            for k in mine_f
            if k not in skip and not np.array_equal(np.asarray(mine_f[k]), np.asarray(theirs_f[k]))
        )
        if differ:
            out.append(
                _warn(
                    tuple(f"rig.{k}" for k in differ),
                    f"the service's rig geometry differs from {rig_origin} in "
                    f"{', '.join(differ)}: commanded lengths would put the rig in other poses",
                )
            )
        proto = cfg.link.protocol
        if proto in ("moog", "template"):
            mine_p, theirs_p = _fields(getattr(cfg, proto)), _fields(getattr(rig, proto))
            differ = sorted(k for k in mine_p if mine_p[k] != theirs_p[k])
            if differ:
                out.append(
                    _err(
                        tuple(f"{proto}.{k}" for k in differ),
                        f"[{proto}] differs from {rig_origin} in {', '.join(differ)}: the rig "
                        "would read the frames differently",
                    )
                )
        from seacue.rigsim.actuators import MockRigParams

        params = MockRigParams(**rig.mock_rig)
        if cfg.dt >= params.timeout_s:
            out.append(
                _err(
                    ("service.rate_hz", f"{rig_origin}: mock_rig.timeout_s"),
                    f"one tick ({cfg.dt * 1e3:.0f} ms) is longer than the rig's command timeout "
                    f"({params.timeout_s:g} s): it would time out between commands",
                )
            )
        ramp = float(np.max(np.abs(r.home_lengths - r.park_lengths))) / params.ramp_speed
        if proto != "template" and cfg.engage.park_timeout_s < ramp:
            out.append(
                _err(
                    ("engage.park_timeout_s", f"{rig_origin}: mock_rig.ramp_speed"),
                    f"engage.park_timeout_s {cfg.engage.park_timeout_s:g} s is shorter than the "
                    f"rig's own park ramp ({ramp:.1f} s at {params.ramp_speed:g} m/s)",
                )
            )
    if cfg.link.protocol == "moog":
        note = (
            "a figure from memory in public notes, not a Moog datasheet: confirm it in the "
            "6DOF2000E documentation (CDS7238)"
        )
        if g.max_velocity > MOOG_V_MAX_M_S:
            out.append(
                _warn(
                    ("rig.max_velocity",),
                    f"rig.max_velocity {g.max_velocity:g} m/s is above the 6DOF2000E's linear "
                    f"rate of about {MOOG_V_MAX_M_S:g} m/s ({note})",
                )
            )
        if g.max_acceleration > MOOG_A_MAX_MPS2:
            out.append(
                _warn(
                    ("rig.max_acceleration",),
                    f"rig.max_acceleration {g.max_acceleration:g} m/s^2 is above the "
                    f"6DOF2000E's acceleration of about 0.6 g ({MOOG_A_MAX_MPS2:.2f} m/s^2; "
                    f"{note})",
                )
            )
    return out


def check_config(
    cfg: ServiceConfig, rig: RigConfig | None = None, rig_origin: str = "rig config"
) -> list[Finding]:
    """Every check: :func:`open_checks`, :func:`cross_checks` and :func:`rig_checks`."""
    return [*open_checks(cfg), *cross_checks(cfg), *rig_checks(cfg, rig, rig_origin)]
