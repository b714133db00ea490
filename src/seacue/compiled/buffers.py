"""Numpy arrays as the fixed input and output buffers of a compiled CasADi Function."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["view"]


def view(a: np.ndarray[Any, Any]) -> memoryview:
    """A memoryview of the contiguous float64 array ``a`` (for ``buffer().set_arg`` and
    ``set_res``: CasADi reads and writes the array's memory in place)."""
    return memoryview(a)  # type: ignore[arg-type]  # an ndarray is a buffer; numpy's stubs omit it
