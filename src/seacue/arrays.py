"""Array type aliases shared by the package (one definition, imported everywhere)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["FloatArray"]

#: A float64 numpy array of any shape.
FloatArray = NDArray[np.float64]
