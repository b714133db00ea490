"""``seacue mock-rig``: a simulated 6-actuator rig (native, Moog 6DOF2000E or template)."""

from __future__ import annotations

import argparse

from seacue.cli.common import SubParsers, print_json
from seacue.errors import SeacueError

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add ``mock-rig`` to ``sub``."""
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
        # The registry's names, written out so that building the parser loads no codec
        # (tests/test_cli.py checks that they are the same).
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
    from seacue.rigsim.config import listen_address, mock_rig_params, moog_with, template_with
    from seacue.rigsim.server import serve
    from seacue.service.rigfile import load_rig_config
    from seacue.wire import load_key

    key = load_key(args.key_file, "--key-file") if args.key_file else None
    cfg = load_rig_config(args.config)
    host, port = listen_address(cfg.link_url, args.host, args.port, args.serial)
    protocol = args.protocol or cfg.protocol or "native"
    for option, path in (("--telemetry", args.telemetry), ("--port-file", args.port_file)):
        if path is not None:
            _check_writable(path, option)
    params = mock_rig_params(
        cfg.mock_rig,
        timeout_s=args.timeout,
        ramp_speed=args.ramp_speed,
        where="--timeout, --ramp-speed or [mock_rig] of --config",
    )
    template = template_with(
        cfg.template,
        frame=args.template,
        bits=args.bits,
        encoding=args.encoding,
        start=args.start,
        stop=args.stop,
    )
    moog = moog_with(cfg.moog, mode=args.moog_mode, heave_sign=args.heave_sign)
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
        print_json(res)
    return 0
