"""``seacue demo``: the whole chain in real time against a mock rig on loopback."""

from __future__ import annotations

import argparse

from seacue.cli.common import SubParsers, print_json

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add ``demo`` to ``sub``."""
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
        print_json(res)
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
