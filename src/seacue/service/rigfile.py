"""Reading a rig's configuration file, and the figures ``seacue rig info`` prints.

A rig file is TOML with up to four tables, each optional:

- ``[rig]``: the Stewart geometry (:meth:`StewartGeometry.from_dict`);
- ``[mock_rig]``: the mock rig's behaviour (:class:`~seacue.rigsim.actuators.MockRigParams`);
- ``[moog]``: the Moog 6DOF2000E mapping (:meth:`MoogConfig.from_dict`);
- ``[template]``: a template output (:meth:`TemplateConfig.from_dict`).

Unknown tables and keys are errors that name them and list the valid ones. The tables are read
by :func:`seacue.service.config.parse_rig_tables` (this module imports the service config,
never the other way round).

The service config (``seacue run --config``) holds the same four tables, so one file serves
``seacue run``, ``seacue rig info`` and ``seacue mock-rig``: a file with any of the service's
other tables (``[service]``, ``[source]``, ``[link]`` ...) is validated whole, as ``seacue
run`` would, and its rig tables are taken from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from seacue.config import check_keys, load_toml
from seacue.link.moog import MoogConfig
from seacue.link.template import TemplateConfig
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import condition_number
from seacue.platform.workspace import Workspace
from seacue.rigsim.actuators import MockRigParams
from seacue.service.config import RIG_TABLES, TABLES, parse_config, parse_rig_tables

__all__ = ["RigConfig", "load_rig_config", "rig_info"]


@dataclass(frozen=True)
class RigConfig:
    """The parsed tables (defaults where a table is absent); from a service config also its
    ``link.protocol`` and ``link.url`` (None for a rig file)."""

    geometry: StewartGeometry = field(default_factory=StewartGeometry.default)
    mock_rig: dict[str, Any] = field(default_factory=dict)
    moog: MoogConfig = field(default_factory=MoogConfig)
    template: TemplateConfig = field(default_factory=TemplateConfig)
    protocol: str | None = None
    link_url: str | None = None

    def __post_init__(self) -> None:
        check_keys(self.mock_rig, MockRigParams.__dataclass_fields__, "mock_rig")
        MockRigParams(**self.mock_rig)  # checked, naming mock_rig.KEY


def load_rig_config(path: str | Path | None) -> RigConfig:
    """Read ``path`` (None: every default): a rig file, or a service config (validated whole
    by :func:`seacue.service.config.parse_config`, its rig tables taken from it).

    Raises
    ------
    ConfigError
        Naming the file, table and key of anything wrong.
    """
    if path is None:
        return RigConfig()
    doc = load_toml(path)
    if set(doc) - set(RIG_TABLES):
        check_keys(doc, TABLES, str(path))
        cfg = parse_config(doc, str(path))
        return RigConfig(
            cfg.geometry,
            dict(cfg.mock_rig),
            cfg.moog,
            cfg.template,
            cfg.link.protocol,
            cfg.link.url,
        )
    return RigConfig(**parse_rig_tables(doc, str(path)))


def rig_info(geometry: StewartGeometry) -> dict[str, Any]:
    """Home lengths, stroke, limits, single-DOF excursions and the condition number at neutral.

    Returns
    -------
    dict
        ``home_lengths_m``, ``stroke_m``, ``park_length_m``, ``max_velocity_m_s``,
        ``max_acceleration_m_s2``, ``condition_number_home``, ``excursions``
        (``{dof: [negative, positive]}`` in m or rad) and ``excursions_deg`` (the rotations
        in degrees).
    """
    exc = Workspace(geometry).excursions()
    return {
        "home_lengths_m": geometry.home_lengths.tolist(),
        "stroke_m": list(geometry.stroke),
        "park_length_m": float(geometry.park_lengths[0]),
        "max_velocity_m_s": geometry.max_velocity,
        "max_acceleration_m_s2": geometry.max_acceleration,
        "condition_number_home": condition_number(geometry, np.zeros(6)),
        "excursions": {k: list(v) for k, v in exc.items()},
        "excursions_deg": {
            k: [math.degrees(v[0]), math.degrees(v[1])]
            for k, v in exc.items()
            if k in ("roll", "pitch", "yaw")
        },
    }
