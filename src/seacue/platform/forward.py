"""Forward kinematics compiled to C: a fixed number of Newton steps in one call.

The same Newton iteration as :func:`seacue.platform.kinematics.forward_kinematics` (lengths
``l_i(q) = || [x, y, z - h] + R(q) p_i - b_i ||``, step ``dq = J^-1 (l(q) - L)`` with the
analytic Jacobian), written once as a CasADi SX graph with ``STEPS`` steps unrolled, the rig's
joints and home height as inputs (one library serves every geometry), compiled to C and cached
(:func:`seacue.compiled.cache.compile_casadi`). A call returns the pose and its largest length
residual; :func:`forward_kinematics` accepts it when the residual is below the tolerance and
otherwise goes on with the Python iteration from there, so the result is the same solution to
the same tolerance, only faster when the start is close (a warm start).

If no C compiler is available the compiled path is not used.
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.compiled.buffers import view
from seacue.compiled.cache import lazy_compiled
from seacue.compiled.ops import CASADI_OPS
from seacue.platform.legs import leg_lengths

__all__ = ["STEPS", "CompiledFK", "compiled_fk", "sx_lengths"]

log = logging.getLogger(__name__)

#: Newton steps per compiled call: from a warm start at 100 Hz (length errors of 1e-3 m) two
#: steps reach 1e-12 m; the third is margin.
STEPS = 3


def sx_lengths(q: Any, base: Any, plat: Any, h: Any) -> Any:
    """The actuator lengths (6,) of pose ``q`` as a CasADi expression (the formula of
    :func:`seacue.platform.kinematics.inverse_kinematics`; joints as (3, 6) columns)."""
    import casadi as ca

    def rows(j: Any) -> list[list[Any]]:
        return [[j[k, i] for k in range(3)] for i in range(6)]

    pose = [q[k] for k in range(6)]
    return ca.vertcat(*leg_lengths(pose, rows(base), rows(plat), h, CASADI_OPS))


def _build() -> Any:
    import casadi as ca

    lengths = ca.SX.sym("lengths", 6)
    guess = ca.SX.sym("guess", 6)
    base = ca.SX.sym("base", 3, 6)
    plat = ca.SX.sym("plat", 3, 6)
    h = ca.SX.sym("h")

    qs = ca.SX.sym("q", 6)
    ell = sx_lengths(qs, base, plat, h)
    f_ik = ca.Function("seacue_fk_ik", [qs, base, plat, h], [ell, ca.jacobian(ell, qs)])
    q = guess
    for _ in range(STEPS):
        ell_q, jac = f_ik(q, base, plat, h)
        q = q - ca.solve(jac, ell_q - lengths)
    residual = ca.mmax(ca.fabs(sx_lengths(q, base, plat, h) - lengths))
    return ca.Function(
        "seacue_fk_newton",
        [lengths, guess, base, plat, h],
        [ca.cse(q), ca.cse(residual)],
        ["lengths", "guess", "base", "plat", "h"],
        ["pose", "residual"],
    )


class CompiledFK:
    """The compiled Newton steps bound to one geometry, with preallocated buffers."""

    def __init__(self, function: Any, geometry: Any) -> None:
        self._lengths = np.zeros(6)
        self._guess = np.zeros(6)
        # CasADi matrices are column-major: a (3, 6) input is the C-ordered (6, 3) array.
        self._base = np.ascontiguousarray(geometry.base_joints, dtype=np.float64)
        self._plat = np.ascontiguousarray(geometry.platform_joints, dtype=np.float64)
        self._h = np.array([geometry.home_height])
        self._pose = np.zeros(6)
        self._res = np.zeros(1)
        self._buf, self._eval = function.buffer()
        for i, a in enumerate((self._lengths, self._guess, self._base, self._plat, self._h)):
            self._buf.set_arg(i, view(a))
        self._buf.set_res(0, view(self._pose))
        self._buf.set_res(1, view(self._res))

    def __call__(self, lengths: FloatArray, guess: FloatArray) -> tuple[FloatArray, float]:
        """``STEPS`` Newton steps from ``guess``: the pose (a new array) and its residual [m]."""
        self._lengths[:] = lengths
        self._guess[:] = guess
        self._eval()
        return self._pose.copy(), float(self._res[0])


def compiled_fk(geometry: Any) -> CompiledFK | None:
    """The compiled Newton steps for ``geometry`` (None where no compiler is available).

    The library is built on first use (a second or two, once per machine); a geometry's
    bound instance is cached on the geometry object.
    """
    bound = getattr(geometry, "_compiled_fk", None)
    if bound is not None:
        return bound if isinstance(bound, CompiledFK) else None
    fn = lazy_compiled("fk", _build, "the forward kinematics")
    inst = CompiledFK(fn, geometry) if fn is not None else None
    object.__setattr__(geometry, "_compiled_fk", False if inst is None else inst)
    return inst
