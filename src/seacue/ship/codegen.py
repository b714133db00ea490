"""Compiled model functions: CasADi SX graphs, generated C, a per-user cache of shared libraries.

:func:`build_functions` writes the step of :class:`seacue.ship.dynamics.ShipModel` once as a
CasADi SX graph (with common subexpressions eliminated) and derives from it

- ``derive(s, dt) -> k``: the run constants ``k = [s; dt; h]`` of a ship and a step: the
  ship vector ``s`` (:func:`seacue.ship.shipvector.ship_vector`), the step ``dt`` [s] and
  every subexpression ``h`` of the model that depends on them alone (CasADi's
  ``extract_parametric``: products of coefficients, ``rate * dt`` ...), computed once per
  run instead of once per step,
- ``step(x, u, p, k) -> x_next``: one RK4 step with the run constants ``k``,
- ``chunk(x0, q, U) -> X``: the step over ``chunk`` steps, one after the other (``U`` is
  ``(nu, chunk)``; ``q = [p; k]``, the parameters and the run constants, is read in place
  by every step),
- ``batch(X0, Q, U) -> X``: the step mapped over ``n_ships`` ships (each with its own
  controls and ``q``), stepped over ``chunk`` steps; compiled, the ships of a step
  are shared among OpenMP threads (``map(n, "openmp")``, ``OMP_NUM_THREADS`` threads: on two
  cores an hour of 100 ships took 0.83-1.04 s against 1.63-1.67 s serially in one
  comparison here, with the same result bit for bit),
- ``motion(x, u, p, k, lever) -> y``: ``y = (f, omega, euler, position)`` (12,), the specific
  force [m/s^2], angular velocity [rad/s] and Euler angles [rad] at a lever arm (body FRD
  from midship on the waterline) and the world position of that point, from the state and
  its time derivative (:mod:`seacue.ship.bridge`); ``motion_map`` is the same over
  ``chunk`` samples,
- ``symbolic_step(x, u, [p; s], dt) -> x_next``: the step as the model writes it, with the
  full parameters (:meth:`ShipModel.full_params`) and the step as inputs (SX, with
  Jacobians for MPC; not compiled).

The step ``dt`` and the ship are inputs, not constants of the code: one library serves
every rate (a service at 73 Hz loads the library a 100 Hz run compiled) and every ship of the
same structure (the ship vector holds the MMG, roll, seakeeping and wind coefficients and the
values derived from them in numpy, such as the inverse mass matrix), so each model structure
(:attr:`ModelConfig.key`, chunk, batch size) compiles once per machine.

Numerical arrays are passed with CasADi's buffer interface (``Function.buffer``), which
reads and writes numpy memory in place: a ``(nu, n)`` CasADi matrix is a C-ordered numpy
array of shape ``(n, nu)``, so time stays on axis 0.

:func:`compile_functions` generates C for these with CasADi, compiles and caches it
(:func:`seacue.compiled.cache.load_or_compile`: the system C compiler, a per-user cache named
by the model's structure and a digest of the source files that write the graph, so
a cached model loads without building the graph, and each is compiled once per machine).
Without a working compiler the symbolic Functions run in CasADi's virtual machine and a
warning is logged.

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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from seacue.compiled.cache import cache_dir, load_or_compile, source_digest
from seacue.compiled.ops import CASADI_OPS
from seacue.ship.bridge import specific_force_at
from seacue.ship.dynamics import ShipModel

__all__ = ["ModelFunctions", "build_functions", "cache_dir", "compile_functions", "model_key"]

log = logging.getLogger(__name__)

_PKG = Path(__file__).resolve().parents[1]
#: The source files whose code writes the graph (the ship package and the core modules it
#: imports); their digest is part of the cache key, so an edit recompiles. A test checks the
#: list covers every module that importing this one loads.
GRAPH_SOURCES = (
    *sorted((_PKG / "ship").rglob("*.py")),
    *sorted((_PKG / "compiled").glob("*.py")),
    *(_PKG / f for f in ("__init__.py", "_moved.py", "arrays.py", "config.py", "errors.py")),
    _PKG / "frames.py",
    _PKG / "motion.py",
)

#: Measured on two shared cores: the 6-DOF model with wind and the 64-component sea (0.7 MB
#: of C) compiled in 22-59 s depending on the load, the 3-DOF model (0.1 MB) in 1.4 s.
COMPILE_HINT = "expected 2-60 s (the 6-DOF model with a 64-component sea: 20-60 s)"


@dataclass
class ModelFunctions:
    """The CasADi Functions of one model (compiled or symbolic).

    Attributes
    ----------
    step, chunk, motion, motion_map, batch, derive : casadi.Function
        See the module notes; ``batch`` is ``None`` unless ``n_ships`` was given.
    chunk_size : int
        Steps per ``chunk`` call.
    compiled : bool
        True when the functions come from the compiled library.
    symbolic_step : casadi.Function
        The SX step ``(x, u, [p; s], dt)`` (for Jacobians), also when ``compiled`` is True.
    library : str or None
        Path of the shared library.
    """

    step: Any
    chunk: Any
    motion: Any
    motion_map: Any
    batch: Any
    derive: Any
    chunk_size: int
    n_ships: int
    compiled: bool
    symbolic_step: Any = field(repr=False)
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


FUNCTION_NAMES = (
    "seacue_step",
    "seacue_chunk",
    "seacue_motion",
    "seacue_motion_map",
    "seacue_derive",
)


def model_key(model: ShipModel, chunk: int, n_ships: int) -> str:
    """What fixes the generated code of ``model``: structure, sizes, graph source (not the
    ship: its coefficients are a run-time input)."""
    return "|".join(
        [
            "ship",
            model.config.key,
            f"chunk{chunk}",
            f"ships{n_ships}",
            f"shipvec{model.n_ship}",
            source_digest(GRAPH_SOURCES),
        ]
    )


def _named(f: Any, name: str) -> Any:
    """``f`` under the name ``name``: CasADi names a ``mapaccum`` over a count that it splits
    into nested accumulations (100 = 10 x 10) after the inner function, and the compile cache
    finds a library's functions by name."""
    import casadi as ca

    if f.name() == name:
        return f
    ins = [ca.MX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(f.n_in())]
    return ca.Function(name, ins, f.call(ins), f.name_in(), f.name_out())


def _accumulate(f: Any, n: int, name: str) -> Any:
    """``F(x0, q, U) -> X``: ``X[:, j] = f(X[:, j - 1], q, U[:, j])`` over ``n`` steps
    (``X[:, -1] = x0``), the calls of ``f`` written out one after the other.

    CasADi's ``mapaccum`` would need ``q`` (the parameters and the run constants, the same
    in every step) as a second accumulator, copied from step to step; written out, every
    call reads the one input ``q`` in place.
    """
    import casadi as ca

    x0 = ca.MX.sym("x0", f.sparsity_in(0))
    q = ca.MX.sym("q", f.sparsity_in(1))
    width = f.size2_in(2)
    uu = ca.MX.sym("U", f.size1_in(2), width * n)
    xk = x0
    xs = []
    for j in range(n):
        xk = f(xk, q, uu[:, j * width : (j + 1) * width])
        xs.append(xk)
    return ca.Function(name, [x0, q, uu], [ca.horzcat(*xs)], ["x0", "q", "U"], ["X"])


def build_functions(
    model: ShipModel, chunk: int = 600, n_ships: int = 0, parallel: str = "serial"
) -> ModelFunctions:
    """The symbolic (SX) Functions of ``model`` (see module notes); ``parallel`` is the
    batch's map over ships (``"serial"`` or ``"openmp"``)."""
    import casadi as ca

    ops = CASADI_OPS
    nx, nu, npar, ns = model.nx, model.nu, model.config.n_params, model.n_ship
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", nu)
    p = ca.SX.sym("p", npar)
    s = ca.SX.sym("s", ns)
    pf = ca.vertcat(p, s)  # the full parameters [p; s] the model formulas read
    dt: Any = ca.SX.sym("dt")  # the step is a symbol: ShipModel.step is written over ops
    nxt = ca.cse(ca.vertcat(*model.step(x, u, pf, dt, ops)))
    sym_step = ca.Function(
        "seacue_symbolic_step", [x, u, pf, dt], [nxt], ["x", "u", "p", "dt"], ["x_next"]
    )
    lever = ca.SX.sym("lever", 3)
    y = ca.cse(ca.vertcat(*specific_force_at(model, x, u, pf, lever)))
    # What depends on the ship and the step alone is computed once per run, not per step:
    # the run constants k = [the entries of s and dt the step reads directly; h(s, dt)]
    # (CasADi's extract_parametric). They ride along with the parameters in every step of a
    # chunk, so the entries nothing reads are left out.
    sd = ca.vertcat(s, dt)
    both, hsym, hexpr = ca.extract_parametric(ca.vertcat(nxt, y), sd)
    read = [e for e in ca.vertsplit(sd) if ca.depends_on(both, e)]
    k = ca.vertcat(*read, *hsym)
    derive = ca.Function("seacue_derive", [s, dt], [ca.vertcat(*read, *hexpr)], ["s", "dt"], ["k"])
    nxt_k, y_k = both[:nx], both[nx:]
    step = ca.Function("seacue_step", [x, u, p, k], [nxt_k], ["x", "u", "p", "k"], ["x_next"])
    q = ca.vertcat(p, k)  # SX: a stack of symbols is a valid Function input
    aug = ca.Function("seacue_step_q", [x, q, u], [nxt_k])
    acc = _accumulate(aug, chunk, "seacue_chunk")
    motion = ca.Function(
        "seacue_motion", [x, u, p, k, lever], [y_k], ["x", "u", "p", "k", "lever"], ["y"]
    )
    motion_map = _named(
        motion.map("seacue_motion_map", "serial", chunk, [2, 3, 4], []), "seacue_motion_map"
    )
    batch = None
    if n_ships > 0:
        mapped = _map(aug, n_ships, parallel if n_ships > 1 else "serial")
        batch = _accumulate(mapped, chunk, "seacue_batch")
    return ModelFunctions(
        step=step,
        chunk=acc,
        motion=motion,
        motion_map=motion_map,
        batch=batch,
        derive=derive,
        chunk_size=chunk,
        n_ships=n_ships,
        compiled=False,
        symbolic_step=sym_step,
    )


def compile_functions(model: ShipModel, chunk: int = 600, n_ships: int = 0) -> ModelFunctions:
    """Compiled (or, without a C compiler, symbolic) Functions of ``model`` (module notes).

    A cached library is loaded without building the graph; the symbolic step (for
    Jacobians) is then built on first use of :attr:`ModelFunctions.symbolic_step`.
    """
    omp = n_ships > 1
    names = [*FUNCTION_NAMES, "seacue_batch"] if n_ships > 0 else list(FUNCTION_NAMES)
    built_sym: list[ModelFunctions] = []

    def build() -> list[Any]:
        sym = build_functions(model, chunk, n_ships, "openmp" if omp else "serial")
        built_sym.append(sym)
        funcs = [sym.step, sym.chunk, sym.motion, sym.motion_map, sym.derive]
        return funcs if sym.batch is None else [*funcs, sym.batch]

    built = load_or_compile(
        model_key(model, chunk, n_ships), names, build, "the ship model", COMPILE_HINT, openmp=omp
    )
    if built is None:
        log.warning("the ship model runs in CasADi's virtual machine (slower)")
        if built_sym and not omp:
            return built_sym[0]
        return build_functions(model, chunk, n_ships)
    ext, lib = built
    return ModelFunctions(
        step=ext[0],
        chunk=ext[1],
        motion=ext[2],
        motion_map=ext[3],
        derive=ext[4],
        batch=ext[5] if len(ext) > 5 else None,
        chunk_size=chunk,
        n_ships=n_ships,
        compiled=True,
        symbolic_step=_LazyStep(model, chunk, built_sym[0].symbolic_step if built_sym else None),
        library=lib,
    )


class _LazyStep:
    """The symbolic step, built (about a second for the 6-DOF model) when first used: a
    cached library is loaded without it."""

    def __init__(self, model: ShipModel, chunk: int, step: Any = None) -> None:
        self._model = model
        self._chunk = chunk
        self._step = step

    def _get(self) -> Any:
        if self._step is None:
            self._step = build_functions(self._model, self._chunk).symbolic_step
        return self._step

    def __getattr__(self, name: str) -> Any:
        return getattr(self._get(), name)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self._get()(*args, **kwargs)
