"""``seacue washout plot``: inspect a washout parameter set."""

from __future__ import annotations

import argparse

from seacue.cli.common import SubParsers, add_group, print_json
from seacue.errors import SeacueError

__all__ = ["WASHOUT_PRESETS", "add_parser"]

#: The washout presets (the keys of seacue.cueing.presets.CLASSICAL_PRESETS, spelt out here so
#: that building the parser does not import numpy).
WASHOUT_PRESETS = ("ship", "ship-classical", "flight")


def add_parser(sub: SubParsers) -> None:
    """Add the ``washout`` group to ``sub``."""
    wsub = add_group(
        sub,
        "washout",
        help="inspect washout algorithms (plots)",
        description="Inspect a washout parameter set.",
    )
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


def _cmd_washout_plot(args: argparse.Namespace) -> int:
    from seacue.cueing.presets import washout_from_table
    from seacue.cueing.washoutfile import washout_table
    from seacue.tools.cueplots import plot_washout

    if not (1.0 <= args.rate <= 2000.0):
        raise SeacueError(f"--rate must be in [1, 2000] Hz, got {args.rate}")
    table, where, name = washout_table(args.params, args.preset, preset_from="--preset")
    res = plot_washout(washout_from_table(table, 1.0 / args.rate, where), args.out, name)
    if args.json:
        print_json(res)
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
