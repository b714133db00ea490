"""The function behind ``seacue ocean plot``: synthesise a sea state on an FFT patch, write its
elevation map and report the patch's figures as a JSON-ready dict."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from seacue.ship.waves.ocean import OceanSurface
from seacue.tools.oceanplots import plot_ocean

__all__ = ["ocean_plot_report"]


def ocean_plot_report(
    hs: float,
    tp: float,
    out: str | Path,
    *,
    gamma: float = 3.3,
    heading_deg: float = 0.0,
    spreading_s: float = 10.0,
    n: int = 256,
    size: float = 2000.0,
    depth: float = math.inf,
    seed: int = 0,
    time_s: float = 0.0,
) -> dict[str, Any]:
    """Write a PNG of the elevation of a JONSWAP sea at ``time_s`` [s] to ``out``.

    Parameters
    ----------
    hs, tp : float
        Significant height [m] and peak period [s] asked for.
    out : str or Path
        PNG file to write.
    gamma, heading_deg, spreading_s, n, size, depth, seed
        As :meth:`OceanSurface.from_sea_state` (heading the waves travel toward [deg],
        patch side [m], depth [m]).
    time_s : float
        Time of the map [s].

    Returns
    -------
    dict
        ``out``, ``hs_m``, ``tp_s`` (what was asked) and :func:`~seacue.tools.oceanplots.
        ocean_summary` of the patch (``hs_field_m``, ``hs_spectrum_on_grid_m``, ...).
    """
    ocean = OceanSurface.from_sea_state(
        hs,
        tp,
        gamma=gamma,
        heading_deg=heading_deg,
        spreading_s=spreading_s,
        n=n,
        size=size,
        depth=depth,
        seed=seed,
    )
    res: dict[str, Any] = {"out": str(out), "hs_m": hs, "tp_s": tp}
    res.update(plot_ocean(ocean, time_s, out, heading_deg=heading_deg))
    return res
