"""Template frames: the public examples byte by byte, the mapping of the stroke to N bits, the
stream decoder's resynchronisation and counters, format errors, and the mock controller."""

import numpy as np
import pytest

from seacue.errors import ConfigError, ProtocolError
from seacue.link.codec import Setpoint
from seacue.link.template import (
    TemplateCodec,
    TemplateConfig,
    TemplateDecoder,
    TemplateEvent,
)
from seacue.platform import StewartGeometry
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.template import TemplateMockRig, TemplateState

GEOM = StewartGeometry.default()
LO, HI = GEOM.stroke
FLYPT = "<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!"


def _values(fracs):
    return LO + np.asarray(fracs, float) * (HI - LO)


def test_flypt_binary_frame_byte_by_byte():
    codec = TemplateCodec(
        TemplateConfig(FLYPT, 16, True, None, "<255><255>S", "<255><255>E"), GEOM.stroke
    )
    frame = codec.encode_values(_values([0, 1, 0.5, 0.25, 0.75, 1 / 65535]))
    # round(0.5 * 65535) = 32768 (half to even of 32767.5), 0.25 -> 16384, 0.75 -> 49151.
    assert frame == (b"\xff\xffF1\x00\x002\xff\xff3\x80\x004\x40\x005\xbf\xff6\x00\x01!")
    assert codec.connect(Setpoint.neutral(GEOM)) == b"\xff\xffS"
    assert codec.park(Setpoint.neutral(GEOM)) == b"\xff\xffE"
    assert codec.has_feedback is False and codec.decode(b"x") == []
    assert codec.rejected["unexpected"] == 1


def test_simtools_decimal_and_10_bit_binary_frames():
    dec = TemplateCodec(TemplateConfig("<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X", 12, False), GEOM.stroke)
    # k = round(f * 4095): 1023.75 -> 1024, 819, 3276, 2457.
    assert dec.encode_values(_values([0, 1, 0.25, 0.2, 0.8, 0.6])) == b"0,4095,1024,819,3276,2457X"
    # SimTools tokens, 10 bits in two bytes MSB first (m = buf[0] * 256 + buf[1]).
    ten = TemplateCodec(
        TemplateConfig("P<Axis1a><Axis2a><Axis3a><Axis4a><Axis5a><Axis6a>", 10), GEOM.stroke
    )
    frame = ten.encode_values(_values([1, 0, 0.5, 0, 0, 0]))
    assert frame[:5] == b"P\x03\xff\x00\x00" and frame[5] * 256 + frame[6] == 512
    # Inverted range and servo angles: lo > hi flips the direction.
    servo = TemplateCodec(
        TemplateConfig("A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X", 8, False, (0.5, -0.5)), GEOM.stroke
    )
    assert servo.encode_values([0.5, -0.5, 0, 0.5, 0.5, 0.5]) == b"A0B255C128D0E0F0X"
    with pytest.raises(ProtocolError, match=r"template values must lie in \[0.86, 1.26\]"):
        dec.encode_values(_values([0, 0, 0, 0, 0, 1.01]))


def test_decoder_round_trip_partial_input_and_resync():
    codec = TemplateCodec(TemplateConfig(FLYPT, 16, True, None, "<255><255>S"), GEOM.stroke)
    vals = _values(np.linspace(0.1, 0.9, 6))
    frame = codec.encode_values(vals)
    dec = TemplateDecoder(codec.format)
    assert dec.feed(b"\xff\xffS" + frame[:7]) == [TemplateEvent("start")]
    (ev,) = dec.feed(frame[7:])
    # Back to lengths to the 16-bit resolution: (0.4 m / 65535) / 2.
    np.testing.assert_allclose(codec.values(ev.counts), vals, atol=0.4 / 65535 / 2 + 1e-12)
    # Garbage before a frame is skipped and counted byte by byte.
    evs = dec.feed(b"\x00\x01junk" + frame + frame[:3] + b"zz" + frame)
    assert [e.kind for e in evs] == ["frame", "frame"]
    assert dec.rejected["sync"] == 6 + 5
    # Decimal frames resynchronise on the terminator; the first, partial one is dropped.
    dcodec = TemplateCodec(TemplateConfig("<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X", 12, False), GEOM.stroke)
    ddec = TemplateDecoder(dcodec.format)
    good = dcodec.encode_values(vals)
    evs = ddec.feed(b"99" + good + b"1,2,x,4,5,6X" + good + b"1,2,3,4,5,99999X" + good)
    assert [e.counts for e in evs] == [
        ev2.counts for ev2 in TemplateDecoder(dcodec.format).feed_datagram(good)
    ] * 2
    assert ddec.rejected["range"] == 1
    # One datagram per frame: leftovers are rejected.
    assert len(ddec.feed_datagram(good + b"12,")) == 1 and ddec.rejected["trailing"] == 1


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"format": "<A1><A2><A3><A4><A5>"}, r"each of <A1>..<A6> exactly once"),
        ({"format": "<B1>" + FLYPT}, r"unknown token <B1>; valid tokens"),
        ({"format": "<A1>,<A2>,<A3>,<A4>,<A5>,<A6>", "binary": False}, "cannot end the frame"),
        ({"format": "<A1><A2>,<A3>,<A4>,<A5>,<A6>X", "binary": False}, "must be followed"),
        ({"bits": 0}, "bits must be an integer in 1..32"),
        ({"start": "<A1>"}, "template start: unknown token <A1>"),
        ({"value_range": (1.0, 1.0)}, "two different finite numbers"),
    ],
)
def test_format_errors(kw, match):
    with pytest.raises(ConfigError, match=match):
        TemplateConfig(**kw)


def test_config_from_toml_table():
    cfg = TemplateConfig.from_dict(
        {"format": "<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X", "bits": 12, "encoding": "decimal"}
    )
    assert cfg.bits == 12 and cfg.binary is False
    with pytest.raises(ConfigError, match=r"template: unknown key\(s\) bit; valid keys"):
        TemplateConfig.from_dict({"bit": 12})
    with pytest.raises(ConfigError, match="encoding: expected 'binary' or 'decimal'"):
        TemplateConfig.from_dict({"encoding": "hex"})


def test_mock_controller_engages_on_first_frame_parks_on_stop_and_timeout():
    codec = TemplateCodec(TemplateConfig(FLYPT, 16, True, None, "", "<255><255>E"), GEOM.stroke)
    rig = TemplateMockRig(GEOM, MockRigParams(timeout_s=0.2, ramp_speed=1.0), codec, 0.0)
    target = _values([0.5] * 6)
    t = 0.0
    while t < 1.0:
        rig.handle_input(codec.encode_values(target), t, stream=True)
        t += 0.01
    assert rig.state is TemplateState.ENGAGED
    # 16-bit quantisation of the stroke, then the servo settles to 1e-6.
    np.testing.assert_allclose(rig.lengths, target, atol=0.4 / 65535 + 1e-6)
    rig.handle_input(codec.park(Setpoint.neutral(GEOM)), t, stream=True)
    rig.advance(t + 1.0)
    assert rig.state is TemplateState.PARKED and rig.stops == 1
    rig.handle_input(codec.encode_values(target), t + 1.0, stream=True)
    rig.advance(t + 1.5)  # silence longer than timeout_s
    assert rig.state in (TemplateState.PARKING, TemplateState.PARKED)
    assert rig.reply(t + 1.5) == b""


def test_range_ends_read_back_inside_the_range():
    # 0.3 + (0.9 - 0.3) = 0.9000000000000001 in float64: the top count must still read back
    # as at most 0.9, or a controller checking its stroke would refuse the frame.
    codec = TemplateCodec(TemplateConfig(value_range=(0.3, 0.9)), GEOM.stroke)
    assert 0.3 + (0.9 - 0.3) > 0.9
    top = codec.counts([0.9] * 6)
    assert top == [65535] * 6
    assert np.all(codec.values(top) <= 0.9) and np.all(codec.values([0] * 6) >= 0.3)
    # Inverted (0 is 0.9): 0.9 + (0.3 - 0.9) = 0.29999999999999993 in float64.
    inverted = TemplateCodec(TemplateConfig(value_range=(0.9, 0.3)), GEOM.stroke)
    assert 0.9 + (0.3 - 0.9) < 0.3
    assert inverted.counts([0.3] * 6) == [65535] * 6
    assert np.all(inverted.values([65535] * 6) >= 0.3)


def test_with_a_geometry_values_read_back_inside_the_stroke():
    # A range wider than the stroke: a value on l_max whose nearest count reads back above
    # l_max takes the count below it; a value outside the stroke is refused.
    lo, hi = GEOM.stroke
    codec = TemplateCodec(
        TemplateConfig(bits=8, value_range=(0.8, 1.3)), GEOM.stroke, geometry=GEOM
    )
    k = codec.counts([hi] * 6)
    # round((1.26 - 0.8) / 0.5 * 255) = round(234.6) = 235 reads back as 1.2608 > 1.26.
    assert k == [234] * 6 and np.all(codec.values(k) <= hi)
    assert np.all(codec.values(codec.counts([lo] * 6)) >= lo)
    with pytest.raises(ProtocolError, match=r"template values must lie in \[0.86, 1.26\]"):
        codec.counts([0.82] * 6)
    # Without the geometry the same codec only knows the range.
    assert (
        TemplateCodec(TemplateConfig(bits=8, value_range=(0.8, 1.3)), GEOM.stroke).counts([hi] * 6)
        == [235] * 6
    )


def test_park_values_are_validated_and_default_to_the_park_lengths():
    with pytest.raises(
        ConfigError, match=r"park_values must be six finite values in \[0.86, 1.26\]"
    ):
        TemplateCodec(TemplateConfig(), GEOM.stroke, park_values=[0.5] * 6)
    with pytest.raises(ConfigError, match="park_values must be six finite values"):
        TemplateCodec(TemplateConfig(), GEOM.stroke, park_values=[np.nan] + [1.0] * 5)
    with pytest.raises(ConfigError, match="park_values must be six numbers"):
        TemplateCodec(TemplateConfig(), GEOM.stroke, park_values=[1.0] * 5)
    with_geometry = TemplateCodec(TemplateConfig(), GEOM.stroke, geometry=GEOM)
    np.testing.assert_array_equal(with_geometry.park_values, GEOM.park_lengths)
    # The frame park() sends without a stop string is at the park lengths.
    dec = TemplateDecoder(with_geometry.format)
    (ev,) = dec.feed_datagram(with_geometry.park(Setpoint.neutral(GEOM)))
    np.testing.assert_allclose(
        with_geometry.values(ev.counts), GEOM.park_lengths, atol=(HI - LO) / 65535 / 2 + 1e-12
    )
    # As the service passes it (positionally), and without a geometry: the range's low end.
    explicit = TemplateCodec(TemplateConfig(), GEOM.stroke, GEOM.park_lengths)
    np.testing.assert_array_equal(explicit.park_values, GEOM.park_lengths)
    np.testing.assert_array_equal(TemplateCodec(TemplateConfig(), GEOM.stroke).park_values, LO)
