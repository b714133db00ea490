"""``seacue config check`` as a library call: read a service config (and optionally the rig's
own file), run every check of :mod:`seacue.service.checks` and give the result as one
JSON-ready report.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from seacue.service.checks import Finding, check_config
from seacue.service.config import ServiceConfig, load_config
from seacue.service.rigfile import load_rig_config

__all__ = ["ConfigCheck", "check_config_file", "unreadable_report"]


@dataclass(frozen=True)
class ConfigCheck:
    """The checks of one service config file.

    Parameters
    ----------
    file : str
        The service config, as named by the user.
    config : ServiceConfig
        What it parsed to.
    findings : list of Finding
        Every finding, in the order the checks made them.
    rig_config : str or None
        The rig's own file compared with it, if any.
    """

    file: str
    config: ServiceConfig
    findings: list[Finding]
    rig_config: str | None = None

    @property
    def errors(self) -> list[Finding]:
        """The findings of level ``"error"``."""
        return [f for f in self.findings if f.level == "error"]

    @property
    def warnings(self) -> list[Finding]:
        """The other findings (warnings)."""
        return [f for f in self.findings if f.level != "error"]

    def as_dict(self) -> dict[str, Any]:
        """The JSON report: ``file``, ``valid``, the config's rate, source, washout algorithm
        (``washout_algorithm``; ``washout``: its name, with the classical preset), washout
        attitude channel (of the classical set), protocol, rig URL, stroke [m] and telemetry
        file, ``rig_config``, and the ``errors`` and ``warnings`` (each ``{"level", "keys",
        "message"}``)."""
        cfg = self.config
        return {
            "file": self.file,
            "valid": not self.errors,
            "rate_hz": cfg.rate_hz,
            "source": cfg.source.kind,
            "washout_algorithm": cfg.washout_algorithm,
            "washout": cfg.washout_choice.name,
            "washout_attitude_channel": cfg.washout.attitude_channel,
            "protocol": cfg.link.protocol,
            "rig_url": cfg.link.url,
            "stroke_m": list(cfg.geometry.stroke),
            "telemetry": cfg.telemetry.file,
            "rig_config": self.rig_config,
            "errors": [f.as_dict() for f in self.errors],
            "warnings": [f.as_dict() for f in self.warnings],
        }


def check_config_file(path: str | Path, rig_config: str | Path | None = None) -> ConfigCheck:
    """Read the service config ``path`` (and the rig file ``rig_config``) and run every check.

    Raises
    ------
    ConfigError
        When either file cannot be read or parsed (the checks need a parsed config).
    """
    cfg = load_config(path)
    rig = load_rig_config(rig_config) if rig_config else None
    found = check_config(cfg, rig, str(rig_config))
    return ConfigCheck(str(path), cfg, found, None if rig_config is None else str(rig_config))


def unreadable_report(path: str | Path, error: Exception) -> dict[str, Any]:
    """The JSON report of a config that could not be read or parsed (``error`` says why)."""
    return {
        "file": str(path),
        "valid": False,
        "errors": [{"level": "error", "keys": [], "message": str(error)}],
        "warnings": [],
    }
