"""The service's TOML configuration: the settings, their parsing and the commented example.

Every setting carries its unit and range on its dataclass field (:func:`seacue.config.spec`),
checked when the object is built, in code or from a file; the file reader takes the same
metadata, so each default and range is written once. Everything is checked before anything
moves: unknown tables and keys are errors that list the valid ones, and values outside their
range name the file, key, value and the allowed range. :data:`EXAMPLE_CONFIG` is the complete
commented file that ``seacue config example`` prints; it runs as it is against
``seacue mock-rig`` on its default port.
"""

from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TypeVar

from seacue.config import (
    check_fields,
    check_keys,
    check_types,
    kwargs_from_table,
    load_toml_text,
    read_table,
    spec,
)
from seacue.config import from_table as _from_table
from seacue.cueing.choice import WashoutChoice, washout_choice_from_table
from seacue.cueing.mpc import MPCParams
from seacue.cueing.optimal import OptimalParams
from seacue.cueing.params import ClassicalParams
from seacue.cueing.presets import ALGORITHMS, CLASSICAL_PRESETS
from seacue.errors import ConfigError, SeacueError
from seacue.link.moog import MoogConfig
from seacue.link.registry import PROTOCOLS
from seacue.link.template import TemplateConfig
from seacue.link.transport import parse_url
from seacue.platform.geometry import StewartGeometry
from seacue.service.example import EXAMPLE_CONFIG
from seacue.service.plausible import PlausibleSettings

__all__ = [
    "EXAMPLE_CONFIG",
    "PROTOCOLS",
    "RIG_TABLES",
    "TABLES",
    "EngageSettings",
    "LimitSettings",
    "LinkSettings",
    "PlausibleSettings",
    "ServiceConfig",
    "SourceSettings",
    "TelemetrySettings",
    "WashoutChoice",
    "load_config",
    "parse_config",
    "parse_rig_tables",
]

log = logging.getLogger(__name__)
T = TypeVar("T")

#: The tables a rig file may hold (also read from a service config).
RIG_TABLES = ("rig", "mock_rig", "moog", "template")
#: The tables of a service config.
TABLES = ("service", "source", "washout", *RIG_TABLES, "link", "engage", "limits", "telemetry")
SOURCE_KINDS = ("ship", "udp", "replay")
RESAMPLE_MODES = ("interpolate", "extrapolate", "hold")
SPECIFIC_FORCE = ("measured", "gravity", "gravity+centripetal")


def _udp(unit: str = "", lo: float = -math.inf, hi: float = math.inf, **kw: Any) -> Any:
    return spec(unit, lo, hi, table="udp", **kw)


def _replay(unit: str = "", lo: float = -math.inf, hi: float = math.inf, **kw: Any) -> Any:
    return spec(unit, lo, hi, table="replay", **kw)


@dataclass(frozen=True)
class SourceSettings:
    """Where the vehicle motion comes from (``[source]`` with ``[source.udp]``,
    ``[source.replay]``, ``[source.ship]`` and ``[source.plausible]``).

    Parameters
    ----------
    kind : str
        ``"ship"`` (the built-in simulator), ``"udp"`` (vehicle-motion input v1 or JSON lines)
        or ``"replay"`` (a recorded VehicleMotion CSV or IMU log).
    scenario : Scenario or None
        For ``ship`` (None: the built-in ``seaway`` scenario).
    listen : (str, int)
        For ``udp``: address to listen on (``listen = "host:port"`` in the file).
    file, format, loop, speed : for ``replay``
        Path (required for ``replay``), log format (``"auto"``, ``"seacue"`` or an IMU format
        of :func:`seacue.imu.readers.read_imu_log`), replay again at the end, time scale [-].
    mounting, specific_force, acc_sign : for ``replay`` of an IMU log
        How the sensor sits in the vehicle (required for IMU logs, e.g. ``"FLU"``; see
        :func:`seacue.imu.motion.to_vehicle_motion`), how to get specific force
        (``"measured"``, or ``"gravity"`` / ``"gravity+centripetal"`` for logs without
        accelerations), and the accelerometer sign convention (1 or -1).
    stale_s : float
        A source silent this long [s] is stale: the cue fades to neutral.
    fade_s : float
        Duration of the fade to neutral and back [s].
    plausible : PlausibleSettings
        Ranges every input sample must lie in (``[source.plausible]``).
    allow : tuple of str
        For ``udp``: the senders accepted, ``"host"`` or ``"host:port"``; empty: the first
        sender heard is latched (and logged) and the others are rejected.
    key_file : str or None
        For ``udp``: a shared key; then only motion input v2 (``SQM2``, HMAC) is accepted.
    seq_forget_s : float
        For ``udp``: after this long without an accepted sample [s], the receiver forgets
        its last ``seq`` and time stamp (and a latched sender), so a restarted simulator is
        heard again.
    read_budget_us, read_max : float, int
        For ``udp``: the most time [us] and datagrams one tick spends reading input; the
        rest is dropped and counted.
    resample : str
        For ``udp``: ``"interpolate"`` (by the senders' time stamps, ``resample_delay_s``
        behind), ``"extrapolate"`` (up to ``extrapolate_max_s`` ahead of the newest sample)
        or ``"hold"`` (the newest sample as it is).
    resample_delay_s : float
        Interpolation delay [s]; 0 = one measured input period.
    extrapolate_max_s : float
        Longest extrapolation horizon [s].
    """

    kind: str = field(default="ship", metadata=spec(choices=SOURCE_KINDS))
    scenario: Any = None
    listen: tuple[str, int] = field(default=("127.0.0.1", 7702), metadata=_udp("", 0, 65535))
    file: str | None = field(default=None, metadata=_replay())
    format: str = field(default="auto", metadata=_replay())
    loop: bool = field(default=False, metadata=_replay())
    speed: float = field(default=1.0, metadata=_replay("-", 0.01, 100.0))
    mounting: str | None = field(default=None, metadata=_replay())
    specific_force: str = field(default="measured", metadata=_replay(choices=SPECIFIC_FORCE))
    acc_sign: float = field(default=1.0, metadata=_replay("-", choices=(1.0, -1.0)))
    stale_s: float = field(default=0.25, metadata=spec("s", 0.01, 60.0))
    fade_s: float = field(default=1.0, metadata=spec("s", 0.0, 60.0))
    plausible: PlausibleSettings = field(default_factory=PlausibleSettings)
    allow: tuple[str, ...] = field(default=(), metadata=_udp())
    key_file: str | None = field(default=None, metadata=_udp())
    seq_forget_s: float = field(default=2.0, metadata=_udp("s", 0.05, 3600.0))
    read_budget_us: float = field(default=500.0, metadata=_udp("us", 10.0, 100_000.0))
    read_max: int = field(default=64, metadata=_udp("", 1, 10_000))
    resample: str = field(default="interpolate", metadata=_udp(choices=RESAMPLE_MODES))
    resample_delay_s: float = field(default=0.0, metadata=_udp("s", 0.0, 1.0))
    extrapolate_max_s: float = field(default=0.1, metadata=_udp("s", 0.0, 1.0))

    def __post_init__(self) -> None:
        check_fields(self, "source")
        if not all(self.allow):
            raise ConfigError(
                f'source.udp.allow: expected a list of "host" or "host:port" strings, '
                f"got {list(self.allow)}"
            )
        if self.kind == "replay" and not self.file:
            raise ConfigError('source.replay.file: required when source.kind = "replay"')


@dataclass(frozen=True)
class LinkSettings:
    """How to reach the rig: ``protocol`` (native, moog, template), ``url``
    (``udp://host:port`` or ``serial:///dev/ttyX?baud=N``), the feedback watchdog
    ``feedback_timeout_s`` [s] (rigs with feedback), ``key_file`` (a shared key: native
    protocol v2 with HMAC instead of v1), and the following-error bound: measured lengths
    further than ``following_error_m`` [m] from the commanded ones (through the rig's
    expected lag) for ``following_error_s`` [s] latch a fault."""

    protocol: str = field(default="native", metadata=spec(choices=PROTOCOLS))
    url: str = field(default="udp://127.0.0.1:7701", metadata=spec())
    feedback_timeout_s: float = field(default=0.5, metadata=spec("s", 0.02, 30.0))
    key_file: str | None = field(default=None, metadata=spec())
    following_error_m: float = field(default=0.02, metadata=spec("m", 0.001, 1.0))
    following_error_s: float = field(default=0.5, metadata=spec("s", 0.02, 30.0))

    def __post_init__(self) -> None:
        check_fields(self, "link")
        _parse_url(self.url, "link.url")


@dataclass(frozen=True)
class EngageSettings:
    """Engage and park: ``soft_start_s`` (blend-in of the washout after the rig engaged) [s],
    ``park_fade_s`` (ramp back to neutral before PARK) [s], ``engage_timeout_s`` and
    ``park_timeout_s`` [s], ``auto_engage`` (engage at start)."""

    soft_start_s: float = field(default=5.0, metadata=spec("s", 0.0, 120.0))
    park_fade_s: float = field(default=2.0, metadata=spec("s", 0.0, 60.0))
    engage_timeout_s: float = field(default=30.0, metadata=spec("s", 0.5, 600.0))
    park_timeout_s: float = field(default=20.0, metadata=spec("s", 0.5, 600.0))
    auto_engage: bool = field(default=True, metadata=spec())

    def __post_init__(self) -> None:
        check_fields(self, "engage")


@dataclass(frozen=True)
class LimitSettings:
    """Limits applied before anything is sent: ``stroke_margin_m`` [m] kept from each stroke
    end, the workspace ``pose_limiter`` (scale an unreachable pose toward neutral) and the
    actuator ``rate_limiter`` (velocity and acceleration of the rig geometry)."""

    stroke_margin_m: float = field(default=0.005, metadata=spec("m", 0.0, 0.1))
    pose_limiter: bool = field(default=True, metadata=spec())
    rate_limiter: bool = field(default=True, metadata=spec())

    def __post_init__(self) -> None:
        check_fields(self, "limits")


@dataclass(frozen=True)
class TelemetrySettings:
    """Per-tick telemetry: ``file`` (None: off; ``""`` in a file), ``format`` (``"csv"`` or
    ``"parquet"``, which needs pyarrow), ``flush_s`` (rows are written to the file at least
    this often [s]). ``capacity_s`` is accepted in a config with a deprecation warning and has
    no effect (telemetry streams to the file)."""

    file: str | None = field(default=None, metadata=spec())
    format: str = field(default="csv", metadata=spec(choices=("csv", "parquet")))
    flush_s: float = field(default=1.0, metadata=spec("s", 0.05, 1.0))

    def __post_init__(self) -> None:
        check_fields(self, "telemetry")


@dataclass(frozen=True)
class ServiceConfig:
    """The whole configuration (see :data:`EXAMPLE_CONFIG` for every key); the scalar
    fields are the ``[service]`` table.

    The ``[washout]`` table is four fields: ``washout`` (the classical set, preset and
    ``[washout.classical]``; what most readers of the config want, and the model-predictive
    washout's fallback), ``washout_algorithm`` (``washout.algorithm``), ``washout_optimal``
    (``[washout.optimal]``) and ``washout_mpc`` (``[washout.mpc]``). :attr:`washout_choice`
    gathers them into one :class:`~seacue.cueing.choice.WashoutChoice` whose ``classical``
    is the ``washout`` object itself, so that ``dataclasses.replace(cfg, washout=...)`` changes
    the classical set for every algorithm and nothing can disagree;
    :meth:`with_washout` sets all four from a choice.

    Raises
    ------
    ConfigError
        On a value outside its range (naming ``service.KEY``), a ``mock_rig`` table that
        :class:`~seacue.rigsim.actuators.MockRigParams` refuses, or a stroke margin that leaves
        no stroke.
    """

    rate_hz: float = field(default=100.0, metadata=spec("Hz", 1.0, 2000.0))
    duration_s: float = field(default=0.0, metadata=spec("s", 0.0, 1e7))
    status_interval_s: float = field(default=1.0, metadata=spec("s", 0.0, 3600.0))
    send_thread: bool = field(default=True, metadata=spec())
    realtime_priority: int = field(default=0, metadata=spec("", 0, 99))
    cpu: int = field(default=-1, metadata=spec("", -1, 1023))
    source: SourceSettings = field(default_factory=SourceSettings)
    washout: ClassicalParams = field(default_factory=lambda: CLASSICAL_PRESETS["ship"])
    washout_algorithm: str = "classical"
    washout_optimal: OptimalParams = field(default_factory=OptimalParams)
    washout_mpc: MPCParams = field(default_factory=MPCParams)
    #: the classical preset the ``washout`` set started from (for names in reports)
    washout_preset: str = "ship"
    geometry: StewartGeometry = field(default_factory=StewartGeometry.default)
    moog: MoogConfig = field(default_factory=MoogConfig)
    template: TemplateConfig = field(default_factory=TemplateConfig)
    #: ``[mock_rig]``: keyword arguments of :class:`~seacue.rigsim.actuators.MockRigParams`
    #: for ``seacue mock-rig --config`` (``seacue run`` ignores them).
    mock_rig: dict[str, Any] = field(default_factory=dict)
    link: LinkSettings = field(default_factory=LinkSettings)
    engage: EngageSettings = field(default_factory=EngageSettings)
    limits: LimitSettings = field(default_factory=LimitSettings)
    telemetry: TelemetrySettings = field(default_factory=TelemetrySettings)
    origin: str = "<defaults>"
    text: str = ""

    def __post_init__(self) -> None:
        check_fields(self, "service")
        if self.washout_algorithm not in ALGORITHMS:
            raise ConfigError(
                f"washout.algorithm: {self.washout_algorithm!r} is not one of "
                f"{', '.join(ALGORITHMS)}"
            )
        if self.mock_rig:  # the mock rig's module only when a [mock_rig] table is given
            from seacue.rigsim.actuators import MockRigParams

            check_keys(self.mock_rig, MockRigParams.__dataclass_fields__, "mock_rig")
            MockRigParams(**self.mock_rig)  # checked, naming mock_rig.KEY
        lo, hi = self.geometry.stroke
        if self.limits.stroke_margin_m * 2 >= hi - lo:
            raise ConfigError(
                f"limits.stroke_margin_m {self.limits.stroke_margin_m} leaves no "
                f"stroke of ({lo}, {hi}) m"
            )

    @property
    def dt(self) -> float:
        """Tick period [s]."""
        return 1.0 / self.rate_hz

    @property
    def washout_choice(self) -> WashoutChoice:
        """The ``[washout]`` table as one :class:`~seacue.cueing.choice.WashoutChoice` (its
        ``classical`` is :attr:`washout`)."""
        return WashoutChoice(
            self.washout_algorithm,
            self.washout,
            self.washout_optimal,
            self.washout_mpc,
            self.washout_preset,
        )

    def with_washout(self, choice: WashoutChoice) -> ServiceConfig:
        """This config with the washout ``choice`` (all four washout fields)."""
        return replace(
            self,
            washout=choice.classical,
            washout_algorithm=choice.algorithm,
            washout_optimal=choice.optimal,
            washout_mpc=choice.mpc,
            washout_preset=choice.preset,
        )

    def with_overrides(
        self,
        source: str | None = None,
        rig: str | None = None,
        duration_s: float | None = None,
        telemetry: str | None = None,
    ) -> ServiceConfig:
        """The command-line overrides: ``--source udp://HOST:PORT``, ``--rig URL``,
        ``--duration S``, ``--telemetry FILE``."""
        cfg = self
        if source is not None:
            if not source.startswith("udp://"):
                raise ConfigError(
                    f"--source: expected udp://HOST:PORT (motion input arrives over UDP), "
                    f"got {source!r}"
                )
            info = _parse_url(source, "--source")
            if info["kind"] != "udp":
                raise ConfigError(f"--source: expected udp://HOST:PORT, got {source!r}")
            cfg = replace(cfg, source=replace(cfg.source, kind="udp", listen=info["remote"]))
        if rig is not None:
            _parse_url(rig, "--rig")
            cfg = replace(cfg, link=replace(cfg.link, url=rig))
        if duration_s is not None:
            if not (math.isfinite(duration_s) and duration_s >= 0.0):
                raise ConfigError(f"--duration: expected a time >= 0 s, got {duration_s}")
            cfg = replace(cfg, duration_s=float(duration_s))
        if telemetry is not None:
            cfg = replace(cfg, telemetry=replace(cfg.telemetry, file=telemetry))
        return cfg


def _parse_url(url: str, where: str) -> dict[str, Any]:
    try:
        return parse_url(url)
    except SeacueError as exc:
        raise ConfigError(f"{where}: {exc}") from None


@dataclass(frozen=True)
class _Deprecated:
    """Keys still accepted, with a warning, and without effect."""

    capacity_s: float = field(default=60.0, metadata=spec("s", 1.0, 86400.0))


def _build(cls: type[T], kw: dict[str, Any], origin: str) -> T:
    """``cls(**kw)``, an error of its own checks prefixed with the file."""
    try:
        return cls(**kw)
    except ConfigError as exc:
        raise ConfigError(f"{origin}: {exc}") from None


def _table(doc: dict[str, Any], name: str, where: str) -> dict[str, Any]:
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise ConfigError(f"{where}: [{name}] must be a table")
    return t


def _scenario(ship: Any, w: str) -> Any:
    """The ``[source.ship]`` table: a scenario preset and any field of it overridden."""
    from seacue.ship.simulation import Scenario, scenario_preset

    if not isinstance(ship, dict):
        raise ConfigError(f"{w}.ship must be a table")
    fields_ = dict(ship)
    preset = fields_.pop("preset", "seaway")
    try:
        base = scenario_preset(preset)
    except SeacueError as exc:
        raise ConfigError(f"{w}.ship.preset: {exc}") from None
    check_types(Scenario, fields_, f"{w}.ship")
    try:
        return Scenario.from_dict({**base.__dict__, **fields_}, f"{w}.ship")
    except ConfigError as exc:  # named once: from_dict was told where
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(w) else f"{w}.ship: {msg}") from None


def _source(doc: dict[str, Any], f: str) -> SourceSettings:
    t = _table(doc, "source", f)
    w = f"{f}: source"
    kw = read_table(SourceSettings, t, w, skip=("listen",), extra=("ship", "plausible"))
    kw["scenario"] = _scenario(t.get("ship", {}), w)
    udp = t.get("udp", {})
    if "listen" in udp:
        if not isinstance(udp["listen"], str):
            raise ConfigError(f"{w}.udp.listen: expected a string, got {udp['listen']!r}")
        kw["listen"] = _parse_url(f"udp://{udp['listen']}", f"{w}.udp.listen")["remote"]
    pl = t.get("plausible", {})
    if not isinstance(pl, dict):
        raise ConfigError(f"{w}.plausible must be a table")
    kw["plausible"] = _from_table(PlausibleSettings, pl, f"{w}.plausible")
    kw["key_file"] = _relative(kw.get("key_file"), f)
    if kw.get("kind") == "replay":
        kw["file"] = _relative(kw.get("file"), f)
    return _build(SourceSettings, kw, f)


def _relative(path: str | None, origin: str) -> str | None:
    """A path from a config file, relative to that file's folder (as written if absolute or
    if the config did not come from a file)."""
    if not path:
        return None
    p = Path(path)
    if p.is_absolute() or origin.startswith("<"):
        return path
    return str(Path(origin).parent / p)


def parse_rig_tables(doc: dict[str, Any], f: str) -> dict[str, Any]:
    """The rig tables of a parsed document (each optional): ``geometry`` from ``[rig]``,
    ``mock_rig`` (keyword arguments of :class:`~seacue.rigsim.actuators.MockRigParams`, checked),
    ``moog`` and ``template``; ``f`` names the file in errors."""
    kw: dict[str, Any] = {}
    if "rig" in doc:
        kw["geometry"] = StewartGeometry.from_dict(_table(doc, "rig", f), f"{f}: rig")
    if "mock_rig" in doc:
        from seacue.rigsim.actuators import MockRigParams

        kw["mock_rig"] = kwargs_from_table(MockRigParams, doc["mock_rig"], f, "mock_rig")
    if "moog" in doc:
        kw["moog"] = MoogConfig.from_dict(_table(doc, "moog", f), f"{f}: moog")
    if "template" in doc:
        kw["template"] = TemplateConfig.from_dict(_table(doc, "template", f), f"{f}: template")
    return kw


def parse_config(doc: dict[str, Any], origin: str = "<config>", text: str = "") -> ServiceConfig:
    """A :class:`ServiceConfig` from a parsed TOML document; ``origin`` names it in errors."""
    f = origin
    check_keys(doc, TABLES, f)
    kw = read_table(ServiceConfig, _table(doc, "service", f), f"{f}: service")
    kw["source"] = _source(doc, f)
    choice = washout_choice_from_table(_table(doc, "washout", f), f"{f}: washout")
    kw["washout"] = choice.classical
    kw["washout_algorithm"] = choice.algorithm
    kw["washout_optimal"] = choice.optimal
    kw["washout_mpc"] = choice.mpc
    kw["washout_preset"] = choice.preset
    kw.update(parse_rig_tables(doc, f))
    w = f"{f}: link"
    ln = read_table(LinkSettings, _table(doc, "link", f), w)
    ln["key_file"] = _relative(ln.get("key_file"), f)
    kw["link"] = _build(LinkSettings, ln, f)
    for name, cls in (("engage", EngageSettings), ("limits", LimitSettings)):
        kw[name] = _build(cls, read_table(cls, _table(doc, name, f), f"{f}: {name}"), f)
    te = _table(doc, "telemetry", f)
    w = f"{f}: telemetry"
    tk = read_table(TelemetrySettings, te, w, extra=("capacity_s",))
    tk["file"] = tk.get("file") or None
    if "capacity_s" in te:
        read_table(_Deprecated, {"capacity_s": te["capacity_s"]}, w)  # checked, then ignored
        warnings.warn(
            f"{w}.capacity_s is deprecated and has no effect: telemetry streams to the file",
            DeprecationWarning,
            stacklevel=2,
        )
        log.warning("%s.capacity_s is deprecated and has no effect (telemetry streams)", w)
    kw["telemetry"] = _build(TelemetrySettings, tk, f)
    return _build(ServiceConfig, {**kw, "origin": origin, "text": text}, f)


def load_config(path: str | Path) -> ServiceConfig:
    """Read and validate a service config file."""
    doc, text = load_toml_text(path)
    return parse_config(doc, str(Path(path)), text)
