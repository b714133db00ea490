"""The objective motion cueing test (OMCT) through the whole chain seacue runs at the rig.

The OMCT of ICAO 9625 (4th edition, Vol. I, the motion cueing appendix; Hosman & Advani 2016)
measures the frequency response of the complete motion cueing system: the motion drive
algorithm, the platform's limits and kinematics and the motion system itself, from the
vehicle's motion at the reference point to the motion the simulator produces there. Ten tests
at the twelve frequencies ``omega_k = 10^(-1 + 0.2 k)`` rad/s, ``k = 0..11``
(:data:`STANDARD_OMEGA`); seacue adds the same ten on the wave band of ships,
:data:`SHIP_BAND_OMEGA` (8 log-spaced points, 0.3-1.6 rad/s).

The chain, per sample at the service's tick rate (``--rate``, default the config's
``service.rate_hz``):

1. the washout of the config's ``[washout]`` table, stepped as the service steps it (the
   compiled step where a C compiler is available, else :class:`ClassicalWashout`), or the
   washout of the setup's factory (``OmctSetup.washout``, any washout of the common contract:
   :mod:`seacue.tools.omctwashout`);
2. :class:`~seacue.platform.chain.LimitChain` for the config's rig (pose limiter, inverse
   kinematics, actuator rate limiter; band = stroke less ``limits.stroke_margin_m``; a codec's
   own envelope, Moog DOF box or template value range, is not applied);
3. a pure transport delay ``delay_s`` (default one tick), quantised to the rig's sub-step;
4. the mock rig's actuators, :class:`~seacue.rigsim.actuators.ActuatorSim` (servo lag, speed
   and acceleration limits, ``[mock_rig]`` or its defaults), stepped at ``substep_s``;
5. forward kinematics of the rig's lengths, sampled at the tick, back to the platform pose,
   and :meth:`~seacue.motion.PlatformPose.felt_motion` at the head (default the platform
   centroid, ``head = (0, 0, 0)``; the vehicle's motion is given at the same reference point).

Test definitions (input -> output; gain units):

- rotational runs (``pitch``, ``roll``, ``yaw``): the vehicle rotates about the reference point,
  attitude ``A(omega) sin(omega t)`` on one axis, body rate ``A omega cos(omega t)``, and feels
  the gravity of that attitude, ``f = R^T (-g)`` (no translation). Direct tests
  (pitch->pitch, roll->roll, yaw->yaw): simulator angular velocity / vehicle angular velocity
  [-]. Cross tests pitch->surge and roll->sway: simulator specific force ``f_x`` resp. ``f_y`` /
  vehicle angular velocity [(m/s^2)/(rad/s)] (a simulator that reproduces the rotation one to
  one gives ``g / omega``: the gravity of the tilt);
- translational runs (``surge``, ``sway``, ``heave``): the vehicle does not rotate and its
  specific force varies by ``F sin(omega t)`` on one axis. Direct tests: simulator specific
  force / vehicle specific force [-]; cross tests surge->pitch and sway->roll: simulator
  angular velocity (pitch resp. roll rate) / vehicle specific force [(rad/s)/(m/s^2)].

Phase is the output's phase relative to the input signal [deg] (wrapped to (-180, 180]).

Input amplitudes. The standard's table of input amplitudes could not be read from a source
available here (neither ICAO 9625 nor the papers' full texts), so seacue chooses its own,
small enough that the chain stays linear for its presets (below the soft limits' knees, well
inside the stroke, the actuators far from their speed and acceleration limits) at every test
frequency: rotations :data:`ROTATION_AMPLITUDE_RAD` (0.5 deg) up to 1 rad/s and a constant
rate amplitude of 0.5 deg/s above (:data:`ROTATION_RATE_CAP`), specific force
:data:`FORCE_AMPLITUDE` (0.02 m/s^2). Every point records what would make it nonlinear (the
limit chain's pose and rate limiters, the rig's speed limit, the stroke use, and the harmonic
distortion of the output, which shows a soft limit acting); see :func:`run_point`.

Gain and phase come from a single-bin Fourier fit (least squares on ``cos``, ``sin`` and a
constant at the test frequency) of the output and of the input over an integer number of
periods after the transient: at least :data:`SKIP_PERIODS` periods are skipped, more where
the chain's slowest poles need it (:func:`settle_time`), and ``max(1, ceil(2 s / T))`` periods
are used. Each point reports both counts.

References
----------
R. Hosman, S. Advani, "Design and evaluation of the objective motion cueing test and
criterion", *The Aeronautical Journal* 120 (1227) (2016) 873-891.
ICAO Doc 9625, *Manual of Criteria for the Qualification of Flight Simulation Training
Devices*, 4th edition (2015), Vol. I.
C. Seehof, U. Durak, H. Duda, "Objective Motion Cueing Test - Experiences of a New User",
AIAA Modeling and Simulation Technologies Conference (2014).
O. Stroosma, M. M. van Paassen, M. Mulder, R. Hosman, S. K. Advani, "Applying the Objective
Motion Cueing Test to a Classical Washout Algorithm", AIAA 2013-4834.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.config import load_toml_text
from seacue.cueing.choice import WashoutChoice, make_washout
from seacue.cueing.classical import ClassicalWashout, gravity_specific_force
from seacue.cueing.params import ClassicalParams
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.errors import ConfigError
from seacue.frames import G
from seacue.motion import PlatformPose
from seacue.platform.chain import ChainRun, LimitChain
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics, inverse_kinematics
from seacue.rigsim.actuators import ActuatorSim, MockRigParams
from seacue.service.config import ServiceConfig, parse_config
from seacue.tools.omctwashout import WashoutFactory, washout_poles, washout_series

__all__ = [
    "FORCE_AMPLITUDE",
    "ROTATION_AMPLITUDE_RAD",
    "ROTATION_RATE_CAP",
    "RUNS",
    "SHIP_BAND_OMEGA",
    "SKIP_PERIODS",
    "STANDARD_OMEGA",
    "TESTS",
    "TEST_UNITS",
    "OmctSetup",
    "effective_delay_s",
    "fourier_fit",
    "input_amplitude",
    "load_omct_setup",
    "omct_setup",
    "run_omct",
    "run_point",
    "settle_time",
]

log = logging.getLogger(__name__)

#: The OMCT's twelve test frequencies, ``10^(-1 + 0.2 k)``, k = 0..11 [rad/s].
STANDARD_OMEGA: tuple[float, ...] = tuple(10.0 ** (-1.0 + 0.2 * k) for k in range(12))
#: The wave band of ships: 8 log-spaced points from 0.3 to 1.6 rad/s (ends included).
SHIP_BAND_OMEGA: tuple[float, ...] = tuple(float(w) for w in np.geomspace(0.3, 1.6, 8))
#: The wave band, for the figures [rad/s].
WAVE_BAND = (0.3, 1.6)

#: Rotational input: attitude amplitude up to 1 rad/s [rad] (0.5 deg; seacue's choice, see the
#: module notes).
ROTATION_AMPLITUDE_RAD = math.radians(0.5)
#: Rotational input: rate amplitude above 1 rad/s [rad/s] (0.5 deg/s).
ROTATION_RATE_CAP = math.radians(0.5)
#: Translational input: specific-force amplitude [m/s^2] (seacue's choice).
FORCE_AMPLITUDE = 0.02

#: Periods skipped at least before the fit window.
SKIP_PERIODS = 3
#: The largest share of the output a transient may leave in the fit (see settle_time) [-].
TRANSIENT_TOLERANCE = 2e-4
#: The fit window covers at least this long [s].
MIN_WINDOW_S = 2.0
#: The rig simulation starts this long before the fit window (the servo lag forgets its start
#: in a few time constants) [s].
RIG_WARMUP_S = 0.5
#: Harmonic distortion above this share marks a point as nonlinear [-].
DISTORTION_LIMIT = 0.01

#: Input runs: name -> (kind, axis). A rotational run drives body rate ``axis`` (0 roll,
#: 1 pitch, 2 yaw), a translational one specific force ``axis`` (0 x, 1 y, 2 z).
RUNS: dict[str, tuple[str, int]] = {
    "pitch": ("rotation", 1),
    "surge": ("force", 0),
    "heave": ("force", 2),
    "roll": ("rotation", 0),
    "sway": ("force", 1),
    "yaw": ("rotation", 2),
}

#: The ten tests: name -> (run, output kind, output axis); output kind "rate" is the
#: simulator's angular velocity, "force" its specific force, at the head.
TESTS: dict[str, tuple[str, str, int]] = {
    "pitch->pitch": ("pitch", "rate", 1),
    "pitch->surge": ("pitch", "force", 0),
    "surge->surge": ("surge", "force", 0),
    "surge->pitch": ("surge", "rate", 1),
    "heave->heave": ("heave", "force", 2),
    "roll->roll": ("roll", "rate", 0),
    "roll->sway": ("roll", "force", 1),
    "sway->sway": ("sway", "force", 1),
    "sway->roll": ("sway", "rate", 0),
    "yaw->yaw": ("yaw", "rate", 2),
}

_UNIT = {
    ("rotation", "rate"): "-",
    ("rotation", "force"): "(m/s^2)/(rad/s)",
    ("force", "force"): "-",
    ("force", "rate"): "(rad/s)/(m/s^2)",
}
#: The unit of each test's gain.
TEST_UNITS: dict[str, str] = {
    name: _UNIT[(RUNS[run][0], kind)] for name, (run, kind, _axis) in TESTS.items()
}


@dataclass(frozen=True)
class OmctSetup:
    """Everything the test's chain is built from.

    Parameters
    ----------
    params : ClassicalParams
        The washout.
    preset : str
        Its name for reports (the config's ``washout.preset``, with ``+overrides`` when the
        config overrides parameters).
    rate_hz : float
        Tick rate [Hz].
    geometry : StewartGeometry
        The rig.
    margin_m : float
        Stroke margin of the limit chain [m].
    pose_limiter, rate_limiter : bool
        The limit chain's steps.
    rig : MockRigParams
        The mock rig's actuator dynamics.
    delay_s : float
        Pure transport delay between the limit chain and the rig [s].
    head : (float, float, float)
        Where the felt motion is taken, platform FRD [m].
    compiled : bool
        Step the compiled washout and limit chain where a C compiler is available.
    washout : callable or None
        A factory ``dt -> washout`` (the common washout contract) run instead of the classical
        washout of ``params`` (:mod:`seacue.tools.omctwashout`); ``None``: ``params``.
    """

    params: ClassicalParams
    preset: str
    rate_hz: float
    geometry: StewartGeometry
    margin_m: float = 0.005
    pose_limiter: bool = True
    rate_limiter: bool = True
    rig: MockRigParams = dataclasses.field(default_factory=MockRigParams)
    delay_s: float = 0.01
    head: tuple[float, float, float] = (0.0, 0.0, 0.0)
    compiled: bool = True
    washout: WashoutFactory | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate_hz) and 1.0 <= self.rate_hz <= 2000.0):
            raise ConfigError(f"rate: expected 1-2000 Hz, got {self.rate_hz}")
        if not (math.isfinite(self.delay_s) and 0.0 <= self.delay_s <= 1.0):
            raise ConfigError(f"delay: expected 0-1000 ms, got {self.delay_s * 1e3:g} ms")
        if len(self.head) != 3 or not all(math.isfinite(v) for v in self.head):
            raise ConfigError(f"head: expected three finite values [m], got {self.head}")

    @property
    def dt(self) -> float:
        """Tick period [s]."""
        return 1.0 / self.rate_hz


def _choice_factory(choice: WashoutChoice, geometry: StewartGeometry) -> WashoutFactory:
    """``dt -> washout`` of a non-classical choice (the model-predictive one on ``geometry``)."""

    def build(dt: float) -> Any:
        return make_washout(choice, dt, geometry)

    return build


def omct_setup(
    cfg: ServiceConfig,
    preset: str = "ship",
    rate_hz: float | None = None,
    delay_ms: float | None = None,
    head: Sequence[float] = (0.0, 0.0, 0.0),
    compiled: bool = True,
) -> OmctSetup:
    """The test's chain from a service config: its washout, rig, limits and ``[mock_rig]``.

    The washout is the one ``[washout] algorithm`` selects: the classical set
    (``cfg.washout``) stepped as the service steps it, or, for ``"optimal"`` and ``"mpc"``,
    a factory of that washout (``OmctSetup.washout``; the model-predictive one on the
    config's rig, with the classical set as its fallback). ``rate_hz`` defaults to
    ``cfg.rate_hz``, ``delay_ms`` to one tick [ms].
    """
    rate = cfg.rate_hz if rate_hz is None else float(rate_hz)
    if not (math.isfinite(rate) and rate > 0.0):
        raise ConfigError(f"rate: expected 1-2000 Hz, got {rate}")
    delay = 1.0 / rate if delay_ms is None else float(delay_ms) * 1e-3
    choice = cfg.washout_choice
    factory = None
    if choice.algorithm != "classical":
        factory = _choice_factory(choice, cfg.geometry)
    return OmctSetup(
        params=cfg.washout,
        preset=preset,
        rate_hz=rate,
        geometry=cfg.geometry,
        margin_m=cfg.limits.stroke_margin_m,
        pose_limiter=cfg.limits.pose_limiter,
        rate_limiter=cfg.limits.rate_limiter,
        rig=MockRigParams(**cfg.mock_rig),
        delay_s=delay,
        head=(float(head[0]), float(head[1]), float(head[2])),
        compiled=compiled,
        washout=factory,
    )


def load_omct_setup(
    path: str | Path | None = None, preset: str | None = None, **kw: Any
) -> OmctSetup:
    """:func:`omct_setup` for the service config file ``path`` (read as ``seacue run`` reads
    it; None: the defaults). ``preset`` replaces the config's washout by a named classical
    preset (the algorithm becomes ``"classical"``). ``kw`` go to :func:`omct_setup`.

    The setup's name (``OmctSetup.preset``) is the classical preset (with ``+overrides`` when
    the config overrides parameters), or for another algorithm the choice's name
    (``"optimal"``, ``"mpc (fallback ship)"``, with ``+overrides`` likewise)."""
    if path is None:
        cfg = ServiceConfig()
        name = "ship"
    else:
        doc, text = load_toml_text(path)
        cfg = parse_config(doc, str(Path(path)), text)
        table = doc.get("washout", {})
        algorithm = cfg.washout_algorithm
        if algorithm == "classical":
            name = str(table.get("preset", "ship"))
        else:
            name = cfg.washout_choice.name
        if table.get(algorithm) or (algorithm == "mpc" and table.get("classical")):
            name += "+overrides"
    if preset is not None:
        if preset not in CLASSICAL_PRESETS:
            raise ConfigError(
                f"--preset: unknown preset {preset!r}; valid: {', '.join(CLASSICAL_PRESETS)}"
            )
        cfg = dataclasses.replace(
            cfg, washout=CLASSICAL_PRESETS[preset], washout_algorithm="classical"
        )
        name = preset
    return omct_setup(cfg, preset=name, **kw)


# -- the input ------------------------------------------------------------------------------


def input_amplitude(run: str, omega: float) -> float:
    """The input amplitude of ``run`` at ``omega`` [rad/s]: for a rotation its body-rate
    amplitude [rad/s], for a translation its specific-force amplitude [m/s^2]."""
    kind, _axis = RUNS[run]
    if kind == "rotation":
        return min(ROTATION_AMPLITUDE_RAD * omega, ROTATION_RATE_CAP)
    return FORCE_AMPLITUDE


def _vehicle(run: str, omega: float, t: FloatArray) -> tuple[FloatArray, ...]:
    """Specific force, body rates, attitude (each (n, 3)) and the input signal (n,)."""
    kind, axis = RUNS[run]
    amp = input_amplitude(run, omega)
    n = t.size
    w = np.zeros((n, 3))
    e = np.zeros((n, 3))
    if kind == "rotation":
        # A single-axis rotation from level: the body rate is the Euler rate of that axis.
        e[:, axis] = (amp / omega) * np.sin(omega * t)
        w[:, axis] = amp * np.cos(omega * t)
        f = gravity_specific_force(e[:, 0], e[:, 1])
        u = w[:, axis]
    else:
        f = np.zeros((n, 3))
        f[:, 2] = -G
        u = amp * np.sin(omega * t)
        f[:, axis] += u
    return f, w, e, u


# -- the fit --------------------------------------------------------------------------------


def fourier_fit(t: FloatArray, y: FloatArray, omega: float) -> tuple[complex, float]:
    """Single-bin Fourier fit: least squares of ``y`` on ``cos(omega t)``, ``sin(omega t)``
    and a constant over the samples given (an integer number of periods).

    Returns
    -------
    (complex, float)
        The phasor ``c`` with ``y ~ Re(c exp(j omega t))`` (amplitude ``|c|``, phase
        ``arg c``), and the residual rms over ``|c|`` (the harmonic distortion and noise; 0 for
        a pure sinusoid).
    """
    c, s = np.cos(omega * t), np.sin(omega * t)
    a = np.column_stack([c, s, np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    phasor = complex(coef[0], -coef[1])
    resid = y - a @ coef
    amp = abs(phasor)
    rms = float(np.sqrt(np.mean(resid**2)))
    return phasor, (rms / amp if amp > 0.0 else math.inf)


def _poles(params: ClassicalParams, dt: float) -> list[complex]:
    wo = ClassicalWashout(params, dt)
    return [p for fs in wo.channel_filters().values() for f in fs for p in f.poles]


def settle_time(poles: Sequence[complex], omega: float, tol: float = TRANSIENT_TOLERANCE) -> float:
    """How long a transient of the chain needs to leave less than ``tol`` of the output in a
    fit at ``omega`` [s].

    A pole ``-sigma`` starts a transient of at most about ``min(1, sigma/omega)`` of the output
    (the state a high-pass of break ``sigma`` must build up is its low-frequency part), and a
    slowly decaying term leaks into a fit over whole periods by about ``min(1, 2 sigma/omega)``
    of its size at the start of the window. So the window starts after
    ``ln(min(1, r) min(1, 2 r) / tol) / sigma`` with ``r = sigma / omega``, for the slowest
    pole that needs most; double poles (damping 1) are covered by the margin in ``tol``.
    """
    need = 0.0
    for p in poles:
        sigma = -float(np.real(p))
        if sigma <= 0.0:
            continue
        r = sigma / omega
        size = min(1.0, r) * min(1.0, 2.0 * r)
        if size > tol:
            need = max(need, math.log(size / tol) / sigma)
    return need


# -- the chain ------------------------------------------------------------------------------


class _ServoRig(ActuatorSim):
    """The mock rig's actuators while engaged: the servo loop only (no state machine)."""

    def start(self, lengths: FloatArray, velocity: FloatArray) -> None:
        """Engaged at ``lengths`` [m] moving at ``velocity`` [m/s], tracking ``lengths``."""
        self.lengths = np.array(lengths, dtype=np.float64)
        self.velocity = np.array(velocity, dtype=np.float64)
        self.target = self.lengths.copy()

    def track(self, target: FloatArray, h: float) -> bool:
        """One servo sub-step of ``h`` [s] toward ``target`` [m]; True if the speed limit cut
        the servo's demand."""
        self.target = target
        return self._servo(h)


def _substeps(setup: OmctSetup) -> tuple[int, float]:
    """The rig's sub-steps per tick and their length [s] (at most ``substep_s``)."""
    n_sub = max(1, math.ceil(setup.dt / setup.rig.substep_s - 1e-9))
    return n_sub, setup.dt / n_sub


def effective_delay_s(setup: OmctSetup) -> float:
    """The transport delay as the rig sees it: ``delay_s`` rounded to the rig's sub-step [s]."""
    _n, h = _substeps(setup)
    return round(setup.delay_s / h) * h


def _washout_poses(setup: OmctSetup, f: FloatArray, w: FloatArray, e: FloatArray) -> FloatArray:
    """The washout's poses, stepped as the service steps it."""
    wo = ClassicalWashout(setup.params, setup.dt)
    if setup.compiled:
        from seacue.cueing.compiled import compiled_washout

        cw = compiled_washout(wo)
        if cw is not None:
            out = np.empty((f.shape[0], 6))
            step = cw.step
            for i in range(f.shape[0]):
                out[i] = step(f[i], w[i], e[i])
            return out
    return wo.run(f, w, e)


def _limit_chain(setup: OmctSetup, poses: FloatArray, kc: int) -> ChainRun:
    """The limit chain over ``poses[kc:]``. Its rate limiter passes a motion far from its
    limits through unchanged, so it starts on the motion (the lengths and the speed of the two
    poses before ``kc``) rather than at rest; a limit met from ``kc`` on is still seen."""
    g, dt = setup.geometry, setup.dt
    lo, hi = g.stroke
    chain = LimitChain(
        g,
        dt,
        (lo + setup.margin_m, hi - setup.margin_m),
        pose_limiter=setup.pose_limiter,
        rate_limiter=setup.rate_limiter,
        compiled=setup.compiled,
    )
    if kc >= 2:
        l1 = inverse_kinematics(g, poses[kc - 1])
        chain.rate_limiter.reset(l1)
        chain.rate_limiter.velocity = (l1 - inverse_kinematics(g, poses[kc - 2])) / dt
    return chain.run(poses[kc:])


def _rig(
    setup: OmctSetup, cmd: FloatArray, k0: int, d_ticks: int, rest: int
) -> tuple[FloatArray, np.ndarray]:
    """The mock rig from tick ``k0`` on: its lengths at each tick (n - k0, 6) [m] and whether
    its speed limit cut the servo during the tick. The command of tick ``k`` reaches it
    ``d_ticks`` ticks and ``rest`` sub-steps later and is held until the next; it starts on
    the commands (lengths and speed) it would be following."""
    n_sub, h = _substeps(setup)
    n = cmd.shape[0]
    rig = _ServoRig(setup.geometry, setup.rig)
    c_prev = cmd[k0 - d_ticks - 1]
    rig.start(c_prev, (c_prev - cmd[k0 - d_ticks - 2]) / setup.dt)
    out = np.empty((n - k0, 6))
    speed_limited = np.zeros(n - k0, dtype=bool)
    for i, k in enumerate(range(k0, n)):
        out[i] = rig.lengths
        late, now = cmd[k - d_ticks - 1], cmd[k - d_ticks]
        hit = False
        for j in range(n_sub):
            hit |= rig.track(late if j < rest else now, h)
        speed_limited[i] = hit
    return out, speed_limited


def run_point(setup: OmctSetup, run: str, omega: float) -> dict[str, Any]:
    """One input run at one frequency through the whole chain (see the module notes).

    Returns
    -------
    dict
        ``omega_rad_s``, ``input_amplitude`` (rate [rad/s] or specific force [m/s^2]),
        ``skip_periods`` and ``use_periods`` of the fit, ``outputs`` (test name ->
        ``{"gain", "phase_deg", "distortion"}``), and the checks over the fit window:
        ``stroke_use`` (largest, 1 = a stroke end of the band), ``pose_limited``,
        ``rate_limited`` (the limit chain's limiters acted), ``rig_speed_limited`` (the rig's
        speed limit cut the servo), ``linear`` (none of these, and every output's distortion
        below :data:`DISTORTION_LIMIT`).
    """
    if run not in RUNS:
        raise ConfigError(f"unknown OMCT run {run!r}; valid: {', '.join(RUNS)}")
    if not (math.isfinite(omega) and omega > 0.0):
        raise ConfigError(f"omega must be > 0 rad/s, got {omega}")
    dt = setup.dt
    period = 2.0 * math.pi / omega
    # The rig: sub-steps of at most substep_s per tick; the delay in whole ticks plus sub-steps.
    n_sub, h = _substeps(setup)
    d_ticks, rest = divmod(round(setup.delay_s / h), n_sub)
    # The rig starts RIG_WARMUP_S before the window and reads commands d_ticks + 2 ticks old.
    first = (d_ticks + 3) * dt + RIG_WARMUP_S
    wo = None if setup.washout is None else setup.washout(dt)
    poles = _poles(setup.params, dt) if wo is None else washout_poles(wo)
    skip = max(
        SKIP_PERIODS,
        math.ceil(settle_time(poles, omega) / period),
        math.ceil(first / period),
    )
    use = max(1, math.ceil(MIN_WINDOW_S / period))
    t_start = skip * period
    n = math.ceil((skip + use) * period / dt) + 3
    t: FloatArray = np.arange(n, dtype=np.float64) * float(dt)
    f, w, e, u = _vehicle(run, omega, t)
    poses = _washout_poses(setup, f, w, e) if wo is None else washout_series(wo, f, w, e)

    k0 = max(math.floor((t_start - RIG_WARMUP_S) / dt), d_ticks + 3)
    kc = max(0, k0 - d_ticks - 2 - round(RIG_WARMUP_S / dt))
    limited = _limit_chain(setup, poses, kc)
    cmd = np.full((n, 6), np.nan)  # before kc never read: the rig starts after it
    cmd[kc:] = limited.lengths
    lengths, speed_limited = _rig(setup, cmd, k0, d_ticks, rest)
    sim_pose = np.empty_like(lengths)
    q = poses[k0]
    for i in range(lengths.shape[0]):
        q = forward_kinematics(setup.geometry, lengths[i], guess=q)
        sim_pose[i] = q
    felt = PlatformPose(t[k0:], sim_pose).felt_motion(setup.head)

    # The fit window: whole periods from t_start (the felt motion's one-sided ends excluded).
    win = (t[k0:] >= t_start - 1e-9) & (t[k0:] < t_start + use * period - 1e-9)
    win[[0, -1]] = False
    tw = t[k0:][win]
    u_c, _ = fourier_fit(tw, u[k0:][win], omega)
    outputs: dict[str, Any] = {}
    distortion = []
    for name, (r_name, kind, axis) in TESTS.items():
        if r_name != run:
            continue
        y = (felt.omega_body if kind == "rate" else felt.f_body)[win, axis]
        y_c, dist = fourier_fit(tw, y, omega)
        ratio = y_c / u_c
        phase = math.degrees(math.atan2(ratio.imag, ratio.real))
        outputs[name] = {"gain": abs(ratio), "phase_deg": phase, "distortion": dist}
        # A cross response may vanish (a channel that is off): its distortion means nothing.
        if name.split("->")[0] == name.split("->")[1]:
            distortion.append(dist)
    kw = slice(k0 - kc, n - kc)
    stroke = float(np.max(limited.stroke_use[kw][win]))
    pose_lim = bool(np.any(limited.pose_limited[kw][win]))
    rate_lim = bool(np.any(limited.rate_limited[kw][win]))
    held = bool(any(limited.held[k0 - kc + i] for i in np.flatnonzero(win)))
    rig_lim = bool(np.any(speed_limited[win]))
    linear = not (pose_lim or rate_lim or held or rig_lim or stroke >= 1.0) and all(
        d < DISTORTION_LIMIT for d in distortion
    )
    return {
        "omega_rad_s": omega,
        "input_amplitude": input_amplitude(run, omega),
        "skip_periods": skip,
        "use_periods": use,
        "outputs": outputs,
        "stroke_use": stroke,
        "pose_limited": pose_lim,
        "rate_limited": rate_lim,
        "held": held,
        "rig_speed_limited": rig_lim,
        "linear": linear,
    }


def _band(setup: OmctSetup, omegas: Sequence[float], runs: Sequence[str]) -> dict[str, Any]:
    tests: dict[str, list[dict[str, float]]] = {
        name: [] for name, (r, _k, _a) in TESTS.items() if r in runs
    }
    checks: dict[str, list[dict[str, Any]]] = {r: [] for r in runs}
    for r in runs:
        for om in omegas:
            pt = run_point(setup, r, float(om))
            for name, res in pt["outputs"].items():
                tests[name].append(
                    {
                        "omega_rad_s": pt["omega_rad_s"],
                        "gain": res["gain"],
                        "phase_deg": res["phase_deg"],
                    }
                )
            checks[r].append(
                {k: v for k, v in pt.items() if k != "outputs"}
                | {"distortion": {k: v["distortion"] for k, v in pt["outputs"].items()}}
            )
            log.info("omct %s at %.3f rad/s: %s", r, om, pt["outputs"])
    return {"tests": tests, "checks": checks}


def run_omct(
    setup: OmctSetup,
    omegas: Sequence[float] = STANDARD_OMEGA,
    ship_band: Sequence[float] = SHIP_BAND_OMEGA,
    runs: Sequence[str] | None = None,
) -> dict[str, Any]:
    """The ten tests at ``omegas`` and on ``ship_band`` [rad/s] (``runs``: a subset of
    :data:`RUNS`, default all).

    Returns
    -------
    dict
        ``preset``, ``rate_hz``, ``delay_ms`` (as the rig sees it, rounded to its sub-step),
        ``head_m``, ``tests`` and ``ship_band`` (test
        name -> list of ``{"omega_rad_s", "gain", "phase_deg"}``), ``units`` (test -> unit of
        its gain), ``input`` (the amplitudes and their source), ``fit`` (how the window is
        chosen), ``checks`` and ``ship_band_checks`` (per run and frequency, see
        :func:`run_point`) and ``nonlinear`` (the points where a limit acted, listed as
        ``"run@omega"``).
    """
    chosen = tuple(RUNS) if runs is None else tuple(runs)
    bad = [r for r in chosen if r not in RUNS]
    if bad:
        raise ConfigError(f"unknown OMCT run(s) {', '.join(bad)}; valid: {', '.join(RUNS)}")
    std = _band(setup, omegas, chosen)
    ship = _band(setup, ship_band, chosen)
    nonlinear = [
        f"{r}@{c['omega_rad_s']:.3f}"
        for part in (std, ship)
        for r, cs in part["checks"].items()
        for c in cs
        if not c["linear"]
    ]
    return {
        "preset": setup.preset,
        "rate_hz": setup.rate_hz,
        "delay_ms": effective_delay_s(setup) * 1e3,
        "head_m": list(setup.head),
        "tests": std["tests"],
        "ship_band": ship["tests"],
        "units": {k: v for k, v in TEST_UNITS.items() if k in std["tests"]},
        "input": {
            "rotation_amplitude_deg": math.degrees(ROTATION_AMPLITUDE_RAD),
            "rotation_rate_cap_deg_s": math.degrees(ROTATION_RATE_CAP),
            "force_amplitude_m_s2": FORCE_AMPLITUDE,
            "source": "seacue's choice (the standard's amplitude table could not be confirmed)",
        },
        "fit": {
            "min_skip_periods": SKIP_PERIODS,
            "transient_tolerance": TRANSIENT_TOLERANCE,
            "min_window_s": MIN_WINDOW_S,
        },
        "checks": std["checks"],
        "ship_band_checks": ship["checks"],
        "nonlinear": nonlinear,
    }
