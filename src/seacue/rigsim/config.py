"""How a mock rig is set up: its tables (``[mock_rig]``, ``[moog]``, ``[template]``, as read by
:func:`seacue.service.rigfile.load_rig_config`) merged with the options of ``seacue
mock-rig``, an option given winning over its table."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from seacue.errors import ConfigError, SeacueError
from seacue.link.moog import MoogConfig
from seacue.link.template import TemplateConfig
from seacue.link.transport import parse_url
from seacue.rigsim.actuators import MockRigParams

__all__ = [
    "DEFAULT_HOST",
    "DEFAULT_PORT",
    "listen_address",
    "mock_rig_params",
    "moog_with",
    "template_with",
]

#: Where a mock rig listens by default (where the example service config sends).
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 7701


def listen_address(
    link_url: str | None = None,
    host: str | None = None,
    port: int | None = None,
    serial_url: str | None = None,
) -> tuple[str, int]:
    """The UDP address a mock rig listens on.

    Parameters
    ----------
    link_url : str, optional
        The service's ``link.url`` (when the rig reads the service config): a ``udp://``
        URL gives the default host and port.
    host, port : optional
        Given explicitly; each wins over the default (port 0: any free port).
    serial_url : str, optional
        The rig listens on a serial port: ``link_url`` is not looked at.

    Returns
    -------
    (str, int)
        Host and port (defaults :data:`DEFAULT_HOST`, :data:`DEFAULT_PORT`).
    """
    default_host, default_port = DEFAULT_HOST, DEFAULT_PORT
    if link_url is not None and serial_url is None:
        spec = parse_url(link_url)
        if spec["kind"] == "udp":
            default_host, default_port = spec["remote"]
    return (
        host if host is not None else default_host,
        port if port is not None else default_port,
    )


def mock_rig_params(
    table: Mapping[str, Any],
    timeout_s: float | None = None,
    ramp_speed: float | None = None,
    where: str = "timeout_s, ramp_speed or [mock_rig]",
) -> MockRigParams:
    """:class:`MockRigParams` from a ``[mock_rig]`` table, ``timeout_s`` [s] and
    ``ramp_speed`` [m/s] overriding it when given.

    Raises
    ------
    ConfigError
        A value out of range, with ``where`` (where the values came from) appended.
    """
    values = dict(table)
    if timeout_s is not None:
        values["timeout_s"] = timeout_s
    if ramp_speed is not None:
        values["ramp_speed"] = ramp_speed
    try:
        return MockRigParams(**values)
    except SeacueError as exc:
        raise ConfigError(f"{exc} ({where})") from None


def template_with(
    template: TemplateConfig,
    frame: str | None = None,
    bits: int | None = None,
    encoding: str | None = None,
    start: str | None = None,
    stop: str | None = None,
) -> TemplateConfig:
    """``template`` with the given fields replaced: ``frame`` (the format string), ``bits``,
    ``encoding`` (``"binary"`` or ``"decimal"``), ``start`` and ``stop`` strings."""
    changes: dict[str, Any] = {
        k: v
        for k, v in (("format", frame), ("bits", bits), ("start", start), ("stop", stop))
        if v is not None
    }
    if encoding is not None:
        changes["binary"] = encoding == "binary"
    return dataclasses.replace(template, **changes) if changes else template


def moog_with(
    moog: MoogConfig, mode: str | None = None, heave_sign: float | None = None
) -> MoogConfig:
    """``moog`` with ``mode`` (``"dof"`` or ``"length"``) and ``heave_sign`` (+1 or -1)
    replaced when given."""
    changes: dict[str, Any] = {}
    if mode is not None:
        changes["mode"] = mode
    if heave_sign is not None:
        changes["heave_sign"] = heave_sign
    return dataclasses.replace(moog, **changes) if changes else moog
