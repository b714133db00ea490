"""The service's limit chain and last gate, tick by tick against in-process mock rigs of each
protocol: what the rig reads from every frame stays within its velocity and acceleration
limits, whatever the codec refuses or the washout produces (the hold-then-jump defect), and
a rig that does not follow latches a fault."""

import math
from dataclasses import replace

import numpy as np
import pytest

from seacue.errors import ConfigError, ProtocolError
from seacue.frames import G
from seacue.link.moog import MCW, MoogConfig, decode_frame
from seacue.link.native import decode_command
from seacue.link.template import TemplateConfig, TemplateDecoder, TemplateFormat
from seacue.platform import StewartGeometry, inverse_kinematics
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.server import make_mock_rig
from seacue.service.config import ServiceConfig
from seacue.service.runner import ExitCode, ServiceRunner

GEOM = StewartGeometry.default()
V_MAX, A_MAX = GEOM.max_velocity, GEOM.max_acceleration


class RollSource:
    """A ship rolling ``amp`` [rad] with period ``period`` [s] (a consistent specific force,
    angular velocity and attitude)."""

    name = "roll"
    finished = False

    def __init__(self, amp, period=10.0):
        self.amp, self.w = amp, 2 * math.pi / period

    def start(self, now):
        self.t0 = now

    def read(self, now):
        t = now - self.t0
        roll = self.amp * math.sin(self.w * t)
        rate = self.amp * self.w * math.cos(self.w * t)
        f = np.array([0.0, -G * math.sin(roll), -G * math.cos(roll)])
        return f, np.array([rate, 0.0, 0.0]), np.array([roll, 0.0, 0.0])

    def stats(self):
        return {"kind": "roll"}

    def close(self):
        pass


class FrontEndLink:
    """A transport whose other end is an in-process mock rig of any protocol; records every
    frame sent with the tick time."""

    def __init__(self, rig):
        self.rig, self.now, self.frames, self.inbox = rig, 0.0, [], []
        self.silent_after = math.inf

    def send(self, data):
        self.frames.append((self.now, data))
        self.rig.handle_input(data, self.now)
        reply = self.rig.reply(self.now)
        if reply and self.now < self.silent_after:
            self.inbox.append(reply)

    def receive(self, max_messages=64):
        out, self.inbox = self.inbox, []
        return out

    def close(self):
        pass


def _run(cfg, link, source, seconds, stop_at=None):
    runner = ServiceRunner(cfg, source=source, transport=link)
    runner.session.request_engage()
    source.start(0.0)
    n = round(seconds * cfg.rate_hz)
    for k in range(n):
        now = k * cfg.dt
        link.now = now
        if stop_at is not None and now >= stop_at:
            runner.request_stop("test")
            if not runner.stop.park_sent and runner.cue_gain <= 0.0:
                runner.session.request_park()
                runner.stop.park_sent = True
        runner.tick(now, now)
    return runner


def _motion_lengths(protocol, frames, cfg):
    """The lengths the rig read from each motion frame (as it decodes them)."""
    out = []
    if protocol == "native":
        for _, data in frames:
            cmd = decode_command(data)
            if cmd.kind.name == "LENGTHS":
                out.append(cmd.lengths)
    elif protocol == "moog":
        for _, data in frames:
            mcw, values = decode_frame(data)
            if mcw is MCW.NEW_POSITION:
                out.append(inverse_kinematics(GEOM, cfg.moog.dof_to_pose(values)))
    else:
        dec = TemplateDecoder(TemplateFormat(cfg.template))
        lo, hi = cfg.template.value_range or GEOM.stroke
        top = TemplateFormat(cfg.template).max_value
        for _, data in frames:
            for ev in dec.feed_datagram(data):
                if ev.counts is not None:
                    out.append(lo + np.array(ev.counts) / top * (hi - lo))
    return np.array(out, dtype=np.float64)


def _worst(lengths, dt):
    v = np.diff(lengths, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    return float(np.abs(v).max()), float(np.abs(a).max())


MOOG_NARROW = MoogConfig(
    envelope=(
        (-0.15, 0.15),
        (-0.15, 0.15),
        (-0.178, 0.178),
        (-0.241, 0.259),
        (-0.15, 0.15),
        (-0.259, 0.259),
    )
)


@pytest.mark.parametrize(
    ("protocol", "rate", "over"),
    [
        ("moog", 60.0, {"moog": MOOG_NARROW}),
        ("template", 100.0, {"template": TemplateConfig(value_range=(0.86, 1.16))}),
    ],
    ids=["moog-envelope-0.15rad", "template-range-narrower-than-stroke"],
)
def test_narrow_codec_range_never_makes_the_rig_jump(protocol, rate, over):
    # The hold-then-jump: a codec that refuses setpoints the washout asks for (a
    # Moog envelope of +-0.15 rad against a 12 deg attitude channel, a template range
    # narrower than the stroke) used to be held and then jumped to in one frame (0.166 m in
    # one Moog frame, 0.063 m in one template frame). The limits now know what the codec
    # carries, so nothing is refused and every frame follows from the one before.
    base = ServiceConfig()
    cfg = replace(
        base,
        rate_hz=rate,
        link=replace(base.link, protocol=protocol),
        engage=replace(base.engage, soft_start_s=1.0),
        **over,
    )
    params = MockRigParams(ramp_speed=1.0, power_up_s=0.1)
    rig = make_mock_rig(protocol, GEOM, params, 0.0, cfg.moog, cfg.template)
    link = FrontEndLink(rig)
    runner = _run(cfg, link, RollSource(math.radians(20.0), period=6.0), 25.0)
    assert runner.session.phase.value == "running", runner.session.error
    summary = runner.summary()
    assert summary["codec_refusals"] == {}
    assert summary["pose_limited_ticks"] > 0  # the envelope did bind
    lengths = _motion_lengths(protocol, link.frames, cfg)
    assert len(lengths) > 10 * rate
    v, a = _worst(lengths[1:], cfg.dt)  # (the first is the first frame after the rig ramp)
    # Tolerances: float32 (Moog) or one count of the template's 16 bits over 0.30 m (4.6e-6
    # m: 2 q / dt^2 = 0.09 m/s^2 at 100 Hz).
    q = 1e-6 if protocol == "moog" else 0.30 / 65535
    assert v <= V_MAX + q / cfg.dt
    assert a <= A_MAX + 2 * q / cfg.dt**2


class RefusingCodec:
    """Wraps a codec and refuses motion frames while ``refuse`` is set (a codec whose
    envelope the limits do not know)."""

    def __init__(self, inner):
        self.inner, self.refuse = inner, False

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def motion(self, sp):
        if self.refuse:
            raise ProtocolError("pose outside the test envelope", reason="envelope")
        return self.inner.motion(sp)


def test_refused_setpoints_ramp_to_rest_and_the_chain_restarts_from_what_was_sent():
    base = ServiceConfig()
    cfg = replace(base, engage=replace(base.engage, soft_start_s=0.5))
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    link = FrontEndLink(rig)
    runner = ServiceRunner(cfg, source=RollSource(math.radians(10.0), 8.0), transport=link)
    codec = RefusingCodec(runner.codec)
    runner.codec = runner.session.codec = codec
    runner.session.request_engage()
    runner.source.start(0.0)
    for k in range(1500):
        now = k * cfg.dt
        link.now = now
        codec.refuse = 600 <= k < 700  # one second of refusals mid-motion
        runner.tick(now, now)
    summary = runner.summary()
    assert summary["codec_refusals"] == {"envelope": 100}
    lengths = _motion_lengths("native", link.frames, cfg)
    v, a = _worst(lengths, cfg.dt)
    # float32 on the wire: 4.8e-7 m at most between two frames.
    assert v <= V_MAX + 4.8e-7 / cfg.dt
    assert a <= A_MAX + 2 * 4.8e-7 / cfg.dt**2
    assert runner.session.phase.value == "running"


def test_gate_limits_frames_when_the_service_rate_limiter_is_off():
    # With [limits] rate_limiter = false, the gate is what keeps the rig within its limits.
    base = ServiceConfig()
    cfg = replace(
        base,
        limits=replace(base.limits, rate_limiter=False),
        engage=replace(base.engage, soft_start_s=0.2),
    )
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    link = FrontEndLink(rig)
    runner = _run(cfg, link, RollSource(math.radians(10.0), 2.0), 8.0)
    summary = runner.summary()
    assert summary["gate_interventions"].get("acceleration", 0) > 0
    lengths = _motion_lengths("native", link.frames, cfg)
    v, a = _worst(lengths, cfg.dt)
    assert v <= V_MAX + 4.8e-7 / cfg.dt
    assert a <= A_MAX + 2 * 4.8e-7 / cfg.dt**2


class StuckRig:
    """A native rig that acknowledges every command but never moves (its controller froze
    with the feedback still running)."""

    def __init__(self):
        self.rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), 0.0)
        self.stuck = False

    def handle_input(self, data, now):
        return self.rig.handle_input(data, now)

    def reply(self, now):
        from seacue.link.native import decode_feedback, encode_feedback

        fb = decode_feedback(self.rig.reply(now))
        if self.stuck:
            fb = replace(fb, lengths=tuple(GEOM.home_lengths.tolist()))
        return encode_feedback(fb)


def test_a_rig_that_does_not_follow_latches_a_following_error_fault():
    base = ServiceConfig()
    cfg = replace(base, engage=replace(base.engage, soft_start_s=0.5))
    stuck = StuckRig()
    link = FrontEndLink(stuck)
    runner = ServiceRunner(cfg, source=RollSource(math.radians(10.0), 6.0), transport=link)
    runner.session.request_engage()
    runner.source.start(0.0)
    fault_k = None
    for k in range(1200):
        now = k * cfg.dt
        link.now = now
        stuck.stuck = k >= 400
        runner.tick(now, now)
        if runner.session.phase.value == "fault" and fault_k is None:
            fault_k = k
    assert fault_k is not None, "no fault for a rig that stopped following"
    assert "following error" in runner.session.error
    # The error grows past 0.02 m within a second of motion at 10 deg, then 0.5 s more.
    assert 400 < fault_k < 400 + 250


def test_a_rig_that_follows_shows_a_small_following_error():
    base = ServiceConfig()
    cfg = replace(base, engage=replace(base.engage, soft_start_s=0.5))
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    runner = _run(cfg, FrontEndLink(rig), RollSource(math.radians(10.0), 6.0), 12.0)
    assert runner.session.phase.value == "running"
    # The mock rig's servo lag (20 ms) against the model's 50 ms: a few millimetres.
    assert runner.summary()["following_error_max_m"] < 0.01


def test_foreign_seq_latches_another_host_fault():
    from seacue.link.codec import RigStatus, Setpoint, StatusState
    from seacue.link.nativecodec import NativeCodec
    from seacue.link.session import RigSession

    s = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0)
    s.request_engage()
    neutral = Setpoint.neutral(GEOM)
    ok = RigStatus(StatusState.ENGAGED, "ENGAGED", seq=1)
    s.tick(0.0, neutral, [RigStatus(StatusState.PARKED, "PARKED", seq=1)])
    s.tick(0.01, neutral, [])
    s.tick(0.02, neutral, [ok])
    assert s.phase.value in ("soft_start", "running")
    s.tick(0.03, neutral, [replace(ok, seq=99, foreign=True)])
    assert s.phase.value == "fault" and "another host" in s.error


def test_repeated_stroke_rejections_latch_a_fault():
    from seacue.link.codec import RigStatus, Setpoint, StatusState
    from seacue.link.nativecodec import NativeCodec
    from seacue.link.session import RigSession

    s = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0)
    s.request_engage()
    neutral = Setpoint.neutral(GEOM)
    st = RigStatus(StatusState.ENGAGED, "ENGAGED")
    s.tick(0.0, neutral, [RigStatus(StatusState.PARKED, "PARKED")])
    s.tick(0.01, neutral, [])
    s.tick(0.02, neutral, [st])
    bad = replace(st, faults=("OUT_OF_STROKE",), fault_bits=1)
    s.tick(0.03, neutral, [bad])
    s.tick(0.04, neutral, [bad])
    assert s.phase.value == "running"  # two are not yet a pattern
    s.tick(0.05, neutral, [bad])
    assert s.phase.value == "fault" and "OUT_OF_STROKE" in s.error
    assert s.rig_faults["OUT_OF_STROKE"] == 3


class BrokenWashout:
    """Raises on a chosen step (a bug in a stage of the chain)."""

    def __init__(self, inner, at):
        self.inner, self.at, self.k = inner, at, 0

    def reset(self):
        self.inner.reset()

    def step(self, f, w, euler=None):
        self.k += 1
        if self.k == self.at:
            raise ZeroDivisionError("a stage divided by zero")
        return self.inner.step(f, w, euler)


def test_an_exception_in_a_tick_fades_to_neutral_and_parks():
    # run() on the real clock against the in-process rig (3 s of motion at 100 Hz).
    import time

    base = ServiceConfig()
    cfg = replace(
        base,
        duration_s=20.0,
        send_thread=False,
        engage=replace(base.engage, soft_start_s=0.5, park_fade_s=0.5),
    )
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), time.monotonic())

    class ClockLink(FrontEndLink):
        def send(self, data):
            self.now = time.monotonic()
            super().send(data)

    link = ClockLink(rig)
    runner = ServiceRunner(cfg, source=RollSource(math.radians(8.0), 5.0), transport=link)
    runner.washout = BrokenWashout(runner.washout, at=250)
    res = runner.run()
    assert res["exit_code"] == ExitCode.FAULT
    assert res["error"].startswith("ZeroDivisionError")
    assert res["rig_final_state"] == "PARKED"
    assert res["phases"][-3:] == ["park_fade", "parking", "parked"]
    lengths = _motion_lengths("native", link.frames, cfg)
    v, a = _worst(lengths, cfg.dt)
    assert v <= V_MAX + 4.8e-7 / cfg.dt and a <= A_MAX + 2 * 4.8e-7 / cfg.dt**2


def test_silent_rig_after_a_fault_ends_the_run_promptly_with_an_honest_state():
    import time

    base = ServiceConfig()
    cfg = replace(
        base,
        duration_s=30.0,
        send_thread=False,
        engage=replace(base.engage, soft_start_s=0.5, park_timeout_s=20.0),
    )
    t0 = time.monotonic()
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), t0)

    class DyingLink(FrontEndLink):
        def send(self, data):
            self.now = time.monotonic()
            super().send(data)

    link = DyingLink(rig)
    link.silent_after = t0 + 3.0  # the rig dies 3 s in (engaged and moving by then)
    runner = ServiceRunner(cfg, source=RollSource(math.radians(8.0), 5.0), transport=link)
    res = runner.run()
    ended = time.monotonic() - t0
    assert res["exit_code"] == ExitCode.FAULT
    assert "no rig feedback" in res["session_error"]
    # Fault after 0.5 s of silence, then 3 feedback timeouts (1.5 s): about 5 s in all, far
    # from the 20 s park timeout (3 s of margin for a loaded machine).
    assert ended < 3.0 + 0.5 + 1.5 + 3.0
    assert res["rig_final_state"] == "UNKNOWN"
    assert res["rig_last_seen_state"] == "ENGAGED"
    assert res["rig_last_seen_age_s"] >= 1.5


def test_jog_refuses_amplitudes_outside_the_workspace_and_moves_one_actuator():
    from seacue.service.jog import jog_cue

    band = (GEOM.stroke[0] + 0.005, GEOM.stroke[1] - 0.005)
    with pytest.raises(ConfigError, match="leaves the workspace"):
        jog_cue(GEOM, band, dof="heave", amplitude=0.5, period_s=10.0)
    with pytest.raises(ConfigError, match="either a DOF"):
        jog_cue(GEOM, band)
    path = jog_cue(GEOM, band, actuator=3, amplitude_m=0.02, period_s=10.0)
    lengths = inverse_kinematics(GEOM, path(2.5))  # a quarter period: the crest
    want = GEOM.home_lengths.copy()
    want[2] += 0.02
    np.testing.assert_allclose(lengths, want, atol=1e-9)  # (Newton FK tolerance)


def test_link_key_file_selects_native_protocol_v2(tmp_path):
    from seacue.rigsim.native import MockRig
    from seacue.wire import load_key

    key_file = tmp_path / "rig.key"
    key_file.write_text("00112233445566778899aabbccddeeff" * 2 + "\n")
    key_file.chmod(0o600)
    base = ServiceConfig()
    cfg = replace(
        base,
        link=replace(base.link, key_file=str(key_file)),
        engage=replace(base.engage, soft_start_s=0.5),
    )
    rig = MockRig(GEOM, MockRigParams(ramp_speed=1.0), 0.0, key=load_key(key_file))
    link = FrontEndLink(rig)
    runner = _run(cfg, link, RollSource(math.radians(5.0), 6.0), 4.0)
    assert runner.codec.version == 2
    assert all(data[:4] == b"SQC2" and len(data) == 60 for _, data in link.frames)
    assert runner.session.phase.value == "running" and rig.receiver.rejected_total == 0


class ChunkedSerialLink(FrontEndLink):
    """A serial line to the native mock rig: the feedback arrives as a byte stream cut into
    7-byte pieces (a serial port returns whatever bytes have arrived)."""

    def receive(self, max_messages=64):
        stream = b"".join(super().receive())
        return [stream[i : i + 7] for i in range(0, len(stream), 7)]


def test_native_feedback_over_a_serial_byte_stream_is_framed():
    base = ServiceConfig()
    cfg = replace(
        base,
        link=replace(base.link, url="serial:///dev/ttyUSB0?baud=115200"),
        engage=replace(base.engage, soft_start_s=0.5),
    )
    rig = make_mock_rig("native", GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    runner = _run(cfg, ChunkedSerialLink(rig), RollSource(math.radians(5.0), 6.0), 4.0)
    assert runner.session.phase.value == "running", runner.session.error
    assert runner.codec.accepted > 300 and dict(runner.codec.rejected) == {}
