"""Moog 6DOF2000E: byte-exact frames, responses, the pose mapping and its configuration, and
the emulated MBC's state machine and latched faults (simulated time)."""

import struct

import numpy as np
import pytest

from seacue.errors import ConfigError, ProtocolError
from seacue.link.codec import Setpoint, StatusState
from seacue.link.moog import (
    MCW,
    CommandMode,
    MoogCodec,
    MoogConfig,
    MoogFault,
    MoogIO,
    MoogResponse,
    MoogState,
    decode_frame,
    decode_response,
    encode_frame,
    encode_response,
)
from seacue.platform import StewartGeometry, inverse_kinematics
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.moog import MoogMockRig

GEOM = StewartGeometry.default()
# The vector: NEW_POSITION, roll 0.05, pitch -0.03, heave -0.10, surge 0.12, yaw 0,
# lateral -0.02 (rad / m), big-endian.
VECTOR = bytes.fromhex(
    "00000082 3D4CCCCD BCF5C28F BDCCCCCD 3DF5C28F 00000000 BCA3D70A 00000000".replace(" ", "")
)


def test_new_position_is_byte_exact():
    frame = encode_frame(MCW.NEW_POSITION, (0.05, -0.03, -0.10, 0.12, 0.0, -0.02))
    assert frame == VECTOR
    mcw, values = decode_frame(VECTOR)
    assert mcw is MCW.NEW_POSITION
    # float32 round trip: 6e-8 relative.
    np.testing.assert_allclose(values, (0.05, -0.03, -0.10, 0.12, 0.0, -0.02), rtol=1e-7)


def test_codec_maps_pose_to_the_vector_with_explicit_zero_neutral():
    # seacue pose [x, y, z, roll, pitch, yaw] -> Moog (roll, pitch, heave, surge, yaw, lateral)
    # with heave_sign +1 and a zero neutral is the same vector.
    codec = MoogCodec(MoogConfig(neutral=(0.0,) * 6, engage_word="engage"))
    pose = [0.12, -0.02, -0.10, 0.05, -0.03, 0.0]
    assert codec.motion(Setpoint(pose, np.ones(6))) == VECTOR
    flipped = MoogCodec(MoogConfig(heave_sign=-1, neutral=(0.0,) * 6, engage_word="engage"))
    heave = struct.unpack(">f", flipped.motion(Setpoint(pose, np.ones(6)))[12:16])[0]
    assert heave == pytest.approx(0.10, rel=1e-7)


def test_default_neutral_engage_and_park_frames():
    codec = MoogCodec()
    neutral = Setpoint.neutral(GEOM)
    assert struct.unpack(">I6fI", codec.connect(neutral))[0] == MCW.DOF_MODE
    start = struct.unpack(">I6fI", codec.engage(neutral))
    assert start[0] == MCW.START == 175
    # START carries only the neutral heave, -0.2286 m (MCIS's offset), as float32.
    assert start[1:7] == pytest.approx((0, 0, -0.2286, 0, 0, 0), abs=1e-7)
    assert struct.unpack(">I", codec.park(neutral)[:4])[0] == MCW.PARK == 210
    assert struct.unpack(">I", codec.idle(neutral)[:4])[0] == MCW.NEW_POSITION
    # Round trip of the mapping.
    cfg = MoogConfig()
    q = np.array([0.1, -0.05, 0.03, 0.2, -0.1, 0.15])
    np.testing.assert_allclose(cfg.dof_to_pose(cfg.pose_to_dof(q)), q, rtol=0, atol=1e-15)
    # The envelope is enforced before anything is encoded.
    with pytest.raises(ProtocolError, match="outside the Moog envelope in heave"):
        codec.motion(Setpoint([0, 0, 0.2, 0, 0, 0], np.ones(6)))


def test_response_round_trip_and_rejections():
    resp = MoogResponse(
        MoogFault.WATCHDOG | MoogFault.INVALID_FRAME,
        MoogIO.BASE_AT_HOME,
        MoogState.FAULT2,
        CommandMode.DOF,
        False,
        (0.0, 0.0, -0.2286, 0.0, 0.0, 0.0),
    )
    raw = encode_response(resp)
    assert len(raw) == 40
    assert raw[0:12] == bytes.fromhex("00000180 00000001 00000029".replace(" ", ""))
    back = decode_response(raw)
    assert back.state is MoogState.FAULT2 and back.faults == resp.faults
    codec = MoogCodec(geometry=GEOM)
    (st,) = codec.decode(raw)
    assert st.state is StatusState.FAULT and st.state_name == "FAULT2"
    assert set(st.faults) == {"WATCHDOG", "INVALID_FRAME"}
    np.testing.assert_allclose(st.pose, 0.0, atol=1e-7)  # float32 of -0.2286 minus -0.2286
    np.testing.assert_allclose(st.lengths, GEOM.home_lengths, atol=1e-6)
    bad_state = raw[:8] + struct.pack(">I", 0x05) + raw[12:]
    nan = raw[:12] + struct.pack(">f", float("nan")) + raw[16:]
    for data, reason in ((raw[:39], "size"), (bad_state, "state"), (nan, "nonfinite")):
        with pytest.raises(ProtocolError, match=f"^{reason}:"):
            decode_response(data)
        assert codec.decode(data) == []
        assert codec.rejected[reason] == 1
    with pytest.raises(ProtocolError, match=r"^mcw: unknown motion command word 7"):
        decode_frame(struct.pack(">I6fI", 7, 0, 0, 0, 0, 0, 0, 0))


def test_config_validation_and_toml_table():
    with pytest.raises(ConfigError, match="heave_sign must be"):
        MoogConfig(heave_sign=0.5)
    with pytest.raises(ConfigError, match=r"neutral heave must be in \[-0.4572, 0\]"):
        MoogConfig(neutral=(0, 0, 0.1, 0, 0, 0))
    with pytest.raises(ConfigError, match="length mode needs the rig geometry"):
        MoogCodec(MoogConfig(mode="length"))
    cfg = MoogConfig.from_dict({"mode": "length", "heave_sign": -1, "length_offset": 0.5})
    assert cfg.mode == "length" and cfg.heave_sign == -1.0 and cfg.length_offset == 0.5
    with pytest.raises(ConfigError, match=r"moog: unknown key\(s\) heave; valid keys"):
        MoogConfig.from_dict({"heave": 1})


def _run(rig, codec, t0, t1, sp, dt=1 / 60, word="motion"):
    t = t0
    replies = []
    while t < t1:
        rig.handle_input(getattr(codec, word)(sp), t)
        replies.extend(codec.decode(rig.reply(t)))
        t += dt
    return t, replies


def test_mock_mbc_engage_track_park_and_length_mode():
    params = MockRigParams(ramp_speed=0.5, power_up_s=0.2)
    rig = MoogMockRig(GEOM, params, MoogConfig(), 0.0)
    codec = MoogCodec(geometry=GEOM)
    neutral = Setpoint.neutral(GEOM)
    t, st = _run(rig, codec, 0.0, 0.3, neutral, word="connect")
    assert rig.state is MoogState.IDLE and st[-1].state is StatusState.PARKED
    assert MoogIO.BASE_AT_HOME in rig.response(t).io
    t, st = _run(rig, codec, t, t + 0.1, neutral, word="engage")
    assert rig.state is MoogState.STANDBY
    t, st = _run(rig, codec, t, t + 1.0, neutral, word="idle")
    assert rig.state is MoogState.ENGAGED
    np.testing.assert_allclose(st[-1].pose, 0.0, atol=1e-6)
    q = np.array([0.03, -0.02, 0.02, 0.05, -0.04, 0.06])
    t, st = _run(rig, codec, t, t + 1.0, Setpoint.from_pose(GEOM, q))
    # Tracked through the servo lag (1 s is 50 time constants of 0.02 s: nothing left of
    # it); reported back as float32 DOF, which round values below 0.3 by at most 1.5e-8.
    # 1e-6 is 100 times the error seen (1.3e-9) and 30000 times below the motion (0.03).
    np.testing.assert_allclose(st[-1].pose, q, rtol=0, atol=1e-6)
    np.testing.assert_allclose(rig.lengths, inverse_kinematics(GEOM, q), atol=1e-6)
    t, st = _run(rig, codec, t, t + 2.0, neutral, word="park")
    assert rig.state is MoogState.IDLE and rig.parked
    assert [s.name for _, s in rig.transitions] == [
        "POWER_UP",
        "IDLE",
        "STANDBY",
        "ENGAGED",
        "PARKING",
        "IDLE",
    ]
    # Length mode: lengths in, lengths (feedback-type bit) out.
    lrig = MoogMockRig(GEOM, params, MoogConfig(mode="length"), 0.0)
    lcodec = MoogCodec(MoogConfig(mode="length"), GEOM)
    t, st = _run(lrig, lcodec, 0.0, 0.3, neutral, word="connect")
    assert lrig.mode is CommandMode.LENGTH
    t, _ = _run(lrig, lcodec, t, t + 0.1, neutral, word="engage")
    t, _ = _run(lrig, lcodec, t, t + 1.0, neutral, word="idle")
    t, st = _run(lrig, lcodec, t, t + 1.0, Setpoint.from_pose(GEOM, q))
    assert lrig.response(t).length_feedback
    np.testing.assert_allclose(st[-1].lengths, inverse_kinematics(GEOM, q), atol=1e-6)
    # In length mode the feedback is float32 lengths near 1 m (half a float32 step: 6e-8 m),
    # which forward kinematics turns into a pose error of about 1e-7 (the length Jacobian is
    # well conditioned at this pose); 1e-6 is 10 times that.
    np.testing.assert_allclose(st[-1].pose, q, rtol=0, atol=1e-6)


def test_mock_mbc_faults_invalid_frame_range_and_watchdog():
    params = MockRigParams(ramp_speed=0.5, power_up_s=0.0, timeout_s=0.2)
    rig = MoogMockRig(GEOM, params, MoogConfig(), 0.0)
    codec = MoogCodec(geometry=GEOM)
    neutral = Setpoint.neutral(GEOM)
    rig.handle_input(b"\x00" * 31, 0.01)
    assert MoogFault.INVALID_FRAME in rig.response(0.01).faults
    assert rig.state is MoogState.IDLE  # a bad frame changes no state
    # ENGAGE with a non-zero DOF is refused (CMD_RANGE_ERR).
    rig.handle_input(encode_frame(MCW.ENGAGE, (0.1, 0, 0, 0, 0, 0)), 0.02)
    assert MoogFault.CMD_RANGE_ERR in rig.response(0.02).faults
    assert rig.state is MoogState.IDLE
    t, _ = _run(rig, codec, 0.03, 0.1, neutral, word="engage")
    assert not rig.response(t).faults  # an accepted engage clears the latch
    t, _ = _run(rig, codec, t, t + 1.0, neutral, word="idle")
    assert rig.state is MoogState.ENGAGED
    before = rig.lengths.copy()
    # Unreachable NEW_POSITION: rejected, never clamped.
    far = encode_frame(MCW.NEW_POSITION, (0, 0, -0.2286 - 0.6, 0, 0, 0))
    rig.handle_input(far, t)
    rig.advance(t + 0.05)
    assert MoogFault.CMD_RANGE_ERR in rig.response(t + 0.05).faults
    np.testing.assert_allclose(rig.lengths, before, atol=1e-9)
    # Silence: the watchdog latches WATCHDOG, FAULT2, parks under power; RESET recovers.
    rig.advance(t + 0.3)
    resp = rig.response(t + 0.3)
    assert resp.state is MoogState.FAULT2 and MoogFault.WATCHDOG in resp.faults
    rig.advance(t + 2.0)
    assert rig.parked
    rig.handle_input(encode_frame(MCW.RESET, (0,) * 6), t + 2.0)
    assert rig.state is MoogState.IDLE and not rig.response(t + 2.0).faults
    assert rig.summary()["rejected_by_reason"] == {"size": 1, "engage_values": 1, "range": 1}


def test_length_mode_on_l_max_is_accepted_by_the_mbc():
    # float32(1.2 - offset) + offset can land above l_max = 1.2: the codec sends the float32
    # next to it on the inside, and the MBC (which adds the offset back) accepts the frame.
    g0 = StewartGeometry.default()
    g = StewartGeometry(g0.base_joints, g0.platform_joints, g0.home_height, (0.86, 1.20))
    for offset in (0.0, 0.3):
        cfg = MoogConfig(mode="length", length_offset=offset)
        codec = MoogCodec(cfg, g)
        rig = MoogMockRig(g, MockRigParams(ramp_speed=0.5, power_up_s=0.0), cfg, 0.0)
        neutral = Setpoint.neutral(g)
        t, _ = _run(rig, codec, 0.0, 0.1, neutral, word="connect")
        t, _ = _run(rig, codec, t, t + 0.1, neutral, word="engage")
        t, _ = _run(rig, codec, t, t + 1.0, neutral, word="idle")
        assert rig.state is MoogState.ENGAGED
        top = Setpoint(np.zeros(6), np.full(6, 1.2))
        rig.handle_input(codec.motion(top), t)
        assert "range" not in rig.rejected and not rig.response(t).faults
        np.testing.assert_array_less(rig.target, 1.2 + 1e-15)
        with pytest.raises(ProtocolError, match="Moog command lengths outside the stroke"):
            codec.motion(Setpoint(np.zeros(6), np.full(6, 1.2001)))
