"""Any washout of the common contract in the OMCT chain (:mod:`seacue.tools.omct`).

The chain runs the classical washout of its setup's parameters unless the setup carries a
washout factory, a callable ``dt -> washout`` returning an object with the washout contract
(``reset``, ``step``, ``run(f, omega, euler)`` from the reset state, as
:class:`~seacue.cueing.optimal.OptimalWashout` or the model-predictive washout). Such a washout
runs its whole input series with ``run``. The fit needs to know how long the washout's
transient lasts (:func:`~seacue.tools.omct.settle_time` over its poles); :func:`washout_poles`
gives the poles:

- :class:`~seacue.cueing.classical.ClassicalWashout`: the poles of its channel filters;
- :class:`~seacue.cueing.optimal.OptimalWashout`: the eigenvalues of each channel's closed
  loop ``A_cl`` (its filter, continuous time);
- any other washout: its ``poles`` attribute (a sequence of continuous poles [rad/s], or a
  method returning one) where it has one; otherwise the poles of the vestibular models of
  :mod:`seacue.vestibular.models` (their defaults), the slowest dynamics a perception-based
  washout carries in its model (the canal's adaptation, ``1 / tau_a = 1/30`` rad/s) -- an
  assumption, logged, since the washout's own closed loop is not known here.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np

from seacue.arrays import FloatArray
from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.optimal import OptimalWashout
from seacue.vestibular.models import CanalModel, OtolithModel

__all__ = ["WashoutFactory", "washout_poles", "washout_series"]

log = logging.getLogger(__name__)

#: A callable building a washout of the common contract for a sample time [s].
WashoutFactory = Callable[[float], Any]


def washout_poles(washout: Any) -> list[complex]:
    """The continuous poles [rad/s] that bound ``washout``'s transient (module notes)."""
    if isinstance(washout, ClassicalWashout):
        return [p for fs in washout.channel_filters().values() for f in fs for p in f.poles]
    if isinstance(washout, OptimalWashout):
        return [complex(p) for d in washout.designs.values() for p in np.linalg.eigvals(d.a_cl)]
    poles = getattr(washout, "poles", None)
    if callable(poles):
        poles = poles()
    if poles is not None:
        return [complex(p) for p in poles]
    log.info(
        "omct: %s gives no poles; the transient is bounded by the vestibular models' poles",
        type(washout).__name__,
    )
    return [complex(p) for m in (OtolithModel(), CanalModel()) for f in m.filters for p in f.poles]


def washout_series(washout: Any, f: FloatArray, w: FloatArray, e: FloatArray) -> FloatArray:
    """The poses (n, 6) [m, rad] of ``washout.run`` over the series (from its reset state)."""
    return np.asarray(washout.run(f, w, e), dtype=np.float64)
