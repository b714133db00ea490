"""Compiled model functions: CasADi SX graphs, generated C, a per-user cache of shared libraries.

:func:`build_functions` writes the step of :class:`seacue.ship.dynamics.ShipModel` once as a
CasADi SX graph (with common subexpressions eliminated) and derives from it

- ``step(x, u, p) -> x_next``: one RK4 step (the symbolic Function, with Jacobians for MPC),
- ``chunk(x0, p, U) -> (X, P)``: the step accumulated over ``chunk`` steps with
  ``mapaccum`` (``U`` is ``(nu, chunk)``; the parameters are a pass-through accumulator so
  that they are not repeated per step; ``P`` need not be read),
- ``batch(X0, P, U) -> (X, P)``: the step mapped over ``n_ships`` ships (each with its own
  controls and parameters), accumulated over ``chunk`` steps; compiled, the ships of a step
  are shared among OpenMP threads (``map(n, "openmp")``, ``OMP_NUM_THREADS`` threads: on two
  cores an hour of 100 ships took 0.83-1.04 s against 1.63-1.67 s serially in one
  comparison here, with the same result bit for bit),
- ``motion(x, u, p, lever) -> y``: ``y = (f, omega, euler, position)`` (12,), the specific
  force [m/s^2], angular velocity [rad/s] and Euler angles [rad] at a lever arm (body FRD
  from midship on the waterline) and the world position of that point, from the state and
  its time derivative (:mod:`seacue.ship.bridge`); ``motion_map`` is the same over
  ``chunk`` samples.

Numerical arrays are passed with CasADi's buffer interface (``Function.buffer``), which
reads and writes numpy memory in place: a ``(nu, n)`` CasADi matrix is a C-ordered numpy
array of shape ``(n, nu)``, so time stays on axis 0.

:func:`compile_functions` generates C for these with CasADi, compiles and caches it
(:func:`seacue.compiled.cache.compile_casadi`: the system C compiler, a per-user cache keyed by the
code's hash, so each model is compiled once per machine). Without a working compiler the
symbolic Functions run in CasADi's virtual machine and a warning is logged.

References
----------
J. A. E. Andersson, J. Gillis, G. Horn, J. B. Rawlings, M. Diehl, "CasADi: a software
framework for nonlinear optimization and optimal control", *Math. Prog. Comp.* 11 (2019) 1-36
(SX graphs, ``mapaccum``, ``map``, C code generation, ``external``).
"""

from __future__ import annotations

import contextlib
import io
import logging
import sys
from dataclasses import dataclass
from typing import Any

from seacue.compiled.cache import cache_dir, compile_casadi
from seacue.compiled.ops import CASADI_OPS
from seacue.ship.bridge import specific_force_at
from seacue.ship.dynamics import ShipModel

__all__ = ["ModelFunctions", "build_functions", "cache_dir", "compile_functions"]

log = logging.getLogger(__name__)


@dataclass
class ModelFunctions:
    """The CasADi Functions of one model (compiled or symbolic).

    Attributes
    ----------
    step, chunk, motion, motion_map, batch : casadi.Function
        See the module notes; ``batch`` is ``None`` unless ``n_ships`` was given.
    chunk_size : int
        Steps per ``chunk`` call.
    compiled : bool
        True when the functions come from the compiled library.
    symbolic_step : casadi.Function
        The SX step (for Jacobians), also when ``compiled`` is True.
    library : str or None
        Path of the shared library.
    """

    step: Any
    chunk: Any
    motion: Any
    motion_map: Any
    batch: Any
    chunk_size: int
    n_ships: int
    compiled: bool
    symbolic_step: Any
    library: str | None = None


def _map(f: Any, n: int, parallel: str) -> Any:
    """``f.map(n, parallel)``, without CasADi's warning that its own virtual machine was built
    without OpenMP (it concerns CasADi's evaluation, not the generated C, which has the
    pragmas); anything else CasADi writes is passed on."""
    buf = io.StringIO()
    with contextlib.redirect_stderr(buf):
        mapped = f.map(n, parallel)
    rest = [ln for ln in buf.getvalue().splitlines() if "WITH_OPENMP" not in ln]
    if rest:
        sys.stderr.write("\n".join(rest) + "\n")
    return mapped


def build_functions(
    model: ShipModel, dt: float, chunk: int = 600, n_ships: int = 0, parallel: str = "serial"
) -> ModelFunctions:
    """The symbolic (SX) Functions of ``model`` at step ``dt`` [s] (see module notes);
    ``parallel`` is the batch's map over ships (``"serial"`` or ``"openmp"``)."""
    import casadi as ca

    ops = CASADI_OPS
    nx, nu, npar = model.nx, model.nu, model.config.n_params
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", nu)
    p = ca.SX.sym("p", npar)
    nxt = ca.cse(ca.vertcat(*model.step(x, u, p, dt, ops)))
    step = ca.Function("seacue_step", [x, u, p], [nxt], ["x", "u", "p"], ["x_next"])
    # The parameters ride along as a second accumulator, so that they are not repeated
    # per step in the chunked functions (their stacked copy is an output nobody reads).
    aug = ca.Function("seacue_step_aug", [x, p, u], [nxt, p])
    acc = aug.mapaccum("seacue_chunk", chunk, [0, 1], [0, 1])
    lever = ca.SX.sym("lever", 3)
    outs = specific_force_at(model, x, u, p, lever)
    motion = ca.Function(
        "seacue_motion",
        [x, u, p, lever],
        [ca.cse(ca.vertcat(*outs))],
        ["x", "u", "p", "lever"],
        ["y"],
    )
    motion_map = motion.map("seacue_motion_map", "serial", chunk, [2, 3], [])
    batch = None
    if n_ships > 0:
        mapped = _map(aug, n_ships, parallel if n_ships > 1 else "serial")
        batch = mapped.mapaccum("seacue_batch", chunk, [0, 1], [0, 1])
    return ModelFunctions(
        step=step,
        chunk=acc,
        motion=motion,
        motion_map=motion_map,
        batch=batch,
        chunk_size=chunk,
        n_ships=n_ships,
        compiled=False,
        symbolic_step=step,
    )


def compile_functions(
    model: ShipModel, dt: float, chunk: int = 600, n_ships: int = 0
) -> ModelFunctions:
    """Compiled (or, without a C compiler, symbolic) Functions of ``model`` (module notes)."""
    omp = n_ships > 1
    sym = build_functions(model, dt, chunk, n_ships, "openmp" if omp else "serial")
    funcs = [sym.step, sym.chunk, sym.motion, sym.motion_map]
    if sym.batch is not None:
        funcs.append(sym.batch)
    built = compile_casadi(funcs, "the ship model", "once per model and step; 10-30 s", openmp=omp)
    if built is None:
        log.warning("the ship model runs in CasADi's virtual machine (slower)")
        return build_functions(model, dt, chunk, n_ships) if omp else sym
    ext, lib = built
    return ModelFunctions(
        step=ext[0],
        chunk=ext[1],
        motion=ext[2],
        motion_map=ext[3],
        batch=ext[4] if len(ext) > 4 else None,
        chunk_size=chunk,
        n_ships=n_ships,
        compiled=True,
        symbolic_step=sym.step,
        library=lib,
    )
