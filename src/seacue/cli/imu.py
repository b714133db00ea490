"""``seacue imu info``: what an IMU log file holds."""

from __future__ import annotations

import argparse
from typing import Any

from seacue.cli.common import SubParsers, add_group, print_json
from seacue.errors import SeacueError

__all__ = ["add_parser"]


def add_parser(sub: SubParsers) -> None:
    """Add the ``imu`` group to ``sub``."""
    isub = add_group(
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
        print_json(res)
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
