"""The service's TOML configuration: parsing, validation and the commented example.

Everything is checked before anything moves: unknown tables and keys are errors that list the
valid ones, and values outside their range name the file, key, value and the allowed range.
:data:`EXAMPLE_CONFIG` is the complete commented file that ``seacue config example`` prints;
it runs as it is against ``seacue mock-rig`` on its default port.
"""

from __future__ import annotations

import logging
import math
import tomllib
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from seacue.config import check_keys, get_bool, get_float, get_str
from seacue.cueing.classical import ClassicalParams
from seacue.cueing.presets import classical_params_from_table
from seacue.errors import ConfigError, SeacueError
from seacue.link.moog import MoogConfig
from seacue.link.registry import PROTOCOLS
from seacue.link.template import TemplateConfig
from seacue.link.transport import parse_url
from seacue.platform.geometry import StewartGeometry

__all__ = [
    "EXAMPLE_CONFIG",
    "EngageSettings",
    "LimitSettings",
    "LinkSettings",
    "PlausibleSettings",
    "ServiceConfig",
    "SourceSettings",
    "TelemetrySettings",
    "load_config",
    "parse_config",
]

log = logging.getLogger(__name__)

TABLES = (
    "service",
    "source",
    "washout",
    "rig",
    "moog",
    "template",
    "mock_rig",
    "link",
    "engage",
    "limits",
    "telemetry",
)
SOURCE_KINDS = ("ship", "udp", "replay")


@dataclass(frozen=True)
class PlausibleSettings:
    """Physical ranges that vehicle-motion input must lie in; a sample outside any of them is
    rejected and counted (by reason) and never reaches the washout.

    The defaults are beyond what a ship's bridge can see (docs/input.md says why each):

    Parameters
    ----------
    f_max_mps2 : float
        Largest magnitude of each specific-force component [m/s^2] (default 30, about 3 g).
    omega_max_rad_s : float
        Largest magnitude of each angular-velocity component [rad/s] (default 2).
    roll_pitch_max_deg : float
        Largest roll and pitch magnitude [deg] (default 60).
    f_rate_max_mps3 : float
        Largest change of a specific-force component between two accepted samples, per
        second of their time stamps [m/s^3] (default 500).
    omega_rate_max_rad_s2 : float
        The same for the angular velocity [rad/s^2] (default 50).
    """

    f_max_mps2: float = 30.0
    omega_max_rad_s: float = 2.0
    roll_pitch_max_deg: float = 60.0
    f_rate_max_mps3: float = 500.0
    omega_rate_max_rad_s2: float = 50.0


@dataclass(frozen=True)
class SourceSettings:
    """Where the vehicle motion comes from.

    Parameters
    ----------
    kind : str
        ``"ship"`` (the built-in simulator), ``"udp"`` (vehicle-motion input v1 or JSON lines)
        or ``"replay"`` (a recorded VehicleMotion CSV or IMU log).
    scenario : Scenario or None
        For ``ship`` (None: the built-in ``seaway`` scenario).
    listen : (str, int)
        For ``udp``: address to listen on.
    file, format, loop, speed : for ``replay``
        Path, log format (``"auto"``, ``"seacue"`` or an IMU format of
        :func:`seacue.imu.readers.read_imu_log`), replay again at the end, time scale [-].
    mounting, specific_force, acc_sign : for ``replay`` of an IMU log
        How the sensor sits in the vehicle (required for IMU logs, e.g. ``"FLU"``; see
        :func:`seacue.imu.motion.to_vehicle_motion`), how to get specific force
        (``"measured"``, or ``"gravity"`` / ``"gravity+centripetal"`` for logs without
        accelerations), and the accelerometer sign convention.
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

    kind: str = "ship"
    scenario: Any = None
    listen: tuple[str, int] = ("127.0.0.1", 7702)
    file: str | None = None
    format: str = "auto"
    loop: bool = False
    speed: float = 1.0
    mounting: str | None = None
    specific_force: str = "measured"
    acc_sign: float = 1.0
    stale_s: float = 0.25
    fade_s: float = 1.0
    plausible: PlausibleSettings = field(default_factory=PlausibleSettings)
    allow: tuple[str, ...] = ()
    key_file: str | None = None
    seq_forget_s: float = 2.0
    read_budget_us: float = 500.0
    read_max: int = 64
    resample: str = "interpolate"
    resample_delay_s: float = 0.0
    extrapolate_max_s: float = 0.1


@dataclass(frozen=True)
class LinkSettings:
    """How to reach the rig: ``protocol`` (native, moog, template), ``url``
    (``udp://host:port`` or ``serial:///dev/ttyX?baud=N``), the feedback watchdog
    ``feedback_timeout_s`` [s] (rigs with feedback), ``key_file`` (a shared key: native
    protocol v2 with HMAC instead of v1), and the following-error bound: measured lengths
    further than ``following_error_m`` [m] from the commanded ones (through the rig's
    expected lag) for ``following_error_s`` [s] latch a fault."""

    protocol: str = "native"
    url: str = "udp://127.0.0.1:7701"
    feedback_timeout_s: float = 0.5
    key_file: str | None = None
    following_error_m: float = 0.02
    following_error_s: float = 0.5


@dataclass(frozen=True)
class EngageSettings:
    """Engage and park: ``soft_start_s`` (blend-in of the washout after the rig engaged) [s],
    ``park_fade_s`` (ramp back to neutral before PARK) [s], ``engage_timeout_s`` and
    ``park_timeout_s`` [s], ``auto_engage`` (engage at start)."""

    soft_start_s: float = 5.0
    park_fade_s: float = 2.0
    engage_timeout_s: float = 30.0
    park_timeout_s: float = 20.0
    auto_engage: bool = True


@dataclass(frozen=True)
class LimitSettings:
    """Limits applied before anything is sent: ``stroke_margin_m`` [m] kept from each stroke
    end, the workspace ``pose_limiter`` (scale an unreachable pose toward neutral) and the
    actuator ``rate_limiter`` (velocity and acceleration of the rig geometry)."""

    stroke_margin_m: float = 0.005
    pose_limiter: bool = True
    rate_limiter: bool = True


@dataclass(frozen=True)
class TelemetrySettings:
    """Per-tick telemetry: ``file`` (None: off), ``format`` (``"csv"`` or ``"parquet"``, which
    needs pyarrow), ``flush_s`` (rows are written to the file at least this often [s]).
    ``capacity_s`` is accepted in a config with a deprecation warning and has no effect
    (telemetry streams to the file)."""

    file: str | None = None
    format: str = "csv"
    flush_s: float = 1.0


@dataclass(frozen=True)
class ServiceConfig:
    """The whole configuration (see :data:`EXAMPLE_CONFIG` for every key)."""

    rate_hz: float = 100.0
    duration_s: float = 0.0
    status_interval_s: float = 1.0
    send_thread: bool = True
    realtime_priority: int = 0
    cpu: int = -1
    source: SourceSettings = field(default_factory=SourceSettings)
    washout: ClassicalParams = field(default_factory=lambda: classical_params_from_table({}))
    geometry: StewartGeometry = field(default_factory=StewartGeometry.default)
    moog: MoogConfig = field(default_factory=MoogConfig)
    template: TemplateConfig = field(default_factory=TemplateConfig)
    #: ``[mock_rig]``: keyword arguments of :class:`~seacue.rigsim.native.MockRigParams`
    #: for ``seacue mock-rig --config`` (``seacue run`` ignores them).
    mock_rig: dict[str, Any] = field(default_factory=dict)
    link: LinkSettings = field(default_factory=LinkSettings)
    engage: EngageSettings = field(default_factory=EngageSettings)
    limits: LimitSettings = field(default_factory=LimitSettings)
    telemetry: TelemetrySettings = field(default_factory=TelemetrySettings)
    origin: str = "<defaults>"
    text: str = ""

    @property
    def dt(self) -> float:
        """Tick period [s]."""
        return 1.0 / self.rate_hz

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


def _table(doc: dict[str, Any], name: str, where: str) -> dict[str, Any]:
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise ConfigError(f"{where}: [{name}] must be a table")
    return t


def _source(doc: dict[str, Any], f: str) -> SourceSettings:
    t = _table(doc, "source", f)
    w = f"{f}: source"
    check_keys(t, ("kind", "stale_s", "fade_s", "ship", "udp", "replay", "plausible"), w)
    kind = get_str(t, "kind", w, "ship", SOURCE_KINDS)
    kw: dict[str, Any] = {
        "kind": kind,
        "stale_s": get_float(t, "stale_s", w, 0.01, 60.0, 0.25),
        "fade_s": get_float(t, "fade_s", w, 0.0, 60.0, 1.0),
    }
    ship = t.get("ship", {})
    if not isinstance(ship, dict):
        raise ConfigError(f"{w}.ship must be a table")
    from seacue.ship.simulation import Scenario, scenario_preset

    fields_ = dict(ship)
    preset = fields_.pop("preset", "seaway")
    try:
        base = scenario_preset(preset)
    except SeacueError as exc:
        raise ConfigError(f"{w}.ship.preset: {exc}") from None
    try:
        merged = Scenario.from_dict({**base.__dict__, **fields_}, f"{w}.ship")
    except ConfigError as exc:  # named once: from_dict was told where
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(w) else f"{w}.ship: {msg}") from None
    kw["scenario"] = merged
    udp = t.get("udp", {})
    if not isinstance(udp, dict):
        raise ConfigError(f"{w}.udp must be a table")
    wu = f"{w}.udp"
    check_keys(
        udp,
        (
            "listen",
            "allow",
            "key_file",
            "seq_forget_s",
            "read_budget_us",
            "read_max",
            "resample",
            "resample_delay_s",
            "extrapolate_max_s",
        ),
        wu,
    )
    listen = get_str(udp, "listen", wu, "127.0.0.1:7702")
    kw["listen"] = _parse_url(f"udp://{listen}", f"{wu}.listen")["remote"]
    allow = udp.get("allow", [])
    if not isinstance(allow, list) or not all(isinstance(a, str) and a for a in allow):
        raise ConfigError(f'{wu}.allow: expected a list of "host" or "host:port" strings')
    kw["allow"] = tuple(allow)
    kw["key_file"] = _relative(get_str(udp, "key_file", wu, None), f)
    kw["seq_forget_s"] = get_float(udp, "seq_forget_s", wu, 0.05, 3600.0, 2.0)
    kw["read_budget_us"] = get_float(udp, "read_budget_us", wu, 10.0, 100_000.0, 500.0)
    kw["read_max"] = int(get_float(udp, "read_max", wu, 1, 10_000, 64))
    kw["resample"] = get_str(
        udp, "resample", wu, "interpolate", ("interpolate", "extrapolate", "hold")
    )
    kw["resample_delay_s"] = get_float(udp, "resample_delay_s", wu, 0.0, 1.0, 0.0)
    kw["extrapolate_max_s"] = get_float(udp, "extrapolate_max_s", wu, 0.0, 1.0, 0.1)
    pl = t.get("plausible", {})
    if not isinstance(pl, dict):
        raise ConfigError(f"{w}.plausible must be a table")
    wp = f"{w}.plausible"
    check_keys(
        pl,
        (
            "f_max_mps2",
            "omega_max_rad_s",
            "roll_pitch_max_deg",
            "f_rate_max_mps3",
            "omega_rate_max_rad_s2",
        ),
        wp,
    )
    kw["plausible"] = PlausibleSettings(
        f_max_mps2=get_float(pl, "f_max_mps2", wp, 10.0, 1000.0, 30.0),
        omega_max_rad_s=get_float(pl, "omega_max_rad_s", wp, 0.01, 100.0, 2.0),
        roll_pitch_max_deg=get_float(pl, "roll_pitch_max_deg", wp, 1.0, 90.0, 60.0),
        f_rate_max_mps3=get_float(pl, "f_rate_max_mps3", wp, 1.0, 1e6, 500.0),
        omega_rate_max_rad_s2=get_float(pl, "omega_rate_max_rad_s2", wp, 0.1, 1e5, 50.0),
    )
    rep = t.get("replay", {})
    if not isinstance(rep, dict):
        raise ConfigError(f"{w}.replay must be a table")
    check_keys(
        rep,
        ("file", "format", "loop", "speed", "mounting", "specific_force", "acc_sign"),
        f"{w}.replay",
    )
    kw["file"] = get_str(rep, "file", f"{w}.replay", None)
    kw["format"] = get_str(rep, "format", f"{w}.replay", "auto")
    kw["loop"] = get_bool(rep, "loop", f"{w}.replay", False)
    kw["speed"] = get_float(rep, "speed", f"{w}.replay", 0.01, 100.0, 1.0)
    kw["mounting"] = get_str(rep, "mounting", f"{w}.replay", None)
    kw["specific_force"] = get_str(
        rep,
        "specific_force",
        f"{w}.replay",
        "measured",
        ("measured", "gravity", "gravity+centripetal"),
    )
    kw["acc_sign"] = get_float(rep, "acc_sign", f"{w}.replay", -1.0, 1.0, 1.0)
    if kw["acc_sign"] not in (-1.0, 1.0):
        raise ConfigError(f"{w}.replay.acc_sign: expected 1 or -1, got {kw['acc_sign']}")
    if kind == "replay":
        if not kw["file"]:
            raise ConfigError(f'{w}.replay.file: required when source.kind = "replay"')
        kw["file"] = _relative(kw["file"], f)
    return SourceSettings(**kw)


def _relative(path: str | None, origin: str) -> str | None:
    """A path from a config file, relative to that file's folder (as written if absolute or
    if the config did not come from a file)."""
    if not path:
        return None
    p = Path(path)
    if p.is_absolute() or origin.startswith("<"):
        return path
    return str(Path(origin).parent / p)


def parse_config(doc: dict[str, Any], origin: str = "<config>", text: str = "") -> ServiceConfig:
    """A :class:`ServiceConfig` from a parsed TOML document; ``origin`` names it in errors."""
    f = origin
    check_keys(doc, TABLES, f)
    svc = _table(doc, "service", f)
    check_keys(
        svc,
        ("rate_hz", "duration_s", "status_interval_s", "send_thread", "realtime_priority", "cpu"),
        f"{f}: service",
    )
    kw: dict[str, Any] = {
        "rate_hz": get_float(svc, "rate_hz", f"{f}: service", 1.0, 2000.0, 100.0),
        "duration_s": get_float(svc, "duration_s", f"{f}: service", 0.0, 1e7, 0.0),
        "status_interval_s": get_float(svc, "status_interval_s", f"{f}: service", 0.0, 3600.0, 1.0),
        "send_thread": get_bool(svc, "send_thread", f"{f}: service", True),
        "realtime_priority": int(get_float(svc, "realtime_priority", f"{f}: service", 0, 99, 0)),
        "cpu": int(get_float(svc, "cpu", f"{f}: service", -1, 1023, -1)),
        "origin": origin,
        "text": text,
    }
    kw["source"] = _source(doc, f)
    kw["washout"] = classical_params_from_table(_table(doc, "washout", f), f"{f}: washout")
    if "rig" in doc:
        kw["geometry"] = StewartGeometry.from_dict(_table(doc, "rig", f), f"{f}: rig")
    if "moog" in doc:
        kw["moog"] = MoogConfig.from_dict(_table(doc, "moog", f), f"{f}: moog")
    if "template" in doc:
        kw["template"] = TemplateConfig.from_dict(_table(doc, "template", f), f"{f}: template")
    if "mock_rig" in doc:
        from seacue.service.rigfile import parse_mock_rig

        kw["mock_rig"] = parse_mock_rig(doc["mock_rig"], f)
    ln = _table(doc, "link", f)
    w = f"{f}: link"
    check_keys(
        ln,
        (
            "protocol",
            "url",
            "feedback_timeout_s",
            "key_file",
            "following_error_m",
            "following_error_s",
        ),
        w,
    )
    url = get_str(ln, "url", w, "udp://127.0.0.1:7701")
    _parse_url(url, f"{w}.url")  # type: ignore[arg-type]
    kw["link"] = LinkSettings(
        protocol=get_str(ln, "protocol", w, "native", PROTOCOLS),  # type: ignore[arg-type]
        url=url,  # type: ignore[arg-type]
        feedback_timeout_s=get_float(ln, "feedback_timeout_s", w, 0.02, 30.0, 0.5),
        key_file=_relative(get_str(ln, "key_file", w, None), f),
        following_error_m=get_float(ln, "following_error_m", w, 0.001, 1.0, 0.02),
        following_error_s=get_float(ln, "following_error_s", w, 0.02, 30.0, 0.5),
    )
    en = _table(doc, "engage", f)
    w = f"{f}: engage"
    check_keys(
        en, ("soft_start_s", "park_fade_s", "engage_timeout_s", "park_timeout_s", "auto_engage"), w
    )
    kw["engage"] = EngageSettings(
        soft_start_s=get_float(en, "soft_start_s", w, 0.0, 120.0, 5.0),
        park_fade_s=get_float(en, "park_fade_s", w, 0.0, 60.0, 2.0),
        engage_timeout_s=get_float(en, "engage_timeout_s", w, 0.5, 600.0, 30.0),
        park_timeout_s=get_float(en, "park_timeout_s", w, 0.5, 600.0, 20.0),
        auto_engage=get_bool(en, "auto_engage", w, True),
    )
    li = _table(doc, "limits", f)
    w = f"{f}: limits"
    check_keys(li, ("stroke_margin_m", "pose_limiter", "rate_limiter"), w)
    kw["limits"] = LimitSettings(
        stroke_margin_m=get_float(li, "stroke_margin_m", w, 0.0, 0.1, 0.005),
        pose_limiter=get_bool(li, "pose_limiter", w, True),
        rate_limiter=get_bool(li, "rate_limiter", w, True),
    )
    te = _table(doc, "telemetry", f)
    w = f"{f}: telemetry"
    check_keys(te, ("file", "format", "flush_s", "capacity_s"), w)
    file = get_str(te, "file", w, "") or None
    if "capacity_s" in te:
        get_float(te, "capacity_s", w, 1.0, 86400.0)  # still checked, then ignored
        warnings.warn(
            f"{w}.capacity_s is deprecated and has no effect: telemetry streams to the file",
            DeprecationWarning,
            stacklevel=2,
        )
        log.warning("%s.capacity_s is deprecated and has no effect (telemetry streams)", w)
    kw["telemetry"] = TelemetrySettings(
        file=file,
        format=get_str(te, "format", w, "csv", ("csv", "parquet")),  # type: ignore[arg-type]
        flush_s=get_float(te, "flush_s", w, 0.05, 1.0, 1.0),
    )
    cfg = ServiceConfig(**kw)
    lo, hi = cfg.geometry.stroke
    if cfg.limits.stroke_margin_m * 2 >= hi - lo:
        raise ConfigError(
            f"{f}: limits.stroke_margin_m {cfg.limits.stroke_margin_m} leaves no "
            f"stroke of ({lo}, {hi}) m"
        )
    return cfg


def load_config(path: str | Path) -> ServiceConfig:
    """Read and validate a service config file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{p}: no such config file") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{p}: invalid TOML: {exc}") from None
    return parse_config(doc, str(p), text)


#: The complete commented example printed by ``seacue config example``.
EXAMPLE_CONFIG = """\
# seacue service configuration (seacue run --config THIS_FILE).
# Units are SI unless a key says otherwise (_deg: degrees, _s: seconds, _m: metres).
# Start a mock rig first to run it as it is:  seacue mock-rig
# Every key is optional; the values shown are the defaults.

[service]
rate_hz = 100.0            # tick rate [Hz], 1-2000
duration_s = 0.0           # stop (fade, park) after this long [s]; 0 = until SIGINT/SIGTERM
status_interval_s = 1.0    # status line period on stderr [s]; 0 = off
send_thread = true         # send from an I/O thread (the tick does not wait in sendto)
realtime_priority = 0      # 1-99: run the loop under SCHED_FIFO at this priority (Linux; needs
                           # the right to, e.g. CAP_SYS_NICE); 0 = normal scheduling
cpu = -1                   # pin the service to this CPU (Linux); -1 = any

[source]
kind = "ship"              # "ship" (built-in simulator), "udp" (external simulator), "replay"
stale_s = 0.25             # no new sample for this long [s]: the cue fades to neutral
fade_s = 1.0               # fade to neutral and back [s]

[source.ship]
preset = "seaway"          # built-in scenario: "seaway", "calm-turn", "yacht-beam-sea"
# Any scenario field overrides the preset, for example:
# ship = "bulk-160"        # "kvlcc2", "kvlcc2-model", "bulk-160", "yacht-12"
# hs = 3.0                 # significant wave height [m]
# tp = 9.0                 # peak period [s]
# wave_heading_deg = 210.0 # direction the waves travel toward [deg]
# wind_speed = 12.0        # [m/s]; wind_from_deg = 40.0
# current_speed = 0.5      # [m/s]; current_to_deg = 90.0
# rudder_times = [0.0, 60.0, 120.0]
# rudder_deg = [0.0, 10.0, 0.0]

[source.udp]
listen = "127.0.0.1:7702"  # vehicle-motion input v1 (56 bytes) or JSON lines (docs/protocol.md)
allow = []                 # senders accepted, "host" or "host:port"; [] = the first one heard
# key_file = "motion.key"  # shared key: accept only motion input v2 (SQM2, HMAC-SHA256)
seq_forget_s = 2.0         # no accepted sample for this long [s]: forget the last seq and sender
read_budget_us = 500.0     # most time one tick spends reading input [us]; the rest is dropped
read_max = 64              # most datagrams one tick reads
resample = "interpolate"   # "interpolate" (by time stamp), "extrapolate" or "hold"
resample_delay_s = 0.0     # interpolation delay [s]; 0 = one measured input period
extrapolate_max_s = 0.1    # longest extrapolation horizon [s]

[source.plausible]         # input outside these is rejected and counted (docs/input.md)
f_max_mps2 = 30.0          # each specific-force component [m/s^2]
omega_max_rad_s = 2.0      # each angular-velocity component [rad/s]
roll_pitch_max_deg = 60.0  # roll and pitch [deg]
f_rate_max_mps3 = 500.0    # change of specific force between samples [m/s^3]
omega_rate_max_rad_s2 = 50.0 # change of angular velocity between samples [rad/s^2]

[source.replay]
# file = "motion.csv"      # a VehicleMotion CSV (seacue) or an IMU log (docs/imu.md)
format = "auto"
loop = false
speed = 1.0                # time scale
# mounting = "FLU"         # IMU logs: sensor axes in the vehicle (required for them)
specific_force = "measured" # or "gravity", "gravity+centripetal" for logs without acc
acc_sign = 1.0

[washout]
preset = "ship"            # "ship" (attitude channel), "ship-classical", "flight"
# [washout.classical]      # any ClassicalParams field overrides the preset (docs/config.md)
# tilt_rate_limit_deg = 3.0

# [rig]                    # rig geometry (docs/config.md); the default rig if absent
# base_radius = 0.9
# stroke = [0.86, 1.26]

# [mock_rig]               # read by seacue mock-rig --config THIS_FILE only; run ignores it
# timeout_s = 0.2          # (and seacue rig info --config THIS_FILE reads [rig] from here)
# ramp_speed = 0.1

[link]
protocol = "native"        # "native", "moog" (then a [moog] table) or "template" ([template])
url = "udp://127.0.0.1:7701"   # or "serial:///dev/ttyUSB0?baud=115200"
feedback_timeout_s = 0.5   # rig silent this long while moving: park and latch a fault
# key_file = "rig.key"     # shared key: native protocol v2 (HMAC-SHA256) instead of v1
following_error_m = 0.02   # measured lengths this far from the commanded ones [m] ...
following_error_s = 0.5    # ... for this long [s]: park and latch a fault

[engage]
soft_start_s = 5.0         # blend the washout in after the rig reports ENGAGED [s]
park_fade_s = 2.0          # ramp back to neutral before PARK [s]
engage_timeout_s = 30.0
park_timeout_s = 20.0
auto_engage = true

[limits]
stroke_margin_m = 0.005    # kept from each stroke end [m]
pose_limiter = true        # scale an unreachable pose back toward neutral
rate_limiter = true        # actuator velocity and acceleration limits of the rig

[telemetry]
file = ""                  # e.g. "run.csv" (or .parquet with format = "parquet")
format = "csv"
flush_s = 1.0              # rows reach the file at least this often [s]
"""
