"""Startup benchmark: how long ``seacue run`` takes to send its first datagram to the rig.

Prints one JSON object:

- ``warm``: the time from starting ``python -m seacue run --rig udp://127.0.0.1:PORT`` (the
  built-in ship source at the default rate, the compile cache warm: one untimed run first) to
  the first datagram received on PORT, over ``--runs`` runs (each run is a new process);
- ``unseen_rate``: the same for one run at a rate given in a configuration file
  (``[service] rate_hz``, default 73 Hz), with the normal compile cache: it shows whether a
  rate the cache has not seen compiles again;
- ``import_runner``: the time to import ``seacue.service.runner`` in a new interpreter, over
  ``--runs`` runs, and which design-time libraries (python-control, matplotlib,
  scipy.signal) that import loads (none should).

Everything stays on 127.0.0.1; a run that sends nothing within ``--timeout`` seconds is
stopped and reported as ``null``. The children compile their bytecode once into a temporary
``PYTHONPYCACHEPREFIX`` (also where ``PYTHONDONTWRITEBYTECODE`` is set), as an installed
package has its ``.pyc`` files: without them each start compiles seacue's sources again
(about 0.6 s here). The machine may be shared: read the medians.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Any

DESIGN_LIBRARIES = ("control", "matplotlib", "scipy.signal")


def first_datagram(extra: list[str], timeout: float, env: dict[str, str]) -> float | None:
    """Seconds from starting ``seacue run`` to its first datagram, or None on timeout."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        sock.settimeout(timeout)
        port = sock.getsockname()[1]
        cmd = [sys.executable, "-m", "seacue", "run", "--rig", f"udp://127.0.0.1:{port}"]
        cmd += ["--duration", "2", "--no-keys", *extra]
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        try:
            sock.recvfrom(4096)
            return time.perf_counter() - t0
        except TimeoutError:
            return None
        finally:
            proc.kill()
            proc.wait()


def import_runner(env: dict[str, str]) -> tuple[float, list[str]]:
    """Import time of ``seacue.service.runner`` in a new interpreter [s], and which of
    :data:`DESIGN_LIBRARIES` it loaded."""
    code = (
        "import sys, time, json; t = time.perf_counter(); import seacue.service.runner; "
        "dt = time.perf_counter() - t; "
        f"print(json.dumps([dt, [m for m in {DESIGN_LIBRARIES!r} if m in sys.modules]]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
        env=env,
    )
    dt, loaded = json.loads(out.stdout)
    return float(dt), list(loaded)


def _summary(values: list[float | None]) -> dict[str, Any]:
    ok = [v for v in values if v is not None]
    return {
        "runs_s": [None if v is None else round(v, 3) for v in values],
        "median_s": round(statistics.median(ok), 3) if ok else None,
        "min_s": round(min(ok), 3) if ok else None,
        "max_s": round(max(ok), 3) if ok else None,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="timed warm runs (default 5)")
    ap.add_argument("--unseen-rate", type=float, default=73.0, help="rate of the unseen run [Hz]")
    ap.add_argument("--timeout", type=float, default=60.0, help="per run [s] (default 60)")
    args = ap.parse_args(argv)
    if not 1 <= args.runs <= 50:
        ap.error("--runs must be 1-50")

    with tempfile.TemporaryDirectory() as tmp:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPYCACHEPREFIX"] = os.path.join(tmp, "pycache")
        # The first run fills the bytecode cache and, if empty, the compile cache.
        warmup = first_datagram([], args.timeout, env)
        warm = [first_datagram([], args.timeout, env) for _ in range(args.runs)]
        cfg = os.path.join(tmp, "unseen.toml")
        with open(cfg, "w", encoding="utf-8") as fh:
            fh.write(f"[service]\nrate_hz = {args.unseen_rate!r}\n")
        unseen = first_datagram(["--config", cfg], args.timeout, env)
        imports = [import_runner(env) for _ in range(args.runs)]
    result = {
        "warm": {"warmup_s": None if warmup is None else round(warmup, 3), **_summary(warm)},
        "unseen_rate": {
            "rate_hz": args.unseen_rate,
            "first_datagram_s": None if unseen is None else round(unseen, 3),
        },
        "import_runner": {
            **_summary([t for t, _ in imports]),
            "design_libraries_loaded": sorted({m for _, loaded in imports for m in loaded}),
        },
        "python": sys.version.split()[0],
        "cpu_count": os.cpu_count(),
    }
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
