"""Native protocol v1: byte layout against the DESIGN.md table, CRC, and every rejection; the
codec's stroke check on the wire values and its feedback ordering (duplicates, restarts)."""

import math
import struct
import zlib
from collections import Counter

import numpy as np
import pytest

from seacue.errors import ProtocolError
from seacue.link.codec import RigStatus, Setpoint, StatusState
from seacue.link.native import (
    Command,
    CommandReceiver,
    Fault,
    Feedback,
    Kind,
    RigState,
    decode_command,
    decode_feedback,
    encode_command,
    encode_feedback,
    seq_newer,
)
from seacue.link.nativecodec import NativeCodec
from seacue.link.session import Phase, RigSession
from seacue.platform import StewartGeometry
from seacue.platform.workspace import ActuatorRateLimiter
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.native import MockRig

LENGTHS = (1.0, 1.25, 0.875, 1.5, 0.5, 1.125)  # exact in float32


def test_command_layout_byte_by_byte():
    data = encode_command(Command(0x01020304, 0x1122334455667788, Kind.LENGTHS, LENGTHS))
    assert len(data) == 48
    assert data[0:4] == b"SQC1"
    assert data[4:8] == bytes([0x04, 0x03, 0x02, 0x01])  # uint32 little-endian
    assert data[8:16] == bytes([0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11])
    assert data[16] == 1 and data[17] == 0 and data[18:20] == b"\x00\x00"
    # float32 1.0 = 0x3F800000 little-endian; 1.25 = 0x3FA00000.
    assert data[20:24] == bytes([0x00, 0x00, 0x80, 0x3F])
    assert data[24:28] == bytes([0x00, 0x00, 0xA0, 0x3F])
    assert struct.unpack("<6f", data[20:44]) == LENGTHS
    assert struct.unpack("<I", data[44:48])[0] == zlib.crc32(data[:44])


def test_round_trips():
    cmd = Command(7, 123456, Kind.PARK, LENGTHS)
    assert decode_command(encode_command(cmd)) == cmd
    fb = Feedback(9, 42, RigState.ENGAGED, Fault.VELOCITY_LIMIT | Fault.REJECTED_PACKET, 3, LENGTHS)
    raw = encode_feedback(fb)
    assert raw[0:4] == b"SQF1" and raw[16] == 2 and raw[17] == 10 and raw[18:20] == b"\x03\x00"
    assert decode_feedback(raw) == fb


def _with_crc(body: bytes) -> bytes:
    return body[:44] + struct.pack("<I", zlib.crc32(body[:44]))


@pytest.mark.parametrize(
    ("mutate", "reason"),
    [
        (lambda d: d[:47], "size"),
        (lambda d: d + b"\x00", "size"),
        (lambda d: _with_crc(b"SQX1" + d[4:]), "magic"),
        (lambda d: d[:44] + bytes([d[44] ^ 1]) + d[45:], "crc"),
        (lambda d: d[:30] + bytes([d[30] ^ 0x40]) + d[31:], "crc"),
        (lambda d: _with_crc(d[:16] + b"\x07" + d[17:]), "kind"),
        (lambda d: _with_crc(d[:24] + struct.pack("<f", math.nan) + d[28:]), "nonfinite"),
        (lambda d: _with_crc(d[:40] + struct.pack("<f", math.inf) + d[44:]), "nonfinite"),
    ],
)
def test_rejections(mutate, reason):
    good = encode_command(Command(1, 0, Kind.LENGTHS, LENGTHS))
    with pytest.raises(ProtocolError, match=f"^{reason}:"):
        decode_command(mutate(good))
    rx = CommandReceiver()
    assert rx.accept(mutate(good)) is None
    assert rx.rejected[reason] == 1 and rx.accepted == 0


def test_stale_and_duplicate_seq_are_dropped_with_wrap():
    rx = CommandReceiver()

    def cmd(seq):
        return encode_command(Command(seq, 0, Kind.LENGTHS, LENGTHS))

    assert rx.accept(cmd(0xFFFFFFFE)) is not None
    assert rx.accept(cmd(0xFFFFFFFF)) is not None
    assert rx.accept(cmd(0)) is not None  # wrapped: newer
    assert rx.accept(cmd(0)) is None  # duplicate
    assert rx.accept(cmd(0xFFFFFFFF)) is None  # older, across the wrap
    assert rx.accept(cmd(1)) is not None
    assert rx.rejected["stale"] == 2
    assert seq_newer(5, None) and seq_newer(5, 4) and not seq_newer(4, 5)


def test_encoder_refuses_nonfinite():
    with pytest.raises(ProtocolError, match="finite float32"):
        encode_command(Command(1, 0, Kind.LENGTHS, (1.0, 1.0, math.nan, 1.0, 1.0, 1.0)))
    with pytest.raises(ProtocolError, match="seq must be"):
        encode_command(Command(-1, 0, Kind.LENGTHS, LENGTHS))


# -- the codec: stroke on the wire, feedback ordering -----------------------------------------


def _geometry(stroke):
    g = StewartGeometry.default()
    return StewartGeometry(g.base_joints, g.platform_joints, g.home_height, stroke)


def test_codec_refuses_lengths_outside_the_stroke():

    g = _geometry((0.86, 1.26))
    codec = NativeCodec(g)
    seq0 = codec.seq
    bad = Setpoint(np.zeros(6), g.home_lengths + np.array([0, 0, 0.5, 0, 0, 0]))
    for word in ("engage", "motion", "hold", "park"):
        with pytest.raises(ProtocolError, match=r"native command lengths outside the stroke"):
            getattr(codec, word)(bad)
    assert codec.seq == seq0 and not codec.sent_seq(seq0 + 1)  # nothing numbered or sent
    with pytest.raises(ProtocolError, match="outside the stroke"):
        NativeCodec(stroke=(0.86, 1.26)).motion(Setpoint(np.zeros(6), np.full(6, 0.85)))
    # Without a stroke (and no geometry) the codec checks finiteness only, as before.
    assert len(NativeCodec().motion(bad)) == 48


def test_session_holds_instead_of_sending_an_out_of_stroke_setpoint():

    g = _geometry((0.86, 1.26))
    bad = Setpoint(np.zeros(6), g.home_lengths + np.array([0, 0, 0.5, 0, 0, 0]))
    s = RigSession(NativeCodec(g), g, soft_start_s=0.0)
    parked = [RigStatus(StatusState.PARKED, "PARKED")]
    s.tick(0.0, bad, parked)
    s.request_engage()
    s.tick(0.01, bad, parked)
    s.tick(0.02, bad, [RigStatus(StatusState.ENGAGED, "ENGAGED")])
    assert s.phase is Phase.RUNNING
    cmd = decode_command(s.tick(0.03, bad, [RigStatus(StatusState.ENGAGED, "ENGAGED")]))
    assert cmd.kind is Kind.HOLD
    # float32 of the home lengths: 6e-8 relative.
    assert cmd.lengths == pytest.approx(tuple(g.home_lengths), rel=1e-7)


def test_length_on_l_max_reaches_the_rig_inside_the_stroke():
    # float32(1.2) = 1.2000000477 > 1.2: the codec sends the float32 just below instead.

    g = _geometry((0.86, 1.20))
    assert float(np.float32(1.2)) > 1.2
    lim = ActuatorRateLimiter(g, 0.01)
    out = lim.run(np.full((300, 6), 5.0))[-1]  # far above: clamped to l_max
    assert np.all(out == 1.2)
    data = NativeCodec(g).motion(Setpoint(np.zeros(6), out))
    sent = decode_command(data).lengths
    assert all(v <= 1.2 for v in sent)
    assert sent == (float(np.nextafter(np.float32(1.2), np.float32(0))),) * 6
    rig = MockRig(g, MockRigParams(), 0.0)
    assert rig.handle(data, 0.0) is not None and rig.stroke_rejections == 0


def _fb(t_us, seq, state=RigState.ENGAGED):
    return encode_feedback(Feedback(seq, t_us, state, Fault.NONE, 0, LENGTHS))


def test_feedback_ordering_duplicates_reordering_and_rig_restart(caplog):

    c = NativeCodec()
    assert len(c.decode(_fb(3_600_000_000, 100))) == 1
    assert c.decode(_fb(3_600_000_000, 100)) == []  # an exact repeat
    assert c.rejected["duplicate"] == 1
    assert len(c.decode(_fb(3_600_000_000, 101))) == 1  # same instant, newer seq
    assert c.decode(_fb(3_600_000_000, 100)) == []  # same instant, older seq
    assert c.decode(_fb(3_599_500_000, 101)) == []  # 0.5 s back: reordered
    assert c.rejected["stale"] == 2
    # 1 s or less back is a reordering; more is a rig that restarted (its clock near 0).
    assert c.decode(_fb(3_599_000_000, 101)) == []
    with caplog.at_level("WARNING", logger="seacue.link.nativecodec"):
        got = [len(c.decode(_fb(t, 1, RigState.PARKED))) for t in (1000, 20000, 40000)]
    assert got == [1, 1, 1] and c.restarts == 1
    assert "the rig restarted" in caplog.text
    assert c.rejected["stale"] == 3 and c.accepted == 5
    # reset() forgets the ordering: an older clock is accepted again.
    c.reset()
    assert len(c.decode(_fb(500, 1))) == 1 and c.restarts == 1


def test_session_reset_resets_the_codec_feedback_ordering():

    codec = NativeCodec()
    g = _geometry((0.86, 1.26))
    s = RigSession(codec, g, soft_start_s=0.0, feedback_timeout_s=0.2)
    live = Setpoint(np.zeros(6), g.home_lengths)
    s.tick(0.0, live, codec.decode(_fb(900_000, 1, RigState.PARKED)))
    s.request_engage()
    s.tick(0.1, live)
    s.tick(0.5, live)
    assert s.phase is Phase.FAULT
    s.reset(0.6)
    # 0.5 s behind the last accepted feedback: stale for the old ordering, fresh after reset.
    s.tick(0.7, live, codec.decode(_fb(400_000, 2, RigState.PARKED)))
    s.tick(0.8, live)
    assert s.phase is Phase.READY


# -- protocol v2: the keyed MAC ---------------------------------------------------------------

KEY = bytes(range(32))
OTHER_KEY = bytes(range(1, 33))


def test_v2_command_layout_byte_by_byte():
    import hashlib
    import hmac

    cmd = Command(0x01020304, 0x1122334455667788, Kind.LENGTHS, LENGTHS)
    v1 = encode_command(cmd)
    data = encode_command(cmd, KEY)
    assert len(data) == 60
    assert data[0:4] == b"SQC2"
    assert data[4:44] == v1[4:44]  # the v1 layout up to the check
    # The MAC: the first 16 bytes of HMAC-SHA256 over bytes 0..43 (computed here directly).
    assert data[44:60] == hmac.new(KEY, data[:44], hashlib.sha256).digest()[:16]
    assert decode_command(data, KEY) == cmd
    # The test vector of docs/protocol.md.
    assert data.hex() == (
        "53514332040302018877665544332211010000000000803f0000a03f0000603f"
        "0000c03f0000003f0000903fe0c46cc4e2f6e730d5dfea981ec43641"
    )
    fb = Feedback(9, 42, RigState.ENGAGED, Fault.REJECTED_PACKET, 3, LENGTHS)
    raw = encode_feedback(fb, KEY)
    assert len(raw) == 60 and raw[0:4] == b"SQF2" and raw[4:44] == encode_feedback(fb)[4:44]
    assert decode_feedback(raw, KEY) == fb


def test_v2_and_v1_refuse_each_other_and_a_wrong_key():
    cmd = Command(5, 6, Kind.HOLD, LENGTHS)
    v1, v2 = encode_command(cmd), encode_command(cmd, KEY)
    with pytest.raises(ProtocolError, match=r"^unkeyed: a v1 frame"):
        decode_command(v1, KEY)
    with pytest.raises(ProtocolError, match=r"^keyed: a v2 frame"):
        decode_command(v2)
    with pytest.raises(ProtocolError, match=r"^mac:"):
        decode_command(v2, OTHER_KEY)
    with pytest.raises(ProtocolError, match=r"^size:"):
        decode_command(v2[:59], KEY)
    with pytest.raises(ProtocolError, match=r"^magic:"):
        decode_command(b"SQX2" + v2[4:], KEY)
    fb = encode_feedback(Feedback(1, 2, RigState.PARKED, Fault.NONE, 0, LENGTHS))
    with pytest.raises(ProtocolError, match=r"^unkeyed:"):
        decode_feedback(fb, KEY)
    # A command is not a feedback message, whatever the key.
    with pytest.raises(ProtocolError, match=r"^magic:"):
        decode_feedback(v2, KEY)
    rx = CommandReceiver(KEY)
    assert rx.accept(v1) is None and rx.accept(v2) is not None
    assert rx.rejected == {"unkeyed": 1}


def test_v2_every_flipped_byte_is_refused():
    # Each of the 60 bytes, each of its 8 bits: none of the 480 altered frames passes.
    good = encode_command(Command(77, 123456, Kind.LENGTHS, LENGTHS), KEY)
    reasons = Counter()
    for i in range(60):
        for bit in range(8):
            bad = good[:i] + bytes([good[i] ^ (1 << bit)]) + good[i + 1 :]
            with pytest.raises(ProtocolError) as exc:
                decode_command(bad, KEY)
            reasons[str(exc.value).split(":", 1)[0]] += 1
    # Bytes 0..3 are the magic (a flip there is a wrong magic, or "SQC2" -> "SQC3" etc.);
    # every other flip breaks the MAC.
    assert reasons == {"magic": 32, "mac": 448}


def test_keyed_codec_speaks_v2_only():
    codec = NativeCodec(key=KEY)
    assert codec.version == 2 and NativeCodec().version == 1
    sp = Setpoint(np.zeros(6), np.array(LENGTHS))
    data = codec.motion(sp)
    assert len(data) == 60 and decode_command(data, KEY).seq == codec.seq
    fb = Feedback(codec.seq, 10, RigState.ENGAGED, Fault.NONE, 0, LENGTHS)
    assert codec.decode(encode_feedback(fb)) == []
    assert len(codec.decode(encode_feedback(fb, KEY))) == 1
    # A forger without the key: a v2 frame with a made-up MAC, or one sealed with another key.
    later = Feedback(codec.seq, 20, RigState.ENGAGED, Fault.NONE, 0, LENGTHS)
    assert codec.decode(encode_feedback(later, KEY)[:44] + bytes(16)) == []
    assert codec.decode(encode_feedback(later, OTHER_KEY)) == []
    assert codec.rejected == {"unkeyed": 1, "mac": 2} and codec.accepted == 1
    unkeyed = NativeCodec()
    assert unkeyed.decode(encode_feedback(fb, KEY)) == [] and unkeyed.rejected == {"keyed": 1}
    with pytest.raises(ProtocolError, match="key must be bytes"):
        NativeCodec(key="secret")
    with pytest.raises(ProtocolError, match="at least 16 bytes, got 15"):
        NativeCodec(key=bytes(15))


def test_v2_stream_decoder():
    from seacue.link.native import NativeStreamDecoder

    good = encode_command(Command(1, 2, Kind.LENGTHS, LENGTHS), KEY)
    v1 = encode_command(Command(1, 2, Kind.LENGTHS, LENGTHS))
    corrupt = good[:50] + bytes([good[50] ^ 1]) + good[51:]
    dec = NativeStreamDecoder(key=KEY)
    assert dec.feed(b"xx" + v1 + corrupt + good[:30]) == []
    assert dec.rejected["unkeyed"] == 1 and dec.rejected["mac"] == 1
    assert dec.feed(good[30:] + good) == [good, good]
    assert dec.dropped == 2
    # Without the key, v2 frames on the stream are reported as such.
    plain = NativeStreamDecoder()
    assert plain.feed(good + v1) == [v1] and plain.rejected["keyed"] == 1


# -- another host commanding the rig ----------------------------------------------------------


def test_seq_starts_at_random_and_the_sent_range_is_remembered():
    a, b = NativeCodec(), NativeCodec()
    # Two instances start 32 random bits apart: equal with probability 2^-32.
    assert a.seq != b.seq
    sp = Setpoint(np.zeros(6), np.array(LENGTHS))
    first = decode_command(a.hold(sp)).seq
    for _ in range(4):
        a.motion(sp)
    assert a.seq == (first + 4) & 0xFFFFFFFF
    assert all(a.sent_seq(first + k) for k in range(5))
    assert not a.sent_seq(first - 1) and not a.sent_seq(first + 5)
    # Across the wrap.
    a.seq = 0xFFFFFFFE
    a._first_seq, a._n_sent = 0xFFFFFFFF, 0
    a.hold(sp)
    a.hold(sp)
    assert a.sent_seq(0xFFFFFFFF) and a.sent_seq(0) and not a.sent_seq(1)


def _fbs(codec, t_us, seq, state=RigState.ENGAGED):
    (st,) = codec.decode(_fb(t_us, seq, state))
    return st


def test_foreign_seq_after_ours_was_applied(caplog):
    c = NativeCodec()
    sp = Setpoint(np.zeros(6), np.array(LENGTHS))
    # Before any of ours is applied a parked rig reports another seq (0 at power-up): fine.
    assert not _fbs(c, 100, 0, RigState.PARKED).foreign
    c.hold(sp)
    assert not _fbs(c, 200, 0, RigState.PARKED).foreign
    assert not _fbs(c, 300, c.seq, RigState.PARKED).foreign  # ours applied
    # From then on, any seq we did not send is another host's (even on a parked rig).
    other = (c.seq + 2**30) & 0xFFFFFFFF
    with caplog.at_level("WARNING", logger="seacue.link.nativecodec"):
        assert _fbs(c, 400, other, RigState.PARKED).foreign
    assert "another host commands the rig" in caplog.text
    assert not _fbs(c, 500, c.seq).foreign and c.foreign == 1
    # reset() forgets that ours was applied (a parked rig may have been taken over since, by
    # right), but not the range sent: our earlier seq is still ours.
    c.reset()
    assert not _fbs(c, 600, other, RigState.PARKED).foreign
    assert not _fbs(c, 700, c.seq, RigState.PARKING).foreign
    assert _fbs(c, 800, other, RigState.PARKED).foreign


def test_foreign_seq_on_a_moving_rig_before_ours_was_applied():
    # A rig ENGAGING or ENGAGED under a seq we never sent: someone else drives it.
    c = NativeCodec()
    c.hold(Setpoint(np.zeros(6), np.array(LENGTHS)))
    other = (c.seq - 1000) & 0xFFFFFFFF
    assert _fbs(c, 100, other, RigState.ENGAGING).foreign
    assert _fbs(c, 200, other, RigState.ENGAGED).foreign
    assert not _fbs(c, 300, other, RigState.PARKING).foreign  # ramping down on its own


def test_rig_restart_is_not_another_host():
    c = NativeCodec()
    c.motion(Setpoint(np.zeros(6), np.array(LENGTHS)))
    assert not _fbs(c, 5_000_000, c.seq).foreign
    st = _fbs(c, 1000, 0, RigState.PARKED)  # the clock went back: a restarted rig, seq 0
    assert c.restarts == 1 and not st.foreign
