"""CasADi Functions compiled to C, with a per-user cache of the shared libraries.

:func:`compile_casadi` generates C for a list of CasADi Functions, compiles it with the system C
compiler (``$CC`` or ``cc``, :data:`CFLAGS`) and loads the result with
``casadi.external``. The library is cached under ``$SEACUE_CACHE_DIR`` (default
``$XDG_CACHE_HOME/seacue/casadi`` or ``~/.cache/seacue/casadi``), named by the SHA-256 of the
generated code, the compiler command and the CPU, so each set of functions is compiled once per
machine.
Without a working compiler it returns None (the caller falls back, and says so).

:func:`load_or_compile` is the same cache for a caller that can name its functions' structure
without building them: the library is named by that key, so a cached one loads in
milliseconds, without building the CasADi graph (seconds for the ship model) or generating
its code. The key must change whenever the generated code would: the caller puts the model
structure and a hash of the source files that write the graph in it
(:func:`source_digest`), and the CasADi version is added here.

A compilation is announced once, at INFO, with its expected duration: the size of the
generated C times this machine's last compile time per megabyte (kept in
``compile_times.json`` in the cache), else the caller's estimate.

Used by the ship model (:mod:`seacue.ship.codegen`), the washout step
(:mod:`seacue.cueing.compiled`), the limit step (:mod:`seacue.platform.compiled`) and the
forward kinematics (:mod:`seacue.platform.forward`).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import shlex
import shutil
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "CFLAGS",
    "cache_dir",
    "compile_casadi",
    "compiler",
    "lazy_compiled",
    "load_or_compile",
    "source_digest",
]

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
        Added to the message logged before a compilation that is not cached yet (the
        expected duration where this machine has not compiled ``what`` before).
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
        src = _generate(funcs, tmp)
        first = _first_flags(openmp)
        code = src.read_bytes()
        key = hashlib.sha256(code + " ".join([*cc, *first, _cpu_id()]).encode()).hexdigest()[:24]
        lib = cache_dir() / f"seacue_{key}.so"
        if not lib.exists() and not _build(cc, first, src, lib, tmp, what, slow_hint):
            return None
    return [ca.external(f.name(), str(lib)) for f in funcs], str(lib)


def load_or_compile(
    key: str,
    names: Sequence[str],
    build: Callable[[], Sequence[Any]],
    what: str,
    slow_hint: str = "",
    openmp: bool = False,
) -> tuple[list[Any], str] | None:
    """The library of the functions ``names``, named by ``key``; built and compiled only if absent.

    Parameters
    ----------
    key : str
        What determines the generated code: the model structure and the digest of the
        source that writes it (see the module notes). The CasADi version, the compiler
        command and flags and the CPU are added here.
    names : sequence of str
        The functions' names (the library's symbols), in the order returned.
    build : callable
        Returns the CasADi Functions (with these names, in this order); called only when the
        library is not cached.
    what, slow_hint, openmp
        As for :func:`compile_casadi`.

    Returns
    -------
    (list of casadi.Function, str) or None
        As for :func:`compile_casadi`.
    """
    import casadi as ca

    cc = compiler()
    if cc is None:
        log.warning("no C compiler found ($CC or cc) for %s", what)
        return None
    first = _first_flags(openmp)
    ident = "|".join([key, str(ca.CasadiMeta.version()), *cc, *first, _cpu_id()])
    lib = cache_dir() / f"seacue_k{hashlib.sha256(ident.encode()).hexdigest()[:24]}.so"
    if lib.exists():
        try:
            return [ca.external(n, str(lib)) for n in names], str(lib)
        except RuntimeError as exc:  # a damaged or foreign file: compile it again
            log.warning("cached library %s unusable (%s); compiling again", lib, exc)
    funcs = build()
    if [f.name() for f in funcs] != list(names):
        raise ValueError(f"built functions {[f.name() for f in funcs]}, expected {list(names)}")
    with tempfile.TemporaryDirectory() as tmp:
        src = _generate(funcs, tmp)
        if not _build(cc, first, src, lib, tmp, what, slow_hint):
            return None
    return [ca.external(n, str(lib)) for n in names], str(lib)


def source_digest(files: Iterable[str | os.PathLike[str]]) -> str:
    """SHA-256 (hex, 24 digits) of the contents of ``files``, in the order given."""
    h = hashlib.sha256()
    for f in files:
        data = Path(f).read_bytes()
        h.update(f"{len(data)}:".encode())
        h.update(data)
    return h.hexdigest()[:24]


def _first_flags(openmp: bool) -> tuple[str, ...]:
    # -z nodelete: the library (and so libgomp) is never unloaded: libgomp's idle worker
    # threads outlive a dlclose and would crash in unmapped code.
    return (*CFLAGS, "-fopenmp", "-Wl,-z,nodelete") if openmp else CFLAGS


def _generate(funcs: Sequence[Any], tmp: str) -> Path:
    """C source of ``funcs`` in ``tmp``."""
    import casadi as ca

    gen = ca.CodeGenerator("seacue_model.c", {"with_header": False})
    for f in funcs:
        gen.add(f)
    gen.generate(tmp + os.sep)
    return Path(tmp, "seacue_model.c")


_TIMES = "compile_times.json"


def _seconds_per_mb() -> float | None:
    """This machine's last compile time per megabyte of generated C [s/MB], if known."""
    try:
        v = float(json.loads((cache_dir() / _TIMES).read_text())["seconds_per_mb"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return v if v > 0.0 else None


def _remember(seconds_per_mb: float) -> None:
    path = cache_dir() / _TIMES
    try:
        fd, part = tempfile.mkstemp(dir=path.parent, suffix=".json.part")
        with os.fdopen(fd, "w") as fh:
            json.dump({"seconds_per_mb": round(seconds_per_mb, 2)}, fh)
        os.replace(part, path)
    except OSError as exc:
        log.debug("compile time not saved: %s", exc)


def _build(
    cc: list[str],
    first: tuple[str, ...],
    src: Path,
    lib: Path,
    tmp: str,
    what: str,
    slow_hint: str,
) -> bool:
    """Compile ``src`` into ``lib`` (atomically); False, logged, if every flag set failed.

    Says once, at INFO, that the compilation starts and how long it should take: the size of
    the code times this machine's last compile time per megabyte, else ``slow_hint``."""
    mb = src.stat().st_size / 1e6
    rate = _seconds_per_mb()
    if rate is not None:
        expect = f"expected about {max(1.0, rate * mb):.0f} s (from this machine's last one)"
    else:
        expect = slow_hint or "expected a few seconds to a minute"
    log.info(
        "compiling %s to C (%.0f kB), once per machine and model structure; %s; cached in %s",
        what,
        1000.0 * mb,
        expect,
        lib.parent,
    )
    t0 = time.perf_counter()
    lib.parent.mkdir(parents=True, exist_ok=True)
    out = Path(tmp, "lib.so")
    # A compiler without OpenMP compiles serially; one without -march=native (some cross or
    # older ones) gets the portable flags.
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
        return False
    fd, part = tempfile.mkstemp(dir=lib.parent, suffix=".so.part")
    os.close(fd)
    shutil.copyfile(out, part)
    os.replace(part, lib)
    seconds = time.perf_counter() - t0
    if mb > 0.05:  # small libraries are dominated by the compiler's start-up
        _remember(seconds / mb)
    log.info("compiled %s in %.1f s: %s", what, seconds, lib)
    return True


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
