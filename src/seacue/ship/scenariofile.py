"""A ship scenario by name or from a file: a built-in scenario
(:data:`seacue.ship.simulation.SCENARIOS`) or a TOML file with a ``[scenario]`` table (the
fields of :class:`~seacue.ship.simulation.Scenario`)."""

from __future__ import annotations

from pathlib import Path

from seacue.config import check_keys, load_toml
from seacue.ship.simulation import Scenario, scenario_preset

__all__ = ["load_scenario", "read_scenario_file"]


def read_scenario_file(path: str | Path) -> Scenario:
    """The ``[scenario]`` table of the TOML file ``path`` (no table: every default).

    Raises
    ------
    ConfigError
        A table other than ``[scenario]``, or a bad key or value in it (naming the file).
    """
    doc = load_toml(path)
    check_keys(doc, ("scenario",), str(path))
    return Scenario.from_dict(doc.get("scenario", {}), f"{path}: scenario")


def load_scenario(name_or_path: str | Path) -> Scenario:
    """A ``.toml`` file (:func:`read_scenario_file`), else the built-in scenario of that name.

    Raises
    ------
    ConfigError
        An unknown scenario name (listing the valid ones) or a bad file.
    """
    if Path(name_or_path).suffix == ".toml":
        return read_scenario_file(name_or_path)
    return scenario_preset(str(name_or_path))
