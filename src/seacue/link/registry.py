"""The rig protocols by name, and :func:`open_codec`, the one place a name becomes a codec.

A protocol is added here and nowhere else: its codec module (the interface is
:class:`~seacue.link.codec.RigCodec`), one :class:`RigProtocol` entry in :data:`REGISTRY`, and
the mock rig that speaks it (:mod:`seacue.rigsim.server` keys its mock rigs by these names).
:data:`PROTOCOLS` is the tuple of names the configuration and the command line accept.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from seacue.errors import ConfigError
from seacue.link.codec import RigCodec
from seacue.link.moog import MoogCodec, MoogConfig
from seacue.link.native import FEEDBACK_MAGIC, NativeStreamDecoder
from seacue.link.nativecodec import NativeCodec
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.platform.geometry import StewartGeometry

__all__ = [
    "PROTOCOLS",
    "REGISTRY",
    "RigProtocol",
    "open_codec",
    "open_feedback_framer",
    "rig_protocol",
]


@dataclass(frozen=True)
class RigProtocol:
    """One rig protocol: its name, what it supports, and how its codec is opened.

    Attributes
    ----------
    name : str
        The name in ``link.protocol`` and ``--protocol``.
    summary : str
        One line for help texts.
    keyed : bool
        True if the protocol takes a shared key (native v2, HMAC-SHA256).
    serial : bool
        True if it can run over a serial line as well as UDP.
    opener : callable
        ``opener(geometry, moog, template, key, pose_feedback) -> RigCodec``
        (see :func:`open_codec`).
    framer : callable or None
        ``framer(key)``: the splitter of the rig's feedback on a byte stream (a serial line);
        None where the protocol has no feedback or no serial link.
    """

    name: str
    summary: str
    keyed: bool
    serial: bool
    opener: Callable[[StewartGeometry, MoogConfig, TemplateConfig, bytes | None, bool], RigCodec]
    framer: Callable[[bytes | None], NativeStreamDecoder] | None = None


def _native(
    geometry: StewartGeometry,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
    pose_feedback: bool,
) -> RigCodec:
    # Without pose_feedback no geometry: forward kinematics of every feedback would cost
    # ~50 us per tick; the stroke still guards every command on the wire.
    return NativeCodec(geometry if pose_feedback else None, stroke=geometry.stroke, key=key)


def _moog(
    geometry: StewartGeometry,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
    pose_feedback: bool,
) -> RigCodec:
    return MoogCodec(moog, geometry)


def _template(
    geometry: StewartGeometry,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
    pose_feedback: bool,
) -> RigCodec:
    return TemplateCodec(template, geometry.stroke, geometry=geometry)


def _native_framer(key: bytes | None) -> NativeStreamDecoder:
    return NativeStreamDecoder(FEEDBACK_MAGIC, key)


#: The protocols, by name, in the order help texts list them.
REGISTRY: dict[str, RigProtocol] = {
    p.name: p
    for p in (
        RigProtocol(
            "native",
            "seacue native v1 (CRC-32) or v2 (HMAC-SHA256 with a key)",
            keyed=True,
            serial=True,
            opener=_native,
            framer=_native_framer,
        ),
        RigProtocol("moog", "Moog 6DOF2000E interface", keyed=False, serial=False, opener=_moog),
        RigProtocol(
            "template",
            "user-defined frames, no feedback",
            keyed=False,
            serial=True,
            opener=_template,
        ),
    )
}

#: The protocol names (``link.protocol``, ``seacue mock-rig --protocol``).
PROTOCOLS: tuple[str, ...] = tuple(REGISTRY)


def rig_protocol(name: str, what: str | None = None) -> RigProtocol:
    """The :class:`RigProtocol` called ``name``.

    Raises
    ------
    ConfigError
        For an unknown name (the message lists the valid names, after ``what``, the setting,
        where given).
    """
    spec = REGISTRY.get(name)
    if spec is None:
        where = f"{what}: " if what else ""
        raise ConfigError(f"{where}unknown protocol {name!r}; valid: {', '.join(PROTOCOLS)}")
    return spec


def open_codec(
    protocol: str,
    geometry: StewartGeometry,
    *,
    moog: MoogConfig | None = None,
    template: TemplateConfig | None = None,
    key: bytes | None = None,
    pose_feedback: bool = False,
) -> RigCodec:
    """The codec of ``protocol`` for the rig ``geometry``.

    Parameters
    ----------
    protocol : str
        A name of :data:`PROTOCOLS`.
    geometry : StewartGeometry
        The rig (its stroke guards every command; Moog and template also map poses with it).
    moog, template : MoogConfig, TemplateConfig, optional
        The options of those protocols (default: their defaults).
    key : bytes, optional
        The shared key of a keyed protocol (native: v2 with it, v1 without).
    pose_feedback : bool
        Native: also solve the pose of every feedback by forward kinematics (about 50 us per
        status, so the real-time service leaves it off; the other protocols carry their pose).

    Raises
    ------
    ConfigError
        For an unknown protocol, or a key for a protocol that takes none.
    """
    spec = rig_protocol(protocol)
    if key is not None and not spec.keyed:
        raise ConfigError(f"the {protocol} protocol takes no key (a key is for native v2 only)")
    return spec.opener(
        geometry, moog or MoogConfig(), template or TemplateConfig(), key, pose_feedback
    )


def open_feedback_framer(protocol: str, key: bytes | None = None) -> NativeStreamDecoder | None:
    """The splitter of ``protocol``'s feedback when it arrives as a byte stream (a serial line),
    or None where the protocol needs none (no feedback, or UDP only).

    ``key`` is the shared key of a keyed protocol, as for :func:`open_codec`.
    """
    framer = rig_protocol(protocol).framer
    return None if framer is None else framer(key)
