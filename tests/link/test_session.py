"""RigSession: the host-side engage / soft start / run / park sequence on every codec, against
the in-process mock rigs in simulated time; fault latch and feedback watchdog."""

import math

import numpy as np
import pytest

from seacue.link.codec import RigCodec, RigStatus, Setpoint, StatusState
from seacue.link.moog import MoogCodec, MoogConfig, MoogState
from seacue.link.native import RigState
from seacue.link.nativecodec import NativeCodec
from seacue.link.session import Phase, RigSession
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.platform import StewartGeometry, inverse_kinematics
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.moog import MoogMockRig
from seacue.rigsim.native import MockRig
from seacue.rigsim.template import TemplateMockRig

GEOM = StewartGeometry.default()
DT = 1 / 60
PARAMS = MockRigParams(ramp_speed=0.5, power_up_s=0.1, timeout_s=0.2)


def _live(t):
    # A gentle motion well inside the workspace.
    return Setpoint.from_pose(
        GEOM, [0.03 * math.sin(t), 0, 0.02 * math.sin(0.7 * t), 0.05 * math.sin(0.9 * t), 0, 0]
    )


def _loop(session, rig, t0, t1, sent, deliver=True):
    t = t0
    statuses = []
    while t < t1:
        data = session.tick(t, _live(t), statuses)
        if data and deliver:
            rig.handle_input(data, t)
            sent.append((t, data))
        reply = rig.reply(t)
        statuses = session.codec.decode(reply) if reply and deliver else []
        t += DT
    return t


@pytest.mark.parametrize("protocol", ["native", "moog", "template"])
def test_full_life_cycle(protocol):
    if protocol == "native":
        codec: RigCodec = NativeCodec(GEOM)
        rig = MockRig(GEOM, PARAMS, 0.0)
    elif protocol == "moog":
        codec = MoogCodec(MoogConfig(), GEOM)
        rig = MoogMockRig(GEOM, PARAMS, MoogConfig(), 0.0)
    else:
        codec = TemplateCodec(TemplateConfig(), GEOM.stroke, geometry=GEOM)
        rig = TemplateMockRig(GEOM, PARAMS, codec, 0.0)
    assert isinstance(codec, RigCodec)
    # ramp_speed only matters without feedback (template): 0.5 m/s ramps the 0.19 m from the
    # park lengths to neutral in 0.39 s, inside engage_time_s.
    s = RigSession(codec, GEOM, soft_start_s=2.0, engage_time_s=0.5, ramp_speed=0.5)
    sent = []
    t = _loop(s, rig, 0.0, 0.5, sent)
    assert s.phase is Phase.READY
    s.request_engage()
    t = _loop(s, rig, t, t + 2.0, sent)
    assert s.phase is Phase.SOFT_START
    t = _loop(s, rig, t, t + 2.5, sent)
    assert s.phase is Phase.RUNNING
    t = _loop(s, rig, t, t + 1.0, sent)
    # Tracking the live setpoint (one tick and the servo lag behind).
    np.testing.assert_allclose(rig.lengths, _live(t).lengths, atol=5e-3)
    s.request_park()
    t = _loop(s, rig, t, t + 2.0, sent)
    assert s.phase is Phase.PARKED and rig.parked
    phases = [p for _, p in s.transitions]
    assert phases == [
        Phase.CONNECTING,
        Phase.READY,
        Phase.ENGAGING,
        Phase.SOFT_START,
        Phase.RUNNING,
        Phase.PARKING,
        Phase.PARKED,
    ]
    assert s.error is None


def test_soft_start_fades_in_without_a_step():
    codec = NativeCodec(GEOM)
    rig = MockRig(GEOM, PARAMS, 0.0)
    s = RigSession(codec, GEOM, soft_start_s=3.0)
    sent = []
    t = _loop(s, rig, 0.0, 0.2, sent)
    s.request_engage()
    t = _loop(s, rig, t, t + 6.0, sent)
    from seacue.link.native import Kind, decode_command

    cmds = [decode_command(d) for _, d in sent]
    lengths = np.array([c.lengths for c in cmds if c.kind is Kind.LENGTHS])
    # No step between consecutive commands larger than the live motion's own rate plus the
    # fade's pi/(2T) times the distance from neutral (here well under 1 mm per 60 Hz tick).
    assert np.max(np.abs(np.diff(lengths, axis=0))) < 1e-3
    np.testing.assert_allclose(lengths[0], GEOM.home_lengths, atol=1e-6)


def test_faults_latch_and_stale_feedback_parks():
    # Feedback stops (rig unplugged): the session latches FAULT and sends PARK.
    codec = NativeCodec(GEOM)
    rig = MockRig(GEOM, PARAMS, 0.0)
    s = RigSession(codec, GEOM, soft_start_s=1.0, feedback_timeout_s=0.3)
    sent = []
    t = _loop(s, rig, 0.0, 0.2, sent)
    s.request_engage()
    t = _loop(s, rig, t, t + 3.0, sent)
    assert s.phase is Phase.RUNNING
    t = _loop(s, rig, t, t + 0.5, sent, deliver=False)
    assert s.phase is Phase.FAULT and "no rig feedback" in s.error
    from seacue.link.native import Kind, decode_command

    assert decode_command(s.tick(t, _live(t), [])).kind is Kind.PARK
    s.reset(t)
    assert s.phase is Phase.CONNECTING
    # A rig in FAULT latches the session's FAULT too (Moog watchdog on a silent host).
    mcodec = MoogCodec(MoogConfig(), GEOM)
    mrig = MoogMockRig(GEOM, PARAMS, MoogConfig(), 0.0)
    ms = RigSession(mcodec, GEOM, soft_start_s=1.0)
    t = _loop(ms, mrig, 0.0, 0.3, sent)
    ms.request_engage()
    t = _loop(ms, mrig, t, t + 3.0, sent)
    assert mrig.state is MoogState.ENGAGED
    mrig.advance(t + 0.5)  # the host goes quiet for longer than the MBC's watchdog
    ms.tick(t + 0.5, _live(t), mcodec.decode(mrig.reply(t + 0.5)))
    assert ms.phase is Phase.FAULT and "FAULT2" in ms.error and "WATCHDOG" in ms.error
    # A non-finite live setpoint is never sent: HOLD with the last safe lengths.
    ns = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0)
    nrig = MockRig(GEOM, PARAMS, 0.0)
    t = _loop(ns, nrig, 0.0, 0.1, [])
    ns.request_engage()
    t = _loop(ns, nrig, t, t + 2.0, [])
    assert ns.phase is Phase.RUNNING and nrig.state is RigState.ENGAGED
    bad = Setpoint([np.nan, 0, 0, 0, 0, 0], np.full(6, np.nan))
    cmd = decode_command(ns.tick(t, bad, []))
    assert cmd.kind is Kind.HOLD and np.all(np.isfinite(cmd.lengths))
    np.testing.assert_allclose(cmd.lengths, inverse_kinematics(GEOM, _live(t - DT).pose), atol=1e-6)


# -- the session notices a rig that stops following it --------------------------------------


def _native_running(params=PARAMS, feedback_timeout_s=0.5):
    codec = NativeCodec(GEOM)
    rig = MockRig(GEOM, params, 0.0)
    s = RigSession(codec, GEOM, soft_start_s=0.5, feedback_timeout_s=feedback_timeout_s)
    t = _loop(s, rig, 0.0, 0.2, [])
    s.request_engage()
    t = _loop(s, rig, t, t + 2.0, [])
    assert s.phase is Phase.RUNNING and rig.state is RigState.ENGAGED
    return s, rig, t


def _loop_lost_commands(session, rig, t0, t1):
    """Commands lost on the way to the rig; its feedback still arrives."""
    t = t0
    while t < t1:
        rig.advance(t)
        statuses = session.codec.decode(rig.reply(t))
        session.tick(t, _live(t), statuses)
        t += DT
    return t


def test_rig_that_times_out_and_parks_latches_fault_and_is_not_re_engaged():
    # 0.3 s of lost commands: the native rig times out (0.2 s) and parks with
    # COMMAND_TIMEOUT while its feedback still arrives. The session must latch FAULT and
    # send PARK, so the rig does not re-engage by itself on the next LENGTHS.
    from seacue.link.native import Kind, decode_command

    s, rig, t = _native_running()
    t = _loop_lost_commands(s, rig, t, t + 0.3)
    assert s.phase is Phase.FAULT
    assert s.error.startswith("rig reports PARKING COMMAND_TIMEOUT while the session is")
    sent = []
    t = _loop(s, rig, t, t + 3.0, sent)
    assert {decode_command(d).kind for _, d in sent} == {Kind.PARK}
    assert [x.name for _, x in rig.transitions] == [
        "PARKED",
        "ENGAGING",
        "ENGAGED",
        "PARKING",
        "PARKED",
    ]


def test_rig_that_answers_but_applies_nothing_latches_fault():
    # A rig whose own timeout is longer than the session's feedback timeout stays ENGAGED
    # while no command reaches it; its seq stops advancing, which the session must notice.
    s, rig, t = _native_running(MockRigParams(ramp_speed=0.5, timeout_s=5.0), 0.3)
    seq = rig.applied_seq
    t0 = t
    t = _loop_lost_commands(s, rig, t, t + 0.4)
    assert s.phase is Phase.FAULT and rig.state is RigState.ENGAGED
    assert f"seq stays at {seq}" in s.error
    # Latched after the feedback timeout (0.3 s), within one tick of it (plus the tick in
    # which the last applied command's feedback arrived).
    t_fault = s.transitions[-1][0]
    assert 0.3 < t_fault - t0 <= 0.3 + 2 * DT + 1e-9


def test_engaged_status_with_command_timeout_latches_fault():
    s = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0)
    live = Setpoint.neutral(GEOM)
    parked = RigStatus(StatusState.PARKED, "PARKED", seq=1)
    s.tick(0.0, live, [parked])
    s.request_engage()
    s.tick(0.02, live, [parked])
    s.tick(0.04, live, [RigStatus(StatusState.ENGAGED, "ENGAGED", seq=2)])
    assert s.phase is Phase.RUNNING
    timed_out = RigStatus(StatusState.ENGAGED, "ENGAGED", ("COMMAND_TIMEOUT",), 4, seq=3)
    s.tick(0.06, live, [timed_out])
    assert s.phase is Phase.FAULT and "COMMAND_TIMEOUT" in s.error


# -- reset forgets everything from before the fault ------------------------------------------


def test_reset_forgets_requests_and_old_status():
    from seacue.link.native import Kind, decode_command

    codec = NativeCodec(GEOM)
    s = RigSession(codec, GEOM, soft_start_s=1.0, feedback_timeout_s=0.5)
    live = Setpoint.from_pose(GEOM, [0, 0, -0.05, 0.1, 0, 0])
    engaged = RigStatus(StatusState.ENGAGED, "ENGAGED")
    s.tick(0.0, live, [RigStatus(StatusState.PARKED, "PARKED")])
    s.request_engage()
    s.tick(0.1, live)
    t = 0.15
    while t < 2.0:
        s.tick(t, live, [engaged])
        t += 0.05
    assert s.phase is Phase.RUNNING
    s.request_engage()  # an operator's double click while running
    while s.phase is not Phase.FAULT:  # the rig goes silent
        s.tick(t, live)
        t += 0.05
    s.reset(t)
    assert s.phase is Phase.CONNECTING and s.status is None
    # No status since the reset: the session stays CONNECTING and sends no LENGTHS.
    kinds = set()
    for _ in range(8):
        kinds.add(decode_command(s.tick(t, live)).kind)
        t += 0.05
    assert s.phase is Phase.CONNECTING and kinds == {Kind.HOLD}
    # A fresh status: READY, but the request from before the fault is gone.
    s.tick(t, live, [RigStatus(StatusState.PARKED, "PARKED")])
    t += 0.05
    s.tick(t, live)
    assert s.phase is Phase.READY
    # A status received in the tick that starts ENGAGING does not confirm it; one after does.
    s.request_engage()
    t += 0.05
    s.tick(t, live, [engaged])
    t += 0.05
    s.tick(t, live)
    assert s.phase is Phase.ENGAGING
    s.tick(t + 0.05, live, [engaged])
    assert s.phase is Phase.SOFT_START


def test_entering_fault_drops_a_pending_park_or_engage_request():
    s = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0, feedback_timeout_s=0.2)
    live = Setpoint.neutral(GEOM)
    s.tick(0.0, live, [RigStatus(StatusState.PARKED, "PARKED")])
    s.request_engage()
    s.tick(0.1, live)
    s.tick(0.5, live)  # silent for 0.4 s: FAULT
    assert s.phase is Phase.FAULT
    s.request_engage()  # pressed while faulted
    s.reset(0.6)
    s.tick(0.7, live, [RigStatus(StatusState.PARKED, "PARKED")])
    s.tick(0.8, live, [RigStatus(StatusState.PARKED, "PARKED")])
    assert s.phase is Phase.READY
    s.tick(0.9, live, [RigStatus(StatusState.PARKED, "PARKED")])
    assert s.phase is Phase.READY  # still waiting for a new request


# -- parking with feedback --------------------------------------------------------------------


def test_silent_rig_while_parking_latches_fault_and_keeps_sending_park():
    from seacue.link.native import Kind, decode_command

    s, rig, t = _native_running(feedback_timeout_s=0.3)
    s.request_park()
    t = _loop(s, rig, t, t + 0.1, [])
    assert s.phase is Phase.PARKING
    kinds = []
    t0 = t
    while t < t0 + 0.5:  # the rig goes silent while parking
        kinds.append(decode_command(s.tick(t, _live(t), [])).kind)
        t += DT
    assert s.phase is Phase.FAULT and s.error.endswith("while parking")
    assert set(kinds) == {Kind.PARK}


def test_parked_needs_a_status_received_while_parking():
    # A PARKED status from before the park request (the rig had not started to engage yet)
    # does not end PARKING: the rig may be engaging on the last engage command.
    s = RigSession(NativeCodec(GEOM), GEOM, soft_start_s=0.0)
    live = Setpoint.neutral(GEOM)
    parked = RigStatus(StatusState.PARKED, "PARKED")
    s.tick(0.0, live, [parked])
    s.request_engage()
    s.tick(0.02, live, [parked])
    s.tick(0.04, live, [parked])
    s.request_park()
    s.tick(0.06, live, [parked])
    s.tick(0.08, live)
    assert s.phase is Phase.PARKING
    s.tick(0.10, live, [RigStatus(StatusState.PARKING, "PARKING")])
    s.tick(0.12, live, [parked])
    assert s.phase is Phase.PARKED


# -- without feedback: ramps at a bounded speed ----------------------------------------------


class _Recording(TemplateCodec):
    """A template codec that records the setpoints it encodes, by method."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.log = []

    def engage(self, sp):
        self.log.append(("engage", sp))
        return super().engage(sp)

    def motion(self, sp):
        self.log.append(("motion", sp))
        return super().motion(sp)

    def park(self, sp):
        self.log.append(("park", sp))
        return super().park(sp)


@pytest.mark.parametrize("stop", ["<255><255>E", ""])
def test_template_engage_and_park_ramp_at_the_ramp_speed(stop):
    from seacue.link.template import TemplateDecoder

    cfg = TemplateConfig(stop=stop)
    codec = _Recording(cfg, GEOM.stroke, geometry=GEOM)
    s = RigSession(codec, GEOM, soft_start_s=1.0, engage_time_s=0.5)
    assert s.ramp_speed == 0.02  # the default: the MCIS soft-start rate [m/s]
    live = Setpoint.from_pose(GEOM, [0, 0, -0.12, 0, 0, 0])  # raised 12 cm
    dec = TemplateDecoder(codec.format)
    frames = []  # (phase, lengths read back by the controller, or "stop")
    t = 0.0
    s.tick(t, live)
    s.request_engage()
    while s.phase is not Phase.PARKED and t < 40.0:
        if t >= 14.0 and s.phase is Phase.RUNNING:
            s.request_park()
        for ev in dec.feed_datagram(s.tick(t, live)):
            frames.append((s.phase, "stop" if ev.kind == "stop" else codec.values(ev.counts)))
        t += DT
    assert s.phase is Phase.PARKED
    phases = [p for _, p in s.transitions]
    assert phases[2:] == [
        Phase.ENGAGING,
        Phase.SOFT_START,
        Phase.RUNNING,
        Phase.PARKING,
        Phase.PARKED,
    ]
    lengths = np.array([f for _, f in frames if not isinstance(f, str)])
    # The first frame is at the park lengths, the frames just before the park end too.
    res = (GEOM.stroke[1] - GEOM.stroke[0]) / 65535  # 16-bit resolution [m]
    np.testing.assert_allclose(lengths[0], GEOM.park_lengths, atol=res)
    np.testing.assert_allclose(lengths[-1], GEOM.park_lengths, atol=res)
    # During the ramps no actuator moves faster than the ramp speed: 0.02 m/s times one
    # tick, plus one count of quantisation on each of the two frames.
    ramp = [
        i
        for i, (ph, f) in enumerate(frames)
        if ph in (Phase.ENGAGING, Phase.PARKING, Phase.PARKED) and not isinstance(f, str)
    ]
    idx = [i for i in ramp if i - 1 in ramp]
    steps = np.abs(lengths[idx] - lengths[[i - 1 for i in idx]])
    assert len(idx) > 800  # ~10 s of engage ramp and ~10 s of park ramp at 60 Hz
    assert np.max(steps) <= 0.02 * DT + 2 * res
    # Nothing anywhere in the run jumps more than the soft start's own rate allows
    # (pi / (2 T) * 0.12 m over one tick, T = 1 s): no one-frame step to an end stop.
    assert np.max(np.abs(np.diff(lengths, axis=0))) < np.pi / 2 * 0.12 * DT + 2 * res
    # The stop string goes out only after the ramp (and with no stop string, the park frame
    # is at the geometry's park lengths, not at the range's low end).
    kinds = [k for k, _ in codec.log]
    assert kinds.count("park") == 1 and kinds[-1] == "park"
    if stop:
        assert frames[-1][1] == "stop" and all(not isinstance(f, str) for _, f in frames[:-1])
    # Each ramp setpoint's pose is the forward kinematics of its lengths (to the FK tolerance).
    for kind, sp in codec.log:
        if kind in ("engage", "motion"):
            np.testing.assert_allclose(inverse_kinematics(GEOM, sp.pose), sp.lengths, atol=1e-9)
