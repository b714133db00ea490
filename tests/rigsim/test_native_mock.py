"""The mock rig: its state machine with simulated time, and the real process over loopback."""

import json
import signal
import socket
import struct
import time

import numpy as np
import pytest

from seacue.link.native import (
    Command,
    Fault,
    Kind,
    RigState,
    decode_feedback,
    encode_command,
)
from seacue.platform import StewartGeometry
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.native import MockRig
from seacue.rigsim.process import MockRigProcess

GEOM = StewartGeometry.default()
HOME = tuple(GEOM.home_lengths.tolist())


def _cmd(seq, lengths=HOME, kind=Kind.LENGTHS):
    return encode_command(Command(seq, seq * 10_000, kind, tuple(lengths)))


def _drive(rig, t0, t1, seq, dt=0.01, lengths=HOME):
    t = t0
    while t < t1 - 1e-12:
        seq += 1
        rig.handle(_cmd(seq, lengths), t)
        t += dt
    return t, seq


def test_parked_until_first_valid_lengths_then_engages_at_ramp_speed():
    p = MockRigParams()
    rig = MockRig(GEOM, p, 0.0)
    assert rig.feedback(0.5).state is RigState.PARKED
    np.testing.assert_allclose(rig.feedback(0.5).lengths, GEOM.park_lengths, atol=1e-6)
    rig.handle(b"garbage", 0.5)
    assert rig.state is RigState.PARKED
    fb = rig.feedback(0.5)
    assert fb.faults & Fault.REJECTED_PACKET and fb.rejected == 1
    assert not rig.feedback(0.5).faults & Fault.REJECTED_PACKET  # event bit cleared
    t, seq = _drive(rig, 1.0, 1.5, 0)
    assert rig.state is RigState.ENGAGING
    # Ramp speed 0.1 m/s: after 0.5 s (less one 10 ms step) each actuator rose ~0.049 m.
    rise = np.array(rig.feedback(t).lengths) - GEOM.park_lengths
    np.testing.assert_allclose(rise, 0.1 * (t - 1.0), atol=2e-3)
    distance = float(np.max(GEOM.home_lengths - GEOM.park_lengths))
    t, seq = _drive(rig, t, 1.0 + distance / 0.1 + 0.3, seq)
    assert rig.state is RigState.ENGAGED
    np.testing.assert_allclose(rig.feedback(t).lengths, HOME, atol=1e-6)
    assert rig.feedback(t).seq == seq


def test_timeout_parks_with_fault_and_park_command_parks_without():
    rig = MockRig(GEOM, MockRigParams(timeout_s=0.2, ramp_speed=1.0), 0.0)
    t, seq = _drive(rig, 0.0, 1.0, 0)
    assert rig.state is RigState.ENGAGED
    rig.advance(t + 0.15)
    assert rig.state is RigState.ENGAGED
    rig.advance(t + 0.25)
    fb = rig.feedback(t + 0.25)
    assert fb.state is RigState.PARKING and fb.faults & Fault.COMMAND_TIMEOUT
    rig.advance(t + 2.0)
    assert rig.state is RigState.PARKED
    assert rig.feedback(t + 2.0).faults & Fault.COMMAND_TIMEOUT  # latched while parked
    # Engaging again clears it; a PARK command parks without the fault.
    t, seq = _drive(rig, t + 2.0, t + 3.0, seq)
    assert rig.state is RigState.ENGAGED and not rig.feedback(t).faults
    rig.handle(_cmd(seq + 1, kind=Kind.PARK), t)
    rig.advance(t + 2.0)
    fb = rig.feedback(t + 2.0)
    assert fb.state is RigState.PARKED and fb.faults == Fault.NONE


def test_out_of_stroke_is_rejected_not_clamped():
    rig = MockRig(GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    t, seq = _drive(rig, 0.0, 1.0, 0)
    bad = list(HOME)
    bad[2] = GEOM.stroke[1] + 0.001
    assert rig.handle(_cmd(seq + 1, bad), t) is None
    fb = rig.feedback(t + 0.05)
    assert fb.faults & Fault.OUT_OF_STROKE
    assert fb.seq == seq  # not applied
    np.testing.assert_allclose(fb.lengths, HOME, atol=1e-6)


def test_servo_respects_velocity_and_acceleration_limits():
    rig = MockRig(GEOM, MockRigParams(ramp_speed=1.0), 0.0)
    t, seq = _drive(rig, 0.0, 1.0, 0)
    step = np.array(HOME) + 0.15
    prev = np.array(rig.feedback(t).lengths)
    vel = []
    faults = Fault.NONE
    for _ in range(100):
        seq += 1
        rig.handle(_cmd(seq, step), t)
        t += 0.005
        fb = rig.feedback(t)
        faults |= fb.faults
        cur = np.array(fb.lengths)
        vel.append((cur - prev) / 0.005)
        prev = cur
    vel = np.array(vel)
    assert np.max(np.abs(vel)) <= GEOM.max_velocity + 1e-9
    assert np.max(np.abs(np.diff(vel, axis=0))) / 0.005 <= GEOM.max_acceleration + 1e-6
    assert faults & Fault.VELOCITY_LIMIT
    np.testing.assert_allclose(prev, step, atol=1e-3)


def _recv_all(sock, timeout=0.5):
    out = []
    sock.settimeout(timeout)
    try:
        while True:
            out.append(decode_feedback(sock.recv(2048)))
            sock.settimeout(0.0)
    except (TimeoutError, BlockingIOError):
        pass
    return out


def _recv_timed(sock, duration):
    """Feedback received for ``duration`` [s], with arrival times [s]: the kernel's receive
    time stamps (SO_TIMESTAMPNS) where available, else the monotonic clock on return."""
    stamp = hasattr(socket, "SO_TIMESTAMPNS")
    if stamp:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_TIMESTAMPNS, 1)
    out, times = [], []
    t_end = time.monotonic() + duration
    while (left := t_end - time.monotonic()) > 0:
        sock.settimeout(left)
        try:
            data, anc, _flags, _addr = sock.recvmsg(2048, socket.CMSG_SPACE(16))
        except TimeoutError:
            break
        t = time.monotonic()
        for level, kind, raw in anc:
            if stamp and level == socket.SOL_SOCKET and kind == socket.SCM_TIMESTAMPNS:
                sec, ns = struct.unpack("qq", raw[:16])
                t = sec + ns * 1e-9
        out.append(decode_feedback(data))
        times.append(t)
    return out, np.array(times)


@pytest.mark.slow
def test_mock_rig_process_over_loopback():
    with MockRigProcess(
        ["--timeout", "0.2", "--ramp-speed", "0.5", "--json"], capture_stdout=True
    ) as rig:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.bind(("127.0.0.1", 0))
        addr = ("127.0.0.1", rig.port)
        sock.sendto(b"hello", addr)
        fb = _recv_all(sock)[0]
        assert fb.state is RigState.PARKED and fb.faults & Fault.REJECTED_PACKET
        seq = 0
        states = set()
        t_end = time.monotonic() + 1.5
        while time.monotonic() < t_end:
            seq += 1
            sock.sendto(_cmd(seq), addr)
            time.sleep(0.01)
            states |= {f.state for f in _recv_all(sock, 0.0)}
        assert {RigState.ENGAGING, RigState.ENGAGED} <= states
        fbs = _recv_all(sock, 0.1)
        assert fbs[-1].state is RigState.ENGAGED
        np.testing.assert_allclose(fbs[-1].lengths, HOME, atol=1e-4)
        # Silence: unsolicited feedback keeps coming, at least every 50 ms (DESIGN), and
        # reports the timeout.
        later, arrivals = _recv_timed(sock, 0.5)
        assert len(later) >= 10
        gaps = np.diff(arrivals)
        # The mock sends every 20 ms (feedback_period_s); the contract is 50 ms. The arrival
        # times are the kernel's receive time stamps where the OS gives them (so the test's
        # own scheduling does not count), and 5 ms of slack covers the mock process being
        # scheduled late on a shared 2-core machine.
        assert np.max(gaps) <= 0.050 + 0.005, np.round(gaps, 4)
        assert later[-1].state in (RigState.PARKING, RigState.PARKED)
        assert later[-1].faults & Fault.COMMAND_TIMEOUT
        code = rig.stop()
    assert code == 0
    summary = json.loads(rig.stdout)
    assert summary["final_state"] == "PARKED"
    assert summary["rejected_by_reason"] == {"size": 1}
    assert summary["accepted"] == seq


def test_parked_rig_forgets_the_last_seq_after_a_second():
    # A host that restarts counts again from 1; a rig parked for 1 s listens to it.
    rig = MockRig(GEOM, MockRigParams(timeout_s=0.2), 0.0)
    assert rig.handle(_cmd(216_000), 0.0) is not None  # an hour at 60 Hz
    rig.advance(5.0)  # timed out, parked (from low in the ramp: well within 5 s)
    parked_at = rig.transitions[-1][0]
    assert rig.state is RigState.PARKED and parked_at < 4.0
    # Less than a second after parking, an old seq is still stale.
    early = MockRig(GEOM, MockRigParams(timeout_s=0.2), 0.0)
    early.handle(_cmd(216_000), 0.0)
    early.advance(parked_at + 0.5)
    assert early.state is RigState.PARKED and early.handle(_cmd(1), parked_at + 0.5) is None
    assert early.receiver.rejected["stale"] == 1
    # A second or more after parking: the new host's first command engages the rig.
    assert rig.handle(_cmd(1), parked_at + 1.0) is not None
    assert rig.state is RigState.ENGAGING and rig.receiver.last_seq == 1
    # ... and the ordering then holds again from there.
    assert rig.handle(_cmd(1), parked_at + 1.01) is None
    assert rig.handle(_cmd(2), parked_at + 1.02) is not None


def test_feedback_time_stamps_are_distinct():
    # Replies to datagrams handled at one instant carry distinct t_us (a host drops exact
    # repeats of t_us and seq).
    rig = MockRig(GEOM, MockRigParams(), 0.0)
    stamps = [rig.feedback(0.5).t_us for _ in range(3)]
    assert stamps == [500_000, 500_001, 500_002]
    assert rig.feedback(0.6).t_us == 600_000


@pytest.mark.slow
@pytest.mark.parametrize("second", [signal.SIGTERM, signal.SIGINT], ids=["TERM", "INT"])
def test_second_signal_while_shutting_down_still_exits_zero(second):
    # SIGINT parks (a parked rig: at once) and exits; a second signal shortly after (two
    # Ctrl-C, a supervisor's SIGTERM) lands while the process shuts down and must not kill it.
    for delay in (0.0, 0.01, 0.03):
        rig = MockRigProcess(["--json"], capture_stdout=True)
        rig.proc.send_signal(signal.SIGINT)
        time.sleep(delay)
        if rig.proc.poll() is None:
            rig.proc.send_signal(second)
        code = rig.stop()
        assert code == 0, (delay, second.name, rig.stderr[-500:])
        assert json.loads(rig.stdout)["final_state"] == "PARKED"
        assert "Traceback" not in rig.stderr


@pytest.mark.slow
def test_datagrams_are_answered_but_not_applied_while_parking():
    with MockRigProcess(["--json"], capture_stdout=True) as rig:
        addr = ("127.0.0.1", rig.port)
        host = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        host.bind(("127.0.0.1", 0))
        seq = 0
        for _ in range(40):  # 0.4 s of LENGTHS at neutral: engaging, 0.04 m up at 0.1 m/s
            seq += 1
            host.sendto(_cmd(seq), addr)
            time.sleep(0.01)
        rig.proc.send_signal(signal.SIGINT)  # park: ~0.4 s down at 0.1 m/s
        time.sleep(0.05)
        # Another socket (not the last sender, so no periodic feedback reaches it) sends ten
        # valid commands while the rig parks: each gets its own answer, none is applied.
        other = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        other.bind(("127.0.0.1", 0))
        replies = []
        for k in range(10):
            other.sendto(_cmd(seq + 1 + k), addr)
            time.sleep(0.01)
            replies += _recv_all(other, 0.0)
        replies += _recv_all(other, 0.2)
        code = rig.stop()
        host.close()
        other.close()
    assert code == 0
    assert len(replies) == 10
    assert {fb.state for fb in replies} <= {RigState.PARKING, RigState.PARKED}
    assert RigState.PARKING in {fb.state for fb in replies}
    assert all(fb.seq == seq for fb in replies)  # the last command applied before SIGINT
    summary = json.loads(rig.stdout)
    assert summary["accepted"] == seq and summary["final_state"] == "PARKED"


# -- binding: the rig obeys the host that engaged it --------------------------------------


@pytest.mark.slow
def test_a_third_party_cannot_take_over_an_engaged_rig():
    # The host engages the rig, then a third party on another port streams LENGTHS 0.05 m
    # above neutral with seq + 2^30 (newer than every host seq by the rig's rule).
    with MockRigProcess(["--ramp-speed", "1.0", "--json"], capture_stdout=True) as rig:
        addr = ("127.0.0.1", rig.port)
        host = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        host.bind(("127.0.0.1", 0))
        intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        intruder.bind(("127.0.0.1", 0))
        seq = 1000
        host_fb, intruder_fb = [], []
        try:
            for _ in range(60):  # 0.6 s: engaged (0.19 m at 1 m/s takes 0.19 s)
                seq += 1
                host.sendto(_cmd(seq), addr)
                time.sleep(0.01)
            host_fb += _recv_all(host, 0.0)
            high = tuple(v + 0.05 for v in HOME)
            sent_by_intruder = 0
            for _ in range(100):  # 1 s of both
                seq += 1
                host.sendto(_cmd(seq), addr)
                intruder.sendto(_cmd(seq + 2**30, high), addr)
                sent_by_intruder += 1
                time.sleep(0.01)
                host_fb += _recv_all(host, 0.0)
                intruder_fb += _recv_all(intruder, 0.0)
            host_fb += _recv_all(host, 0.1)
            intruder_fb += _recv_all(intruder, 0.1)
            code = rig.stop()
        finally:
            host.close()
            intruder.close()
    assert code == 0
    summary = json.loads(rig.stdout)
    # Every host command was applied, none of the intruder's.
    assert summary["accepted"] == seq - 1000
    assert summary["rejected_by_reason"] == {"foreign_host": sent_by_intruder}
    assert summary["last_seq"] == seq
    # The host's feedback shows its own seq and the rig at neutral (servo error under 1e-4 m
    # after 1 s on a fixed target); the intruder is answered, with the host's seq, bit 8 set.
    assert host_fb[-1].seq == seq and host_fb[-1].state is RigState.ENGAGED
    np.testing.assert_allclose(host_fb[-1].lengths, HOME, atol=1e-4)
    # Answered once per datagram and no more: no unsolicited feedback goes to the intruder.
    # (Loopback loses nothing; half leaves room for replies still queued when the socket
    # closed under load.)
    assert sent_by_intruder // 2 <= len(intruder_fb) <= sent_by_intruder
    assert all(fb.seq <= seq and fb.seq > 1000 for fb in intruder_fb)
    assert all(fb.faults & Fault.REJECTED_PACKET for fb in intruder_fb)


@pytest.mark.slow
def test_a_second_host_on_an_engaged_rig_sees_that_another_host_commands_it():
    # Two host sessions, each on its own UDP socket, against one mock rig process: A engages
    # and runs; B starts 1 s later. B's commands must not move the rig, and B's statuses
    # must say that another host commands it.
    from seacue.link.codec import Setpoint
    from seacue.link.nativecodec import NativeCodec
    from seacue.link.session import Phase, RigSession
    from seacue.link.transport import UdpTransport

    neutral = Setpoint(np.zeros(6), GEOM.home_lengths.copy())
    with MockRigProcess(["--ramp-speed", "1.0", "--json"], capture_stdout=True) as rig:
        hosts = {}
        for name in ("A", "B"):
            codec = NativeCodec(GEOM)
            session = RigSession(codec, GEOM, soft_start_s=0.2, feedback_timeout_s=0.5)
            hosts[name] = (codec, session, UdpTransport(("127.0.0.1", rig.port)), [])
        t0 = time.monotonic()
        try:
            while (now := time.monotonic() - t0) < 2.5:
                for name, (codec, session, link, seen) in hosts.items():
                    if name == "B" and now < 1.0:
                        continue
                    statuses = [s for d in link.receive() for s in codec.decode(d)]
                    seen += statuses
                    if session.phase is Phase.READY:
                        session.request_engage()
                    link.send(session.tick(now, neutral, statuses))
                time.sleep(0.01)
        finally:
            for _, _, link, _ in hosts.values():
                link.close()
        code = rig.stop()
    assert code == 0
    codec_a, session_a, _, seen_a = hosts["A"]
    codec_b, session_b, link_b, seen_b = hosts["B"]
    assert codec_b.foreign == len(seen_b)
    # B's session latches the fault at its first status and never engages.
    assert session_b.phase is Phase.FAULT and "another host" in session_b.error
    assert Phase.RUNNING not in [p for _, p in session_b.transitions]
    summary = json.loads(rig.stdout)
    assert session_a.phase is Phase.RUNNING and session_a.error is None
    assert not any(s.foreign for s in seen_a) and codec_a.foreign == 0
    # Every one of B's datagrams was rejected by the rig, and B's statuses (A's seq, the rig
    # ENGAGED) are all foreign.
    assert summary["rejected_by_reason"] == {"foreign_host": link_b.sent}
    assert summary["accepted"] == hosts["A"][2].sent
    assert codec_a.sent_seq(summary["last_seq"])
    assert seen_b and all(s.foreign for s in seen_b)


def test_binding_to_the_engaging_host_and_release_after_a_second_parked():
    # Two NativeCodecs (two hosts, "A" and "B") against one MockRig, in simulated time.
    from seacue.link.codec import Setpoint
    from seacue.link.nativecodec import NativeCodec

    rig = MockRig(GEOM, MockRigParams(timeout_s=0.2, ramp_speed=1.0), 0.0)
    codecs = {"A": NativeCodec(GEOM), "B": NativeCodec(GEOM)}
    sp = Setpoint(np.zeros(6), GEOM.home_lengths.copy())

    def send(peer, t, word="motion"):
        applied = rig.handle(getattr(codecs[peer], word)(sp), t, peer)
        (st,) = codecs[peer].decode(rig.reply(t, peer))
        return applied, st

    t = 1.5  # parked since 0, never commanded: free
    for _ in range(50):
        applied, st = send("A", t)
        t += 0.01
    assert applied is not None and rig.bound and rig.peer == "A"
    assert rig.state is RigState.ENGAGED and not st.foreign
    # B is rejected unread and told so (bit 8, A's seq: foreign); A's feedback does not get
    # B's bit 8, but its rejected count includes B's datagram.
    applied, st_b = send("B", t)
    assert applied is None and st_b.foreign and st_b.fault_bits & Fault.REJECTED_PACKET
    assert st_b.seq == codecs["A"].seq
    applied, st_a = send("A", t + 0.01)
    assert applied is not None and not st_a.foreign and not st_a.fault_bits
    assert rig.receiver.rejected == {"foreign_host": 1}
    assert rig.feedback(t + 0.01, "A").rejected == 1
    # B's datagrams do not feed the watchdog: A falls silent, B keeps sending, the rig parks
    # with the timeout fault 0.2 s after A's last command.
    t += 0.01
    last_a = t
    while t < last_a + 0.3:
        t += 0.01
        send("B", t)
    assert rig.state is RigState.PARKING and rig.feedback(t, "A").faults & Fault.COMMAND_TIMEOUT
    rig.advance(t + 1.0)
    parked_at = rig.transitions[-1][0]
    assert rig.state is RigState.PARKED and parked_at < t + 1.0
    # Parked, but for less than a second: still bound to A.
    applied, _ = send("B", parked_at + 0.9)
    assert applied is None and rig.bound
    # A second after parking the rig is free: B's engage binds it to B, and A, whose command
    # was applied before, now sees a seq it never sent.
    applied, st_b = send("B", parked_at + 1.0)
    assert applied is not None and rig.peer == "B" and not st_b.foreign
    assert rig.state is RigState.ENGAGING
    applied, st_a = send("A", parked_at + 1.01)
    assert applied is None and st_a.foreign and codecs["A"].foreign == 1
