"""The protocol registry: one name per protocol, open_codec, and a mock rig for every name."""

import pytest

from seacue.errors import ConfigError
from seacue.link.moog import MoogCodec
from seacue.link.native import FEEDBACK_MAGIC, FEEDBACK_MAGIC_V2, NativeStreamDecoder
from seacue.link.nativecodec import NativeCodec
from seacue.link.registry import PROTOCOLS, open_codec, open_feedback_framer, rig_protocol
from seacue.link.template import TemplateCodec
from seacue.platform import StewartGeometry
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.server import MOCK_RIGS, make_mock_rig

GEOM = StewartGeometry.default()
KEY = bytes(range(32))


def test_every_protocol_opens_its_codec_and_its_mock_rig():
    kinds = {"native": NativeCodec, "moog": MoogCodec, "template": TemplateCodec}
    assert set(PROTOCOLS) == set(kinds) == set(MOCK_RIGS)
    for name in PROTOCOLS:
        codec = open_codec(name, GEOM)
        assert type(codec) is kinds[name] and codec.name == name
        assert codec.has_feedback is (name != "template")
        rig = make_mock_rig(name, GEOM, MockRigParams(), 0.0)
        assert rig.protocol == name


def test_native_codec_guards_the_stroke_and_solves_poses_only_when_asked():
    plain = open_codec("native", GEOM)
    assert isinstance(plain, NativeCodec)
    assert plain.stroke == GEOM.stroke and plain.geometry is None and plain.version == 1
    posed = open_codec("native", GEOM, key=KEY, pose_feedback=True)
    assert isinstance(posed, NativeCodec)
    assert posed.geometry is GEOM and posed.version == 2


def test_unknown_names_and_misplaced_keys_are_refused_with_the_valid_names():
    with pytest.raises(ConfigError, match=r"^link.protocol: unknown protocol 'can'; valid: nat"):
        rig_protocol("can", "link.protocol")
    with pytest.raises(ConfigError, match=r"^unknown protocol 'can'; valid: native, moog, temp"):
        open_codec("can", GEOM)
    with pytest.raises(ConfigError, match="unknown protocol 'can'"):
        make_mock_rig("can", GEOM, MockRigParams(), 0.0)
    with pytest.raises(ConfigError, match="the moog protocol takes no key"):
        open_codec("moog", GEOM, key=KEY)
    assert [p for p in PROTOCOLS if rig_protocol(p).keyed] == ["native"]


def test_feedback_framer_for_serial_links():
    framer = open_feedback_framer("native")
    assert isinstance(framer, NativeStreamDecoder) and framer.magic == FEEDBACK_MAGIC
    keyed = open_feedback_framer("native", KEY)
    assert keyed is not None and keyed.magic == FEEDBACK_MAGIC_V2
    assert open_feedback_framer("moog") is None
    assert open_feedback_framer("template") is None


def test_only_moog_dof_mode_sends_poses():
    # The limit chain recomputes the pose by forward kinematics only for a link that sends
    # poses (the runner asks the codec; it used to compare protocol strings).
    from seacue.link.moog import MoogConfig

    assert open_codec("moog", GEOM, moog=MoogConfig(mode="dof")).sends_poses is True
    assert open_codec("moog", GEOM, moog=MoogConfig(mode="length")).sends_poses is False
    assert open_codec("native", GEOM).sends_poses is False
    assert open_codec("template", GEOM).sends_poses is False
