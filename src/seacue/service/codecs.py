"""The rig codec of a service configuration (``link.protocol``)."""

from __future__ import annotations

from typing import Any

from seacue.errors import ConfigError
from seacue.link.codec import RigCodec
from seacue.service.config import ServiceConfig

__all__ = ["make_codec"]


def make_codec(cfg: ServiceConfig) -> RigCodec:
    """The codec of ``cfg.link.protocol``."""
    g = cfg.geometry
    if cfg.link.protocol == "native":
        from seacue.link.native import NativeCodec

        # No geometry: forward kinematics of every feedback would cost ~50 us per tick; the
        # stroke still guards every command on the wire.
        return NativeCodec(None, stroke=g.stroke, **_native_key(cfg))
    if cfg.link.protocol == "moog":
        from seacue.link.moog import MoogCodec

        return MoogCodec(cfg.moog, g)
    if cfg.link.protocol == "template":
        from seacue.link.template import TemplateCodec

        return TemplateCodec(cfg.template, g.stroke, geometry=g)
    raise ConfigError(f"link.protocol: unknown protocol {cfg.link.protocol!r}")


def _native_key(cfg: ServiceConfig) -> dict[str, Any]:
    """``key=`` for the native codec when ``link.key_file`` is set (protocol v2)."""
    if not cfg.link.key_file:
        return {}
    from seacue.wire import load_key

    return {"key": load_key(cfg.link.key_file, "link.key_file")}
