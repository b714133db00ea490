"""``python -m seacue.service.recover FILE.parquet``: convert the Arrow stream of a Parquet
telemetry run that was cut (``FILE.parquet.arrows``, see :mod:`seacue.service.telemetry`) to
``FILE.parquet``."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from seacue.errors import SeacueError
from seacue.service.telemetry import recover_parquet

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Convert; exit status 0, or 2 with a message naming the file."""
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 1 or args[0].startswith("-"):
        print("usage: python -m seacue.service.recover FILE.parquet", file=sys.stderr)
        return 2
    try:
        n = recover_parquet(args[0])
    except (SeacueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args[0]}: {n} rows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
