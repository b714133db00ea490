"""``seacue config example|check``: the service configuration tools."""

from __future__ import annotations

import argparse
import sys

from seacue.cli.common import SubParsers, add_group, print_json

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add the ``config`` group to ``sub``."""
    cs = add_group(
        sub,
        "config",
        help="print an example config, or check one",
        description="Service configuration tools.",
    )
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
    from seacue.service.checkreport import check_config_file, unreadable_report

    try:
        check = check_config_file(args.file, args.rig_config)
    except ConfigError as exc:
        if not args.json:
            raise
        print_json(unreadable_report(args.file, exc))
        print(f"seacue config: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print_json(check.as_dict())
    else:
        for f in check.findings:
            print(f"{args.file}: {f}", file=sys.stderr if f.level == "error" else sys.stdout)
        state = "valid" if not check.errors else f"{len(check.errors)} error(s)"
        if check.warnings:
            state += f", {len(check.warnings)} warning(s)"
        cfg = check.config
        print(
            f"{args.file}: {state} ({cfg.source.kind} source at {cfg.rate_hz:g} Hz, "
            f"{cfg.washout_choice.name} washout, {cfg.link.protocol} rig at {cfg.link.url})"
        )
    return 2 if check.errors else 0
