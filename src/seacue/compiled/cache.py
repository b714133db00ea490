"""CasADi Functions compiled to C, with a per-user cache of the shared libraries.

:func:`compile_casadi` generates C for a list of CasADi Functions, compiles it with the system C
compiler (``$CC`` or ``cc``, :data:`CFLAGS`) and loads the result with
``casadi.external``. The library is cached under ``$SEACUE_CACHE_DIR`` (default
``$XDG_CACHE_HOME/seacue/casadi`` or ``~/.cache/seacue/casadi``), named by the SHA-256 of the
generated code, the compiler command and the CPU, so each set of functions is compiled once per
machine.
Without a working compiler it returns None (the caller falls back, and says so).

Used by the ship model (:mod:`seacue.ship.codegen`) and by the compiled forward kinematics
(:mod:`seacue.platform.forward`).
"""

from __future__ import annotations

import hashlib
import logging
import os
import shlex
import shutil
import subprocess
import tempfile
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["CFLAGS", "cache_dir", "compile_casadi", "compiler", "lazy_compiled"]

log = logging.getLogger(__name__)

#: ``-O3 -march=native`` runs the 6-DOF ship model about 1.8 times faster than ``-O2`` here
#: (benchmarks/ship.py); ``-march=native`` ties a library to the CPU, so the CPU is part of
#: the cache key. No ``-ffast-math``: IEEE semantics are kept (the compiled model matches its
#: Python reference to 1e-9 in the tests).
CFLAGS = ("-O3", "-march=native", "-fPIC", "-shared", "-fno-math-errno")


def _cpu_id() -> str:
    """What identifies the CPU for ``-march=native``: the machine and, on Linux, the CPU
    model and feature flags."""
    import platform

    ident = platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as fh:
            for line in fh:
                if line.startswith(("model name", "flags", "Features")):
                    ident += "|" + line.strip()
                if ident.count("|") >= 2:
                    break
    except OSError:
        pass
    return ident


def cache_dir() -> Path:
    """The directory of the compiled libraries (see the module notes)."""
    env = os.environ.get("SEACUE_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "seacue" / "casadi"


def compiler() -> list[str] | None:
    """The C compiler command (``$CC`` or ``cc``), or None if there is none."""
    parts = shlex.split(os.environ.get("CC", "cc"))
    if not parts or shutil.which(parts[0]) is None:
        return None
    return parts


def compile_casadi(
    funcs: Sequence[Any], what: str, slow_hint: str = "", openmp: bool = False
) -> tuple[list[Any], str] | None:
    """Compile ``funcs`` (CasADi Functions) into one cached shared library.

    Parameters
    ----------
    funcs : sequence of casadi.Function
        The functions; their names are the symbols of the library.
    what : str
        What is compiled, for the log messages (e.g. "the ship model").
    slow_hint : str
        Added to the message logged before a compilation that is not cached yet.
    openmp : bool
        Compile with ``-fopenmp`` (for functions with ``map(..., "openmp")``; the number of
        threads is OpenMP's, ``OMP_NUM_THREADS``). A compiler without OpenMP compiles the
        same code serially (the pragmas are ignored), with a warning.

    Returns
    -------
    (list of casadi.Function, str) or None
        The loaded external functions, in the order given, and the library's path; None if no
        compiler is available or the compilation failed (logged).
    """
    import casadi as ca

    cc = compiler()
    if cc is None:
        log.warning("no C compiler found ($CC or cc) for %s", what)
        return None
    with tempfile.TemporaryDirectory() as tmp:
        gen = ca.CodeGenerator("seacue_model.c", {"with_header": False})
        for f in funcs:
            gen.add(f)
        gen.generate(tmp + os.sep)
        src = Path(tmp, "seacue_model.c")
        code = src.read_bytes()
        # -z nodelete: the library (and so libgomp) is never unloaded: libgomp's idle worker
        # threads outlive a dlclose and would crash in unmapped code.
        first = (*CFLAGS, "-fopenmp", "-Wl,-z,nodelete") if openmp else CFLAGS
        key = hashlib.sha256(code + " ".join([*cc, *first, _cpu_id()]).encode()).hexdigest()[:24]
        lib = cache_dir() / f"seacue_{key}.so"
        if not lib.exists():
            log.warning(
                "compiling %s to C (once, then cached in %s%s)",
                what,
                lib.parent,
                f"; {slow_hint}" if slow_hint else "",
            )
            lib.parent.mkdir(parents=True, exist_ok=True)
            out = Path(tmp, "lib.so")
            # A compiler without OpenMP compiles serially; one without -march=native (some
            # cross or older ones) gets the portable flags.
            portable = tuple(f for f in CFLAGS if not f.startswith("-march"))
            for flags in dict.fromkeys((first, CFLAGS, portable)):
                cmd = [*cc, *flags, str(src), "-o", str(out), "-lm"]
                try:
                    subprocess.run(cmd, check=True, capture_output=True, timeout=600)
                    break
                except (OSError, subprocess.SubprocessError) as exc:
                    detail = getattr(exc, "stderr", b"") or b""
                    log.warning(
                        "compiling %s with %s failed (%s %s)",
                        what,
                        " ".join(flags),
                        exc,
                        detail.decode(errors="replace")[:500],
                    )
            else:
                return None
            fd, part = tempfile.mkstemp(dir=lib.parent, suffix=".so.part")
            os.close(fd)
            shutil.copyfile(out, part)
            os.replace(part, lib)
            log.info("compiled %s", lib)
    return [ca.external(f.name(), str(lib)) for f in funcs], str(lib)


_lazy_lock = threading.Lock()
_lazy: dict[str, Any] = {}


def lazy_compiled(name: str, build: Callable[[], Any], what: str) -> Any | None:
    """One CasADi Function, built by ``build()`` and compiled on the first call for ``name``
    (once per process, thread-safe); None, with a logged reason, where it cannot be compiled
    (the caller then uses its Python path)."""
    with _lazy_lock:
        if name not in _lazy:
            try:
                built = compile_casadi([build()], what)
            except Exception as exc:  # any CasADi problem: fall back to Python, say why
                log.warning("compiled %s unavailable: %s", what, exc)
                built = None
            _lazy[name] = None if built is None else built[0][0]
        return _lazy[name]
