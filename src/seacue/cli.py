"""The ``seacue`` command.

A thin layer over importable functions: each subcommand parses its options, calls one function
and prints its result (a human summary, or with ``--json`` one JSON object on stdout and nothing
else there). Logging goes to stderr. Heavy modules are imported inside the handlers so that
``seacue --help`` and ``seacue mock-rig`` start quickly.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

from seacue import __version__
from seacue.errors import SeacueError

__all__ = ["main"]

log = logging.getLogger("seacue")

Handler = Callable[[argparse.Namespace], int]

#: The washout presets (the keys of seacue.cueing.presets.CLASSICAL_PRESETS, spelt out here so
#: that building the parser does not import numpy).
WASHOUT_PRESETS = ("ship", "ship-classical", "flight")


def _print_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    try:
        import numpy as np

        if isinstance(o, np.generic):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


# --- demo -------------------------------------------------------------------------------------


def _add_demo(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo",
        help="run the whole chain in real time against a mock rig on loopback",
        description="Built-in ship scenario -> classical washout -> default rig -> native "
        "protocol over UDP -> seacue mock-rig (a subprocess on a free loopback port). Ends by "
        "parking the rig.",
    )
    p.add_argument(
        "--duration", type=float, default=20.0, metavar="S", help="run time [s] (default 20)"
    )
    p.add_argument(
        "--rate", type=float, default=100.0, metavar="HZ", help="tick rate [Hz] (default 100)"
    )
    p.add_argument("--out", metavar="DIR", help="write telemetry.csv and telemetry.png here")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(handler=_cmd_demo)


def _cmd_demo(args: argparse.Namespace) -> int:
    from seacue.service.demo import run_demo

    res = run_demo(duration_s=args.duration, rate_hz=args.rate, out_dir=args.out)
    if args.json:
        _print_json(res)
    else:
        lo, hi = res["stroke_m"]
        print(
            f"seacue demo: {res['ticks']} ticks at {res['rate_hz']:g} Hz "
            f"({res['duration_s']:g} s), {res['deadline_misses']} deadline misses"
        )
        print(
            f"  commands sent {res['packets_sent']}, feedback received "
            f"{res['feedback_received']}, unsafe ticks held {res['held_unsafe']}"
        )
        print(
            f"  actuator lengths {res['min_length_m']:.4f} .. {res['max_length_m']:.4f} m "
            f"(stroke {lo:g} .. {hi:g} m)"
        )
        t = res["timing"]
        print(
            f"  tick compute p50 {t['compute_p50_us']:.0f} us, p99 {t['compute_p99_us']:.0f}"
            f" us; wake-up jitter p99 {t['jitter_p99_us']:.0f} us"
        )
        print(f"  rig final state: {res['rig_final_state']}")
        for f in res.get("files", []):
            print(f"  wrote {f}")
    return 0 if res["rig_final_state"] == "PARKED" and res["mock_rig_exit_code"] == 0 else 1


# --- run and config ---------------------------------------------------------------------------


def _add_run(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "run",
        help="run the real-time service (drive a rig from a motion source)",
        description="The main job: read vehicle motion (built-in ship simulator, UDP input or "
        "a replay), wash it out, limit it and stream it to the rig at a fixed rate until "
        "SIGINT/SIGTERM, the configured duration or the end of a replay; then fade to neutral "
        "and park. Exit status: 0 parked, 2 bad config, 3 a fault was latched, 4 not parked, "
        "5 every input sample was rejected (docs/safety.md).",
    )
    p.add_argument("--config", metavar="FILE", help="service TOML (seacue config example)")
    p.add_argument("--source", metavar="URL", help="listen for vehicle motion: udp://HOST:PORT")
    p.add_argument(
        "--rig", metavar="URL", help="the rig: udp://HOST:PORT or serial:///dev/ttyX?baud=N"
    )
    p.add_argument("--duration", type=float, metavar="S", help="stop after S seconds")
    p.add_argument("--telemetry", metavar="FILE", help="write per-tick telemetry here")
    p.add_argument(
        "--no-keys",
        action="store_true",
        help="do not read operator keys (p pause, e engage, r reset, q quit)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(handler=_cmd_run)


def _cmd_run(args: argparse.Namespace) -> int:
    from seacue.service.config import ServiceConfig, load_config
    from seacue.service.keys import KeyReader
    from seacue.service.runner import ServiceRunner

    cfg = load_config(args.config) if args.config else ServiceConfig()
    cfg = cfg.with_overrides(args.source, args.rig, args.duration, args.telemetry)
    if not _preflight(cfg):
        return 2

    with KeyReader(enabled=not args.no_keys) as keys:
        poll = keys.poll if keys.active else None
        with ServiceRunner(cfg, status=_status_line, keys=poll) as runner:
            res = runner.run()
    path = runner.write_telemetry()
    if path:
        res["telemetry_file"] = path
    if args.json:
        _print_json(res)
    else:
        print(
            f"seacue run: {res['ticks']} ticks at {res['rate_hz']:g} Hz, stopped by "
            f"{res['stop_reason']}; rig {res['rig_final_state']}; "
            f"{res['deadline_misses']} deadline misses; {res['held_unsafe']} unsafe holds"
        )
        for label, key in (
            ("input rejected", "input_rejected"),
            ("codec refusals", "codec_refusals"),
            ("gate interventions", "gate_interventions"),
            ("rig faults seen", "rig_faults"),
        ):
            if res.get(key):
                items = sorted(res[key].items(), key=lambda kv: -kv[1])
                print(f"  {label}: " + ", ".join(f"{k} {v}" for k, v in items))
        if res.get("error") or res.get("session_error"):
            print(f"  fault: {res.get('error') or res.get('session_error')}")
    return int(res["exit_code"])


def _status_line(line: str) -> None:
    """A status line on stderr (flushed: a person watches it)."""
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def _preflight(cfg: Any) -> bool:
    """The checks of ``seacue config check`` before a run: an error in what the run opens at
    start (files, ports, codec) is printed and stops it (False); the other findings are
    logged as warnings (the real-time path handles what they warn of safely)."""
    from seacue.service.checks import cross_checks, open_checks

    found = open_checks(cfg)
    errors = [f for f in found if f.level == "error"]
    for f in errors:
        print(f"seacue run: error: {f.message} [{', '.join(f.keys)}]", file=sys.stderr)
    if errors:
        return False
    for f in found + cross_checks(cfg):
        log.warning("config check: %s", f)
    return True


def _add_config(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "config",
        help="print an example config, or check one",
        description="Service configuration tools.",
    )
    cs = p.add_subparsers(dest="config_command", metavar="ACTION", required=True)
    ex = cs.add_parser(
        "example",
        help="print a complete commented config that runs as it is",
        description="Prints a complete commented service config (built-in ship "
        "source, default rig, native protocol to 127.0.0.1:7701, where "
        "'seacue mock-rig' listens by default).",
    )
    ex.set_defaults(handler=_cmd_config_example)
    ck = cs.add_parser(
        "check",
        help="validate a config file and everything the run will open",
        description="Validates a service config: keys and ranges (errors name the file, key, "
        "value and the allowed range), then every file and port the run opens (replay and its "
        "format, telemetry file, key files, motion-input port, serial device) and how the "
        "tables fit together (codec envelopes and value ranges against the workspace and the "
        "washout limits, park timeout against the park ramp, [rig] limits against the rig's "
        "own with --rig-config, and for protocol moog against the 6DOF2000E figures). "
        "Exit status: 0 no errors (warnings are printed), 2 errors.",
    )
    ck.add_argument("file", metavar="FILE")
    ck.add_argument(
        "--rig-config",
        metavar="RIGFILE",
        help="the rig's own config (a seacue mock-rig --config file): compare its [rig], "
        "[mock_rig] and protocol tables with the service's",
    )
    ck.add_argument("--json", action="store_true", help="print one JSON object")
    ck.set_defaults(handler=_cmd_config_check)


def _cmd_config_example(args: argparse.Namespace) -> int:
    from seacue.service.config import EXAMPLE_CONFIG

    sys.stdout.write(EXAMPLE_CONFIG)
    return 0


def _cmd_config_check(args: argparse.Namespace) -> int:
    from seacue.errors import ConfigError
    from seacue.service.checks import check_config
    from seacue.service.config import load_config
    from seacue.service.rigfile import load_rig_config

    try:
        cfg = load_config(args.file)
        rig = load_rig_config(args.rig_config) if args.rig_config else None
    except ConfigError as exc:
        if not args.json:
            raise
        _print_json(
            {
                "file": args.file,
                "valid": False,
                "errors": [{"level": "error", "keys": [], "message": str(exc)}],
                "warnings": [],
            }
        )
        print(f"seacue config: error: {exc}", file=sys.stderr)
        return 2
    found = check_config(cfg, rig, str(args.rig_config))
    errors = [f for f in found if f.level == "error"]
    warnings_ = [f for f in found if f.level != "error"]
    res = {
        "file": args.file,
        "valid": not errors,
        "rate_hz": cfg.rate_hz,
        "source": cfg.source.kind,
        "washout_attitude_channel": cfg.washout.attitude_channel,
        "protocol": cfg.link.protocol,
        "rig_url": cfg.link.url,
        "stroke_m": list(cfg.geometry.stroke),
        "telemetry": cfg.telemetry.file,
        "rig_config": args.rig_config,
        "errors": [f.as_dict() for f in errors],
        "warnings": [f.as_dict() for f in warnings_],
    }
    if args.json:
        _print_json(res)
    else:
        for f in found:
            print(f"{args.file}: {f}", file=sys.stderr if f.level == "error" else sys.stdout)
        state = "valid" if not errors else f"{len(errors)} error(s)"
        if warnings_:
            state += f", {len(warnings_)} warning(s)"
        print(
            f"{args.file}: {state} ({cfg.source.kind} source at {cfg.rate_hz:g} Hz, "
            f"{cfg.link.protocol} rig at {cfg.link.url})"
        )
    return 2 if errors else 0


# --- mock-rig ---------------------------------------------------------------------------------


def _add_mock_rig(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mock-rig",
        help="simulate a 6-actuator rig (native, Moog 6DOF2000E or template protocol)",
        description="Listens for commands over UDP (or a serial port), simulates six actuators "
        "(stroke, velocity and acceleration limits, servo lag) and the protocol's state machine "
        "and faults, and answers with feedback after every datagram and periodically to the "
        "host that engaged it, whose commands alone it applies until it has been parked for "
        "1 s (template controllers answer nothing). Prints where it listens on stderr. "
        "SIGINT/SIGTERM park the rig and exit 0.",
    )
    p.add_argument(
        "--host",
        help="address to listen on (default 127.0.0.1, or the host of link.url when --config "
        "is a service config)",
    )
    p.add_argument(
        "--port",
        type=int,
        help="UDP port (default 7701, where the example service config sends, or the port of "
        "link.url when --config is a service config; 0 = any free port)",
    )
    p.add_argument(
        "--config",
        metavar="FILE",
        help="TOML with [rig], [mock_rig], [moog], [template] tables: a rig file or the "
        "service config itself (its other tables are checked, and [link] gives the default "
        "protocol, host and port)",
    )
    p.add_argument("--port-file", metavar="FILE", help="write the bound port here once ready")
    p.add_argument(
        "--protocol",
        choices=("native", "moog", "template"),
        help="what the rig speaks (default native, or link.protocol when --config is a "
        "service config)",
    )
    p.add_argument(
        "--serial",
        metavar="URL",
        help="listen on a serial port instead of UDP, e.g. serial:///dev/ttyUSB0?baud=115200",
    )
    p.add_argument(
        "--template",
        metavar="FORMAT",
        help="template frame, e.g. '<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!'",
    )
    p.add_argument("--bits", type=int, metavar="N", help="template bits per actuator (1-32)")
    p.add_argument("--encoding", choices=("binary", "decimal"), help="template value encoding")
    p.add_argument("--start", metavar="STRING", help="template start string, e.g. '<255><255>S'")
    p.add_argument("--stop", metavar="STRING", help="template stop string, e.g. '<255><255>E'")
    p.add_argument("--moog-mode", choices=("dof", "length"), help="Moog command mode (default dof)")
    p.add_argument(
        "--heave-sign",
        type=float,
        choices=(1.0, -1.0),
        metavar="{1,-1}",
        help="Moog heave = sign * z + neutral heave (default +1; confirm on your MBC)",
    )
    p.add_argument("--telemetry", metavar="FILE", help="write telemetry CSV here")
    p.add_argument(
        "--timeout",
        type=float,
        metavar="S",
        help="command timeout [s] (default 0.2, overrides the config)",
    )
    p.add_argument(
        "--ramp-speed", type=float, metavar="M_S", help="engage/park ramp speed [m/s] (default 0.1)"
    )
    p.add_argument(
        "--max-duration", type=float, metavar="S", help="park and exit after this long [s]"
    )
    p.add_argument(
        "--key-file",
        metavar="FILE",
        help="shared key (native protocol only): speak v2 (HMAC-SHA256) and refuse v1; make "
        "one with: openssl rand -hex 32 > rig.key && chmod 600 rig.key",
    )
    p.add_argument("--json", action="store_true", help="print a JSON summary on exit")
    p.set_defaults(handler=_cmd_mock_rig)


def _check_writable(path: str, option: str) -> None:
    """Raise a SeacueError naming ``option`` unless ``path`` can be written (probed by opening
    it for append, so that an existing file is not truncated; a new one is removed again)."""
    from pathlib import Path

    p = Path(path)
    existed = p.exists()
    try:
        with p.open("a"):
            pass
    except OSError as exc:
        raise SeacueError(f"{option}: cannot write {p}: {exc.strerror}") from None
    if not existed:
        p.unlink(missing_ok=True)


def _cmd_mock_rig(args: argparse.Namespace) -> int:
    from seacue.link.moog import MoogConfig
    from seacue.link.template import TemplateConfig
    from seacue.link.transport import parse_url
    from seacue.rigsim.native import MockRigParams
    from seacue.rigsim.server import serve
    from seacue.service.rigfile import load_rig_config
    from seacue.wire import load_key

    key = load_key(args.key_file, "--key-file") if args.key_file else None
    cfg = load_rig_config(args.config)
    host, port = "127.0.0.1", 7701
    if cfg.link_url is not None and args.serial is None:
        spec = parse_url(cfg.link_url)
        if spec["kind"] == "udp":
            host, port = spec["remote"]
    host = args.host if args.host is not None else host
    port = args.port if args.port is not None else port
    protocol = args.protocol or cfg.protocol or "native"
    for option, path in (("--telemetry", args.telemetry), ("--port-file", args.port_file)):
        if path is not None:
            _check_writable(path, option)
    values = dict(cfg.mock_rig)
    if args.timeout is not None:
        values["timeout_s"] = args.timeout
    if args.ramp_speed is not None:
        values["ramp_speed"] = args.ramp_speed
    try:
        params = MockRigParams(**values)
    except SeacueError as exc:
        raise SeacueError(f"{exc} (--timeout, --ramp-speed or [mock_rig] of --config)") from None
    template = cfg.template
    overrides = {
        k: v
        for k, v in (
            ("format", args.template),
            ("bits", args.bits),
            ("start", args.start),
            ("stop", args.stop),
        )
        if v is not None
    }
    if args.encoding is not None:
        overrides["binary"] = args.encoding == "binary"
    if overrides:
        template = TemplateConfig(**(_fields_of(template) | overrides))
    moog = cfg.moog
    if args.moog_mode is not None or args.heave_sign is not None:
        kw = _fields_of(moog)
        if args.moog_mode is not None:
            kw["mode"] = args.moog_mode
        if args.heave_sign is not None:
            kw["heave_sign"] = args.heave_sign
        moog = MoogConfig(**kw)
    res = serve(
        cfg.geometry,
        params,
        host,
        port,
        args.port_file,
        args.max_duration,
        protocol=protocol,
        moog=moog,
        template=template,
        serial_url=args.serial,
        telemetry=args.telemetry,
        restore_signals=False,  # the process exits next: a second signal must not kill it
        key=key,
    )
    if args.json:
        _print_json(res)
    return 0


# --- ocean ------------------------------------------------------------------------------------


def _add_ocean(sub: argparse._SubParsersAction) -> None:
    osub = _group(
        sub,
        "ocean",
        help="FFT ocean surface: plot a height field",
        description="FFT ocean patch (JONSWAP / Pierson-Moskowitz of DNV-RP-C205 with cos-2s "
        "spreading) from seacue.ship.OceanSurface.",
    )
    q = osub.add_parser(
        "plot",
        help="write a PNG map of the elevation at one time",
        description="Synthesise a sea state on an FFT patch and write a plan-view PNG of its "
        "elevation (north up, east right, arrow toward the wave heading).",
    )
    q.add_argument("--hs", type=float, default=3.0, metavar="M", help="Hs [m] (default 3)")
    q.add_argument("--tp", type=float, default=10.0, metavar="S", help="Tp [s] (default 10)")
    q.add_argument("--gamma", type=float, default=3.3, help="JONSWAP gamma (1 = PM; 3.3)")
    q.add_argument(
        "--heading-deg", type=float, default=0.0, metavar="DEG", help="waves travel toward"
    )
    q.add_argument("--spreading-s", type=float, default=10.0, metavar="S", help="cos-2s s")
    q.add_argument("--n", type=int, default=256, help="grid points per side (default 256)")
    q.add_argument("--size", type=float, default=2000.0, metavar="M", help="patch side [m]")
    q.add_argument("--depth", type=float, default=float("inf"), metavar="M", help="depth [m] (inf)")
    q.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    q.add_argument("--time", type=float, default=0.0, metavar="S", help="time [s] (default 0)")
    q.add_argument("--out", required=True, metavar="FILE", help="PNG file to write")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(handler=_cmd_ocean_plot)


def _help_of(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def _group(sub: argparse._SubParsersAction, name: str, **kw: Any) -> argparse._SubParsersAction:
    """A command group (``seacue NAME ACTION``) that prints its help when no action is given;
    returns the group's sub-parsers (``dest`` is ``NAME_command``)."""
    p = sub.add_parser(name, **kw)
    p.set_defaults(handler=lambda args: _help_of(p))
    return p.add_subparsers(dest=f"{name}_command", metavar="ACTION")


def _cmd_ocean_plot(args: argparse.Namespace) -> int:
    from seacue.ship.waves.ocean import OceanSurface
    from seacue.tools.oceanplots import plot_ocean

    ocean = OceanSurface.from_sea_state(
        args.hs,
        args.tp,
        gamma=args.gamma,
        heading_deg=args.heading_deg,
        spreading_s=args.spreading_s,
        n=args.n,
        size=args.size,
        depth=args.depth,
        seed=args.seed,
    )
    res = {"out": str(args.out), "hs_m": args.hs, "tp_s": args.tp}
    res.update(plot_ocean(ocean, args.time, args.out, heading_deg=args.heading_deg))
    if args.json:
        _print_json(res)
    else:
        print(
            f"seacue ocean plot: {res['out']}: {args.n} x {args.n} over {args.size:g} m, "
            f"Hs {res['hs_field_m']:.2f} m in the field at t = {args.time:g} s "
            f"(asked {args.hs:g} m; {res['hs_spectrum_on_grid_m']:.2f} m on the grid)"
        )
    return 0


# --- washout ----------------------------------------------------------------------------------


def _add_washout(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "washout",
        help="inspect washout algorithms (plots)",
        description="Inspect a washout parameter set.",
    )
    wsub = p.add_subparsers(dest="washout_command", metavar="ACTION", required=True)
    q = wsub.add_parser(
        "plot",
        help="Bode plots of every channel and step responses, as PNG",
        description="Writes bode.png (every linear channel, wave band shaded), steps.png (the "
        "whole washout's step responses with its limits) and vestibular.png into DIR.",
    )
    q.add_argument(
        "--params",
        metavar="FILE",
        help="TOML with a [washout] table (preset and [washout.classical] overrides)",
    )
    q.add_argument(
        "--preset",
        default=None,
        choices=WASHOUT_PRESETS,
        help="preset when no FILE is given: ship (default), ship-classical, flight",
    )
    q.add_argument(
        "--rate",
        type=float,
        default=100.0,
        metavar="HZ",
        help="sample rate of the step responses [Hz]",
    )
    q.add_argument("--out", required=True, metavar="DIR", help="output directory")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(handler=_cmd_washout_plot)


def _washout_table(args: argparse.Namespace) -> tuple[dict[str, Any], str, str]:
    """The ``[washout]`` table, where it came from (for errors) and its name (for titles)."""
    from seacue.config import load_toml
    from seacue.cueing.presets import CLASSICAL_PRESETS
    from seacue.errors import ConfigError

    if args.params:
        doc = load_toml(args.params)
        table = doc.get("washout")
        if not isinstance(table, dict):
            raise SeacueError(f"{args.params}: no [washout] table")
        preset = table.get("preset", "ship")
        return table, f"{args.params}: washout", f"{args.params} (preset {preset})"
    name = args.preset or "ship"
    if name not in CLASSICAL_PRESETS:
        raise ConfigError(
            f"--preset: unknown preset {name!r}; valid: {', '.join(CLASSICAL_PRESETS)}"
        )
    return {"preset": name}, "--preset", f"preset {name}"


def _cmd_washout_plot(args: argparse.Namespace) -> int:
    from seacue.cueing.presets import washout_from_table
    from seacue.tools.cueplots import plot_washout

    if not (1.0 <= args.rate <= 2000.0):
        raise SeacueError(f"--rate must be in [1, 2000] Hz, got {args.rate}")
    table, where, name = _washout_table(args)
    res = plot_washout(washout_from_table(table, 1.0 / args.rate, where), args.out, name)
    if args.json:
        _print_json(res)
    else:
        print(f"washout {name}")
        for f in res["files"]:
            print(f"wrote {f}")
        # Only the channels the set has (the flight set has no attitude channel).
        for ch, axes in res["at_10s_period"].items():
            txt = ", ".join(
                f"{ax} {v['gain']:.2f} / {v['phase_deg']:+.0f} deg" for ax, v in axes.items()
            )
            print(f"  {ch} at a 10 s period: {txt}")
    return 0


# --- rig --------------------------------------------------------------------------------------


def _fields_of(obj: Any) -> dict[str, Any]:
    """The fields of a dataclass instance as keyword arguments."""
    import dataclasses

    return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}


def _add_rig(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "rig",
        help="inspect a rig geometry",
        description="Rig tools. 'rig info' prints the home lengths, stroke, limits, the "
        "largest single-DOF excursions and the Jacobian's condition number at neutral.",
    )
    rs = p.add_subparsers(dest="rig_command", metavar="SUBCOMMAND", required=True)
    info = rs.add_parser(
        "info",
        help="home lengths, excursions, condition number",
        description="Home lengths, stroke and limits, the largest single-DOF excursions "
        "(bisection per DOF and sign) and the condition number of the length Jacobian at "
        "neutral, for the default rig or the [rig] table of --config.",
    )
    info.add_argument(
        "--config",
        metavar="FILE",
        help="TOML with a [rig] table: a rig file or the service config itself",
    )
    info.add_argument("--json", action="store_true", help="print one JSON object")
    info.set_defaults(handler=_cmd_rig_info)
    jog = rs.add_parser(
        "jog",
        help="move one DOF or one actuator slowly, to commission a rig",
        description="Commissioning: moves one DOF (--dof NAME --amplitude A) or one actuator "
        "(--actuator N --amplitude-m A) along a slow sine through the whole safety chain of "
        "'seacue run' (engage, soft start, limits, last gate, park), printing the commanded "
        "and measured lengths side by side; the summary gives, per actuator, the range of "
        "both and their correlation (a swapped actuator moves the wrong one; a reversed one "
        "correlates negatively). Amplitudes whose motion leaves the workspace are refused "
        "before anything moves. Uses the [rig], [link], [limits] and [engage] tables of "
        "--config. Exit status as 'seacue run'.",
    )
    jog.add_argument("--config", metavar="FILE", help="the service config (seacue config example)")
    jog.add_argument("--rig", metavar="URL", help="override link.url")
    what = jog.add_mutually_exclusive_group(required=True)
    what.add_argument(
        "--dof", choices=("surge", "sway", "heave", "roll", "pitch", "yaw"), help="the DOF"
    )
    what.add_argument("--actuator", type=int, metavar="N", help="the actuator, 1..6")
    jog.add_argument(
        "--amplitude",
        type=float,
        metavar="A",
        help="with --dof: amplitude in degrees (roll, pitch, yaw) or metres (surge, sway, heave)",
    )
    jog.add_argument(
        "--amplitude-m", type=float, metavar="A", help="with --actuator: length amplitude [m]"
    )
    jog.add_argument(
        "--period-s", type=float, default=10.0, metavar="T", help="period of the sine [s] (10)"
    )
    jog.add_argument("--cycles", type=int, default=3, metavar="N", help="periods to run (3)")
    jog.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    jog.set_defaults(handler=_cmd_rig_jog)


def _cmd_rig_jog(args: argparse.Namespace) -> int:
    import math

    from seacue.errors import ConfigError
    from seacue.service.config import ServiceConfig, load_config
    from seacue.service.jog import run_jog

    cfg = load_config(args.config) if args.config else ServiceConfig()
    cfg = cfg.with_overrides(rig=args.rig)
    if args.dof is not None:
        if args.amplitude is None or args.amplitude_m is not None:
            raise ConfigError("rig jog: --dof takes --amplitude (deg or m), not --amplitude-m")
        angle = args.dof in ("roll", "pitch", "yaw")
        kw: dict[str, Any] = {
            "dof": args.dof,
            "amplitude": math.radians(args.amplitude) if angle else args.amplitude,
        }
    else:
        if args.amplitude_m is None or args.amplitude is not None:
            raise ConfigError("rig jog: --actuator takes --amplitude-m (m), not --amplitude")
        kw = {"actuator": args.actuator, "amplitude_m": args.amplitude_m}
    if not _preflight(cfg):
        return 2

    res = run_jog(cfg, status=_status_line, cycles=args.cycles, period_s=args.period_s, **kw)
    if args.json:
        _print_json(res)
    else:
        j = res["jog"]
        print(f"seacue rig jog: stopped by {res['stop_reason']}; rig {res['rig_final_state']}")
        if "measured_range_m" in j:
            print(f"{'actuator':<10}{'commanded':>12}{'measured':>12}{'correlation':>13}")
            for i in range(6):
                c = j["correlation"][i]
                cmd, meas = j["commanded_range_m"][i], j["measured_range_m"][i]
                corr = "-" if c is None else f"{c:.3f}"
                print(f"{i + 1:<10}{cmd:>12.4f}{meas:>12.4f}{corr:>13}")
    return int(res["exit_code"])


def _cmd_rig_info(args: argparse.Namespace) -> int:
    from seacue.service.rigfile import load_rig_config, rig_info

    res = rig_info(load_rig_config(args.config).geometry)
    if args.json:
        _print_json(res)
        return 0
    lo, hi = res["stroke_m"]
    print(f"stroke {lo:g} .. {hi:g} m; park {res['park_length_m']:.4f} m")
    print("home lengths [m]: " + " ".join(f"{v:.4f}" for v in res["home_lengths_m"]))
    print(
        f"max velocity {res['max_velocity_m_s']:g} m/s, max acceleration "
        f"{res['max_acceleration_m_s2']:g} m/s^2"
    )
    print(f"condition number at neutral: {res['condition_number_home']:.3f}")
    print(f"{'DOF':<8}{'negative':>12}{'positive':>12}")
    for name, (neg, pos) in res["excursions"].items():
        unit = "m" if name in ("surge", "sway", "heave") else "deg"
        scale = 1.0 if unit == "m" else 57.29577951308232
        print(f"{name:<8}{neg * scale:>10.4f} {unit:<3}{pos * scale:>8.4f} {unit}")
    return 0


# --- ship -------------------------------------------------------------------------------------


def _add_ship(sub: argparse._SubParsersAction) -> None:
    ssub = _group(
        sub,
        "ship",
        help="ship manoeuvring model (MMG): turning circle, zig-zag, simulation",
        description="The MMG standard method (Yasukawa & Yoshimura 2015) with roll coupling, "
        "heave and pitch in a seaway, wind, current and wave drift; presets kvlcc2, "
        "kvlcc2-model, bulk-160, yacht-12.",
    )
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--ship", default="kvlcc2-model", help="preset (default kvlcc2-model)")
    common.add_argument("--json", action="store_true", help="print one JSON object")
    t = ssub.add_parser(
        "turning",
        parents=[common],
        help="turning circle: advance, transfer, tactical and steady diameter, heel",
        description="Turning circle from a straight course at the service speed and rate, with "
        "the 4-DOF model (surge, sway, yaw, roll) unless --dof 3.",
    )
    t.add_argument("--rudder-deg", type=float, required=True, metavar="D", help="+ = starboard")
    t.add_argument("--dt", type=float, metavar="S", help="step [s] (default L / U0 / 60)")
    t.add_argument(
        "--dof",
        type=int,
        choices=(3, 4),
        default=4,
        help="model: 3 (surge, sway, yaw) or 4 (with roll; the default)",
    )
    t.set_defaults(handler=_cmd_ship_turning)
    z = ssub.add_parser(
        "zigzag",
        parents=[common],
        help="zig-zag A/R: overshoot angles and their times",
        description="Zig-zag manoeuvre, first to starboard, rudder reversed at +-A deg heading, "
        "with the 4-DOF model (surge, sway, yaw, roll) unless --dof 3.",
    )
    z.add_argument("--angle-deg", type=float, required=True, metavar="A", help="heading change")
    z.add_argument("--rudder-deg", type=float, metavar="R", help="rudder angle (default A)")
    z.add_argument("--dt", type=float, metavar="S", help="step [s] (default L / U0 / 60)")
    z.add_argument(
        "--dof",
        type=int,
        choices=(3, 4),
        default=4,
        help="model: 3 (surge, sway, yaw) or 4 (with roll; the default)",
    )
    z.set_defaults(handler=_cmd_ship_zigzag)
    s = ssub.add_parser(
        "simulate",
        parents=[common],
        help="simulate at a fixed step; wall time and final state",
        description="Simulate the ship (6-DOF by default) at a fixed RK4 step with a constant "
        "rudder, optionally in a JONSWAP sea; --scenario takes a built-in scenario name or a "
        "TOML file with a [scenario] table (then --ship, --rudder-deg and --sea are ignored).",
    )
    s.add_argument("--duration", type=float, required=True, metavar="S", help="simulated [s]")
    s.add_argument("--dt", type=float, required=True, metavar="DT", help="step [s]")
    s.add_argument("--rudder-deg", type=float, default=0.0, metavar="D", help="rudder [deg]")
    s.add_argument("--sea", metavar="HS,TP,HEADING", help="sea state: Hs [m], Tp [s], toward [deg]")
    s.add_argument("--scenario", metavar="NAME|FILE", help="built-in scenario or TOML file")
    s.add_argument("--out", metavar="FILE", help="write the trajectory and bridge motion CSV")
    s.add_argument("--plot", metavar="FILE", help="write a PNG of the track and bridge motion")
    s.set_defaults(handler=_cmd_ship_simulate)


def _cmd_ship_turning(args: argparse.Namespace) -> int:
    from seacue.tools.shipreport import turning_report

    res = turning_report(args.ship, args.rudder_deg, args.dt, args.dof)
    res.setdefault("dof", args.dof)
    if args.json:
        _print_json(res)
    else:
        print(
            f"seacue ship turning: {res['ship']} ({res['dof']}-DOF), rudder "
            f"{res['rudder_deg']:g} deg: advance "
            f"{res['advance_L']:.2f} L, transfer {res['transfer_L']:.2f} L, tactical diameter "
            f"{res['tactical_diameter_L']:.2f} L, steady diameter {res['steady_diameter_L']:.2f}"
            f" L, t90 {res['t90_s']:.1f} s, speed ratio {res['speed_ratio']:.2f}, heel "
            f"{res['heel_steady_deg']:.2f} deg"
        )
    return 0


def _cmd_ship_zigzag(args: argparse.Namespace) -> int:
    from seacue.tools.shipreport import zigzag_report

    res = zigzag_report(args.ship, args.angle_deg, args.rudder_deg, args.dt, args.dof)
    res.setdefault("dof", args.dof)
    if args.json:
        _print_json(res)
    else:
        over = ", ".join(f"{v:.2f}" for v in res["overshoots_deg"])
        times = ", ".join(f"{v:.1f}" for v in res["peak_times_s"])
        print(
            f"seacue ship zigzag: {res['ship']} ({res['dof']}-DOF) "
            f"{res['angle_deg']:g}/{res['rudder_deg']:g}: "
            f"overshoots {over} deg at {times} s"
        )
    return 0


def _cmd_ship_simulate(args: argparse.Namespace) -> int:
    from seacue.tools.shipreport import parse_sea, simulate_report

    scenario = None
    if args.scenario:
        from pathlib import Path

        from seacue.ship.simulation import Scenario, scenario_preset

        if Path(args.scenario).suffix == ".toml":
            from seacue.config import check_keys, load_toml

            doc = load_toml(args.scenario)
            check_keys(doc, ("scenario",), str(args.scenario))
            scenario = Scenario.from_dict(doc.get("scenario", {}), f"{args.scenario}: scenario")
        else:
            scenario = scenario_preset(args.scenario)
    sea = parse_sea(args.sea) if args.sea else None
    res = simulate_report(
        args.ship, args.duration, args.dt, args.rudder_deg, sea, args.out, args.plot, scenario
    )
    if args.json:
        _print_json(res)
    else:
        fs = res["final_state"]
        print(
            f"seacue ship simulate: {res['ship']}, {res['steps']} steps of {res['dt_s']:g} s in "
            f"{res['wall_s'] * 1e3:.1f} ms ({res['real_time_factor']:.0f} x real time; model "
            f"built in {res['build_s']:.2f} s)"
        )
        print(
            f"  final: x {fs['x']:.1f} m, y {fs['y']:.1f} m, heading {fs['psi_deg']:.1f} deg, "
            f"u {fs['u']:.3f} m/s"
        )
        for f in res["files"]:
            print(f"  wrote {f}")
    return 0


# --- imu --------------------------------------------------------------------------------------


def _add_imu(sub: argparse._SubParsersAction) -> None:
    isub = _group(
        sub,
        "imu",
        help="IMU logs: what a log file holds",
        description="IMU-log tools (seacue.imu.readers): Witmotion binary and text logs, "
        "phyphox, Xsens, PX4 ULog, the vessel captures (canboat-csv) and seacue CSVs.",
    )
    q = isub.add_parser(
        "info",
        help="format, duration, rate, sample and NaN counts, rejected frames",
        description="Read an IMU log and print its format, duration, median rate, sample "
        "counts, NaN counts per quantity and the reader's counters (rejected frames, skipped "
        "bytes, how the timestamps were made).",
    )
    q.add_argument("file", metavar="FILE", help="the log file")
    q.add_argument("--format", default="auto", help="format name (default: detect)")
    q.add_argument("--device", help="device to keep (WitMotion app CSV with several sensors)")
    q.add_argument(
        "--rate", type=float, metavar="HZ", help="sample rate for logs without timestamps"
    )
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(handler=_cmd_imu_info)


def _cmd_imu_info(args: argparse.Namespace) -> int:
    from seacue.imu.readers import imu_info, read_imu_log

    options: dict[str, Any] = {}
    if args.device is not None:
        options["device"] = args.device
    if args.rate is not None:
        options["rate_hz"] = args.rate
    try:
        res = imu_info(read_imu_log(args.file, args.format, **options))
    except FileNotFoundError as exc:
        raise SeacueError(str(exc)) from None
    if args.json:
        _print_json(res)
        return 0
    print(
        f"{res['file']}: {res['format']}{' (' + res['device'] + ')' if res['device'] else ''}, "
        f"{res['samples']} samples over {res['duration_s']:.3f} s"
        + (f" at {res['rate_hz']:.3f} Hz median" if res["rate_hz"] else "")
    )
    have = [k for k in ("acc", "gyro", "euler") if res[f"has_{k}"]]
    print(
        f"  quantities: {', '.join(have) or 'none'}; missing: "
        f"{', '.join(k for k in ('acc', 'gyro', 'euler') if k not in have) or 'none'}"
    )
    print("  NaN values: " + ", ".join(f"{k} {v}" for k, v in res["nan_counts"].items()))
    if res["stats"]:
        print("  reader: " + ", ".join(f"{k} {v}" for k, v in res["stats"].items()))
    return 0


# --- entry point ------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``seacue`` (all subcommands)."""
    parser = argparse.ArgumentParser(
        prog="seacue",
        description="Motion-platform washout and cueing for ship simulators.",
    )
    parser.add_argument("--version", action="version", version=f"seacue {__version__}")
    parser.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0,
        help="more log output on stderr (-vv for debug)",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for add in (
        _add_demo,
        _add_run,
        _add_config,
        _add_mock_rig,
        _add_rig,
        _add_ocean,
        _add_ship,
        _add_washout,
        _add_imu,
    ):
        add(sub)
    return parser


#: Thread pools of the linear-algebra libraries. seacue's per-tick work uses tiny matrices, for
#: which extra BLAS threads only spin and compete with the real-time loop (and, on a 2-core
#: machine, with the rig process); one thread each unless the user set otherwise. This only
#: takes effect before numpy is first imported, i.e. when ``seacue`` runs as a command.
_SINGLE_THREADED = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``seacue`` with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    for var in _SINGLE_THREADED:
        os.environ.setdefault(var, "1")
    parser = build_parser()
    args = parser.parse_args(argv)
    level = (logging.WARNING, logging.INFO, logging.DEBUG)[min(args.verbose, 2)]
    logging.basicConfig(
        level=level, format="%(asctime)s %(levelname)s %(name)s: %(message)s", stream=sys.stderr
    )
    if args.command is None:
        parser.print_help()
        return 2
    handler: Handler = args.handler
    try:
        return handler(args)
    except SeacueError as exc:
        print(f"seacue {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.filename is None:
            raise
        # A file or device the user named (an option's path): say which, without a traceback.
        print(f"seacue {args.command}: error: {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover - interactive
        return 130
