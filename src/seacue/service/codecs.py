"""The rig codec of a service configuration (``link.protocol``)."""

from __future__ import annotations

from typing import Any

from seacue.link.codec import RigCodec
from seacue.service.config import ServiceConfig

__all__ = ["make_codec"]


def make_codec(cfg: ServiceConfig) -> RigCodec:
    """The codec of ``cfg.link.protocol`` (:func:`seacue.link.registry.open_codec`)."""
    from seacue.link.registry import open_codec, rig_protocol

    spec = rig_protocol(cfg.link.protocol, "link.protocol")
    key = _native_key(cfg).get("key") if spec.keyed else None
    return open_codec(spec.name, cfg.geometry, moog=cfg.moog, template=cfg.template, key=key)


def _native_key(cfg: ServiceConfig) -> dict[str, Any]:
    """``key=`` for the native codec when ``link.key_file`` is set (protocol v2)."""
    if not cfg.link.key_file:
        return {}
    from seacue.wire import load_key

    return {"key": load_key(cfg.link.key_file, "link.key_file")}
