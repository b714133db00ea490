"""``seacue run``: the real-time service, driving a rig from a motion source."""

from __future__ import annotations

import argparse

from seacue.cli.common import SubParsers, preflight, print_json, status_line

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add ``run`` to ``sub``."""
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
    if not preflight(cfg):
        return 2

    with KeyReader(enabled=not args.no_keys) as keys:
        poll = keys.poll if keys.active else None
        with ServiceRunner(cfg, status=status_line, keys=poll) as runner:
            res = runner.run()
    path = runner.write_telemetry()
    if path:
        res["telemetry_file"] = path
    if args.json:
        print_json(res)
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
