"""``seacue rig info|jog``: inspect a rig geometry, and move one DOF or actuator to
commission a rig."""

from __future__ import annotations

import argparse
import math
from typing import Any

from seacue.cli.common import SubParsers, add_group, preflight, print_json, status_line

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add the ``rig`` group to ``sub``."""
    rs = add_group(
        sub,
        "rig",
        help="inspect a rig geometry",
        description="Rig tools. 'rig info' prints the home lengths, stroke, limits, the "
        "largest single-DOF excursions and the Jacobian's condition number at neutral.",
    )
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
    if not preflight(cfg):
        return 2

    res = run_jog(cfg, status=status_line, cycles=args.cycles, period_s=args.period_s, **kw)
    if args.json:
        print_json(res)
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
        print_json(res)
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
        unit = "m"
        if name in res["excursions_deg"]:  # the rotations, shown in degrees
            (neg, pos), unit = res["excursions_deg"][name], "deg"
        print(f"{name:<8}{neg:>10.4f} {unit:<3}{pos:>8.4f} {unit}")
    return 0
