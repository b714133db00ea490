"""The washout a ``[washout]`` table selects: :class:`WashoutChoice` and :func:`make_washout`.

A ``[washout]`` table selects the algorithm and the classical preset, and may override any
parameter of each algorithm in its own sub-table::

    [washout]
    algorithm = "classical"     # "classical" (default), "optimal" or "mpc"
    preset = "ship"             # the classical set: "ship" (default), "ship-classical", "flight"

    [washout.classical]         # any ClassicalParams field, over the preset
    tilt_rate_limit_deg = 2.5

    [washout.optimal]           # any OptimalParams field, over its defaults
    accel_weight = 0.2

    [washout.mpc]               # any MPCParams field, over its defaults
    horizon_s = 2.0
    preview = true              # the service asks its source for a wave preview

Every sub-table is read and checked whatever the algorithm (a typo in a table not selected is
still an error), so that switching ``algorithm`` never meets a bad table late. The classical
set (preset and ``[washout.classical]``) is also the model-predictive washout's fallback
(:class:`~seacue.cueing.mpc.MPCWashout` ``fallback=``).

:func:`washout_choice_from_table` reads the table into a :class:`WashoutChoice`;
:func:`make_washout` builds the washout it selects. All three have the common contract
(``reset()``, ``step(f, omega, euler=None)``, ``run(f, omega, euler=None)``; the
model-predictive one also takes ``preview=`` and says so with ``uses_preview = True``).
The classical presets and the classical part of the table alone are in
:mod:`seacue.cueing.presets` (which the model-predictive washout itself reads for its
fallback, so it cannot import this module).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from seacue.cueing.classical import ClassicalWashout
from seacue.cueing.mpc import MPCParams, MPCWashout
from seacue.cueing.optimal import OptimalParams, OptimalWashout
from seacue.cueing.params import SHIP_ATTITUDE, ClassicalParams
from seacue.cueing.presets import check_algorithm, classical_params_from_table, preset_name
from seacue.errors import ConfigError, SeacueError

__all__ = [
    "AnyWashout",
    "WashoutChoice",
    "make_washout",
    "washout_choice_from_table",
    "washout_from_table",
]

#: Any washout :func:`make_washout` builds (the compiled classical step has the same face).
AnyWashout = ClassicalWashout | OptimalWashout | MPCWashout


@dataclass(frozen=True)
class WashoutChoice:
    """The washout a ``[washout]`` table selects, with the parameters of every algorithm.

    Parameters
    ----------
    algorithm : str
        ``"classical"``, ``"optimal"`` or ``"mpc"``.
    classical : ClassicalParams
        The classical set (the preset with ``[washout.classical]`` over it); also the
        model-predictive washout's fallback.
    optimal : OptimalParams
        ``[washout.optimal]`` over the defaults.
    mpc : MPCParams
        ``[washout.mpc]`` over the defaults.
    preset : str
        The name of the classical preset the set started from (for titles and reports).
    """

    algorithm: str = "classical"
    classical: ClassicalParams = SHIP_ATTITUDE
    optimal: OptimalParams = field(default_factory=OptimalParams)
    mpc: MPCParams = field(default_factory=MPCParams)
    preset: str = "ship"

    def __post_init__(self) -> None:
        check_algorithm(self.algorithm, "washout")

    @property
    def params(self) -> ClassicalParams | OptimalParams | MPCParams:
        """The parameters of the selected algorithm."""
        if self.algorithm == "optimal":
            return self.optimal
        if self.algorithm == "mpc":
            return self.mpc
        return self.classical

    @property
    def name(self) -> str:
        """A short name: ``"classical ship"``, ``"optimal"``, ``"mpc (fallback ship)"``."""
        if self.algorithm == "classical":
            return f"classical {self.preset}"
        if self.algorithm == "mpc":
            return f"mpc (fallback {self.preset})"
        return self.algorithm


def _sub_table(table: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    sub = table.get(key, {})
    if not isinstance(sub, dict):
        raise ConfigError(f"{where}.{key} must be a table")
    return sub


def washout_choice_from_table(table: dict[str, Any], where: str = "washout") -> WashoutChoice:
    """The :class:`WashoutChoice` of a ``[washout]`` table (module notes); ``where`` prefixes
    the errors (``"FILE: washout"``).

    Raises
    ------
    ConfigError
        On an unknown key of the table (listing the valid ones), an ``algorithm`` or
        ``preset`` not known (listing the valid ones), or a bad or unknown key in a sub-table
        (naming ``washout.classical``, ``washout.optimal`` or ``washout.mpc`` and the key).
    """
    classical = classical_params_from_table(table, where)  # checks the table's own keys
    algorithm = check_algorithm(table.get("algorithm", "classical"), where)
    name = preset_name(table, where)
    try:
        optimal = OptimalParams.from_dict(_sub_table(table, "optimal", where))
    except (SeacueError, TypeError) as exc:
        raise ConfigError(f"{where}.optimal: {exc}") from None
    try:
        mpc = MPCParams.from_dict(_sub_table(table, "mpc", where))
    except (SeacueError, TypeError) as exc:
        raise ConfigError(f"{where}.mpc: {exc}") from None
    return WashoutChoice(algorithm, classical, optimal, mpc, name)


def make_washout(
    choice: WashoutChoice, dt: float, geometry: Any = None, compiled: bool = False
) -> Any:
    """The washout ``choice`` selects, at sample time ``dt`` [s].

    Parameters
    ----------
    choice : WashoutChoice
    dt : float
        Sample time [s].
    geometry : StewartGeometry, optional
        The rig whose actuator lengths the model-predictive washout constrains (default:
        ``StewartGeometry.default()``); the other washouts know nothing of the rig.
    compiled : bool
        For the classical washout: its compiled step where a C compiler is available
        (:func:`seacue.cueing.compiled.compiled_washout`), else the Python class.

    Returns
    -------
    ClassicalWashout, CompiledWashout, OptimalWashout or MPCWashout
    """
    if choice.algorithm == "optimal":
        return OptimalWashout(choice.optimal, dt)
    if choice.algorithm == "mpc":
        return MPCWashout(choice.mpc, dt, geometry=geometry, fallback=choice.classical)
    washout = ClassicalWashout(choice.classical, dt)
    if compiled:
        from seacue.cueing.compiled import compiled_washout

        return compiled_washout(washout) or washout
    return washout


def washout_from_table(
    table: dict[str, Any], dt: float, where: str = "washout", geometry: Any = None
) -> Any:
    """The washout a ``[washout]`` table selects at sample time ``dt`` [s]
    (:func:`make_washout` of :func:`washout_choice_from_table`)."""
    return make_washout(washout_choice_from_table(table, where), dt, geometry)
