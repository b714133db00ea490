"""The ``ops`` backends: one formula, written once, evaluated as plain Python or as CasADi.

A model function takes an ``ops`` namespace and calls ``ops.sin``, ``ops.sqrt``,
``ops.if_else`` ... instead of ``math`` or ``casadi``. With :data:`MATH_OPS` it runs on Python
floats (the readable reference, and the fallback without a C compiler); with
:data:`CASADI_OPS` the same call builds a CasADi SX graph, from which
:mod:`seacue.compiled.cache` generates and compiles C. The compiled code and the reference
therefore evaluate the same equations, and the tests compare them to rounding.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

__all__ = ["CASADI_OPS", "MATH_OPS"]


def _math_if_else(c: Any, a: Any, b: Any) -> Any:
    return a if c else b


#: Plain-Python operations (for the reference model).
MATH_OPS = SimpleNamespace(
    sqrt=math.sqrt,
    exp=math.exp,
    sin=math.sin,
    cos=math.cos,
    tan=math.tan,
    asin=math.asin,
    tanh=math.tanh,
    floor=math.floor,
    atan2=math.atan2,
    fabs=abs,
    fmax=max,
    fmin=min,
    if_else=_math_if_else,
)


def _casadi_ops() -> SimpleNamespace:
    import casadi as ca

    return SimpleNamespace(
        sqrt=ca.sqrt,
        exp=ca.exp,
        sin=ca.sin,
        cos=ca.cos,
        tan=ca.tan,
        asin=ca.asin,
        tanh=ca.tanh,
        floor=ca.floor,
        atan2=ca.atan2,
        fabs=ca.fabs,
        fmax=ca.fmax,
        fmin=ca.fmin,
        if_else=ca.if_else,
    )


class _LazyOps:
    """CasADi operations, imported on first use (no import-time side effects)."""

    _ops: SimpleNamespace | None = None

    def __getattr__(self, name: str) -> Any:
        if _LazyOps._ops is None:
            _LazyOps._ops = _casadi_ops()
        return getattr(_LazyOps._ops, name)


#: CasADi operations (for the symbolic model).
CASADI_OPS: Any = _LazyOps()
