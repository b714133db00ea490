"""``seacue washout plot``: inspect a washout parameter set (classical, optimal or mpc)."""

from __future__ import annotations

import argparse
import contextlib
import sys

from seacue.cli.common import SubParsers, add_group, print_json
from seacue.errors import SeacueError

__all__ = ["WASHOUT_ALGORITHMS", "WASHOUT_PRESETS", "add_parser"]

#: The washout presets (the keys of seacue.cueing.presets.CLASSICAL_PRESETS, spelt out here so
#: that building the parser does not import numpy).
WASHOUT_PRESETS = ("ship", "ship-classical", "flight")
#: The washout algorithms (seacue.cueing.presets.ALGORITHMS, spelt out for the same reason).
WASHOUT_ALGORITHMS = ("classical", "optimal", "mpc")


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
        description="Writes bode.png (every linear channel, wave band shaded; the classical "
        "washout's channel filters, the optimal washout's whole filter; none for mpc, which "
        "has no frequency response), steps.png (the whole washout's step responses with its "
        "limits) and vestibular.png into DIR.",
    )
    q.add_argument(
        "--params",
        "--config",
        dest="params",
        metavar="FILE",
        help="TOML with a [washout] table (a parameter file or the service config: algorithm, "
        "preset, [washout.classical], [washout.optimal], [washout.mpc])",
    )
    q.add_argument(
        "--algorithm",
        default=None,
        choices=WASHOUT_ALGORITHMS,
        help="washout algorithm (overrides the file's washout.algorithm): classical (default), "
        "optimal, mpc",
    )
    q.add_argument(
        "--preset",
        default=None,
        choices=WASHOUT_PRESETS,
        help="classical preset when no FILE is given (also the mpc's fallback): ship "
        "(default), ship-classical, flight",
    )
    q.add_argument(
        "--rate",
        type=float,
        default=100.0,
        metavar="HZ",
        help="sample rate of the step responses [Hz]",
    )
    q.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="length of each step test [s] (default 60, 20 for mpc)",
    )
    q.add_argument("--out", required=True, metavar="DIR", help="output directory")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.set_defaults(handler=_cmd_washout_plot)


def _cmd_washout_plot(args: argparse.Namespace) -> int:
    from seacue.cueing.choice import make_washout, washout_choice_from_table
    from seacue.cueing.washoutfile import washout_table
    from seacue.tools.cueplots import plot_washout

    if not (1.0 <= args.rate <= 2000.0):
        raise SeacueError(f"--rate must be in [1, 2000] Hz, got {args.rate}")
    if args.duration is not None and not (2.0 <= args.duration <= 3600.0):
        raise SeacueError(f"--duration must be in [2, 3600] s, got {args.duration}")
    table, where, name = washout_table(args.params, args.preset, preset_from="--preset")
    if args.algorithm is not None:
        table = {**table, "algorithm": args.algorithm}
    choice = washout_choice_from_table(table, where)
    if choice.algorithm != "classical":
        name = f"{choice.name}, {name}" if args.params else choice.name
    # A solver library's banner goes to stderr, not into the report on stdout.
    with contextlib.redirect_stdout(sys.stderr):
        washout = make_washout(choice, 1.0 / args.rate)
        res = plot_washout(washout, args.out, name, args.duration)
    res = {"algorithm": choice.algorithm, "name": name, **res}
    if args.json:
        print_json(res)
    else:
        print(f"washout {name}")
        for f in res["files"]:
            print(f"wrote {f}")
        if res["frequency_response"]:
            print(f"  {res['frequency_response']}")
        # Only the channels the set has (the flight set has no attitude channel).
        for ch, axes in res["at_10s_period"].items():
            txt = ", ".join(
                f"{ax} {v['gain']:.2f} / {v['phase_deg']:+.0f} deg" for ax, v in axes.items()
            )
            print(f"  {ch} at a 10 s period: {txt}")
    return 0
