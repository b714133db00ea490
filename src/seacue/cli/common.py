"""What every command module of ``seacue`` shares: the handler type, command groups, JSON on
stdout, status lines on stderr, logging set-up and the pre-run config checks.

Nothing here imports numpy or the models: building the parser must stay cheap.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from seacue.service.config import ServiceConfig

__all__ = [
    "Handler",
    "SubParsers",
    "add_group",
    "preflight",
    "print_json",
    "setup_logging",
    "single_threaded_blas",
    "status_line",
]

log = logging.getLogger("seacue")

#: A subcommand's handler: the parsed arguments in, the exit status out.
Handler = Callable[[argparse.Namespace], int]

#: What ``ArgumentParser.add_subparsers`` returns (each command module adds its parsers here).
SubParsers = argparse._SubParsersAction  # argparse gives this class no public name

#: Thread pools of the linear-algebra libraries. seacue's per-tick work uses tiny matrices, for
#: which extra BLAS threads only spin and compete with the real-time loop (and, on a 2-core
#: machine, with the rig process); one thread each unless the user set otherwise. This only
#: takes effect before numpy is first imported, i.e. when ``seacue`` runs as a command.
SINGLE_THREADED = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def single_threaded_blas() -> None:
    """Ask for one BLAS/OpenMP thread each (:data:`SINGLE_THREADED`) unless the user set them."""
    for var in SINGLE_THREADED:
        os.environ.setdefault(var, "1")


def setup_logging(verbose: int) -> None:
    """Log to stderr: warnings, ``-v`` info, ``-vv`` (or more) debug."""
    level = (logging.WARNING, logging.INFO, logging.DEBUG)[min(verbose, 2)]
    logging.basicConfig(
        level=level, format="%(asctime)s %(levelname)s %(name)s: %(message)s", stream=sys.stderr
    )


def _help_of(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def add_group(sub: SubParsers, name: str, **kw: Any) -> SubParsers:
    """A command group (``seacue NAME ACTION``) that prints its help and exits 2 when no action
    is given; returns the group's sub-parsers (``dest`` is ``NAME_command``).

    Every group of ``seacue`` is built with this, so they all behave alike.
    """
    p = sub.add_parser(name, **kw)
    p.set_defaults(handler=lambda args: _help_of(p))
    return p.add_subparsers(dest=f"{name}_command", metavar="ACTION")


def print_json(obj: Any) -> None:
    """``obj`` as one indented JSON object on stdout (numpy scalars and arrays allowed)."""
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    # numpy is only looked at when something is not plain JSON, and only if it is loaded.
    np = sys.modules.get("numpy")
    if np is not None:
        if isinstance(o, np.generic):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def status_line(line: str) -> None:
    """A status line on stderr (flushed: a person watches it)."""
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def preflight(cfg: ServiceConfig) -> bool:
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
