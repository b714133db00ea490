"""The mock rig as a real process in its Moog and template guises: a host session over UDP
against the emulated MBC, and template frames over a pseudo-terminal into the mock
controller, with telemetry CSV."""

import json
import os
import time

import numpy as np
import pytest

from seacue.link.codec import Setpoint, StatusState
from seacue.link.moog import MoogCodec, MoogConfig
from seacue.link.session import Phase, RigSession
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.link.transport import open_transport
from seacue.motion import read_columns_csv
from seacue.platform import StewartGeometry, inverse_kinematics
from seacue.rigsim.process import MockRigProcess

GEOM = StewartGeometry.default()


@pytest.mark.slow
def test_moog_session_against_mock_mbc_process(tmp_path):
    cfg = tmp_path / "rig.toml"
    cfg.write_text("[mock_rig]\npower_up_s = 0.1\nramp_speed = 0.5\ntimeout_s = 0.25\n")
    telemetry = tmp_path / "moog.csv"
    args = ["--protocol", "moog", "--config", str(cfg), "--telemetry", str(telemetry), "--json"]
    with MockRigProcess(args, capture_stdout=True) as rig:
        codec = MoogCodec(MoogConfig(), GEOM)
        session = RigSession(codec, GEOM, soft_start_s=0.5, feedback_timeout_s=0.5)
        q = np.array([0.02, -0.01, 0.015, 0.03, -0.02, 0.04])
        states = []
        with open_transport(f"udp://127.0.0.1:{rig.port}") as link:
            t0 = time.monotonic()
            engaged_at = parked_at = None
            while time.monotonic() - t0 < 8.0:
                now = time.monotonic() - t0
                statuses = [s for d in link.receive() for s in codec.decode(d)]
                states += [s.state for s in statuses]
                if session.phase is Phase.READY:
                    session.request_engage()
                if session.phase is Phase.RUNNING and engaged_at is None:
                    engaged_at = now
                if engaged_at is not None and now - engaged_at > 1.0 and parked_at is None:
                    last = session.status
                    session.request_park()
                    parked_at = now
                if session.phase is Phase.PARKED:
                    break
                link.send(session.tick(now, Setpoint.from_pose(GEOM, q), statuses))
                time.sleep(1 / 60)
        assert session.phase is Phase.PARKED, session.transitions
        # Achieved pose reported by the MBC (FK of the simulated lengths, float32 DOF) 0.5 s
        # after the soft start ended on q: the servo lag has decayed by e^-25 (time constant
        # 0.02 s), so what is left is float32 rounding of DOF below 0.3 (at most 1.5e-8);
        # 1e-6 leaves room for it and for the FK tolerance (1e-12 m).
        np.testing.assert_allclose(last.pose, q, rtol=0, atol=1e-6)
        assert {StatusState.PARKED, StatusState.ENGAGING, StatusState.ENGAGED} <= set(states)
        code = rig.stop()
    assert code == 0
    summary = json.loads(rig.stdout)
    assert summary["protocol"] == "moog" and summary["final_state"] == "IDLE"
    assert summary["states"][:4] == ["POWER_UP", "IDLE", "STANDBY", "ENGAGED"]
    assert summary["rejected"] == 0 and summary["latched_faults"] == []
    names = ["t", "state", "roll"] + [f"l{i}" for i in range(1, 7)]
    cols = read_columns_csv(telemetry, names + [f"cmd_l{i}" for i in range(1, 7)])
    lo, hi = GEOM.stroke
    ls = np.column_stack([cols[f"l{i}"] for i in range(1, 7)])
    cmd = np.column_stack([cols[f"cmd_l{i}"] for i in range(1, 7)])
    assert np.all(ls >= lo) and np.all(ls <= hi)
    # The achieved roll while ENGAGED on the final target (after the soft start), from
    # 0.1 s (5 servo time constants of 0.02 s) after that target was first commanded.
    engaged = cols["state"] == 3
    on_q = engaged & np.all(np.abs(cmd - inverse_kinematics(GEOM, q)) < 1e-6, axis=1)
    assert np.any(on_q)
    settled = on_q & (cols["t"] >= cols["t"][on_q][0] + 0.1)
    assert np.count_nonzero(settled) > 30  # ~0.9 s of rows at 10 ms
    # Tolerance: the roll is 0.03 rad; float32 DOF round it by ~2e-9 rad and the servo's
    # residual lag 5 time constants after a target reached with zero rate (the raised-cosine
    # fade ends flat) is of order 1e-6 rad, so 1e-5 rad holds with margin while a roll stuck
    # anywhere else (0, the soft start's middle) is 3000 tolerances away.
    np.testing.assert_allclose(cols["roll"][settled], q[3], rtol=0, atol=1e-5)


@pytest.mark.slow
def test_template_frames_over_a_pseudo_terminal(tmp_path):
    master, slave = os.openpty()
    telemetry = tmp_path / "diy.csv"
    fmt = "<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X"
    try:
        url = f"serial://{os.ttyname(slave)}?baud=115200"
        args = [
            "--protocol",
            "template",
            "--serial",
            url,
            "--template",
            fmt,
            "--bits",
            "12",
            "--encoding",
            "decimal",
            "--stop",
            "S",
            "--telemetry",
            str(telemetry),
            "--json",
            "--ramp-speed",
            "0.5",
        ]
        with MockRigProcess(args, capture_stdout=True) as rig:
            codec = TemplateCodec(TemplateConfig(fmt, 12, False, None, "", "S"), GEOM.stroke)
            target = Setpoint.from_pose(GEOM, [0.0, 0.0, 0.02, 0.05, 0.0, 0.0])
            os.write(master, b"garbage from a half-read frame 12,3")  # joined mid-stream
            for _ in range(60):
                os.write(master, codec.motion(target))
                time.sleep(0.01)
            os.write(master, codec.park(target))
            time.sleep(1.0)
            code = rig.stop()
    finally:
        os.close(master)
        os.close(slave)
    assert code == 0
    s = json.loads(rig.stdout)
    assert s["protocol"] == "template" and s["final_state"] == "PARKED"
    # The garbage has no terminator, so the decoder skips through the first frame's "X": the
    # first frame is lost with it (it could have been a frame's tail), the other 59 arrive.
    assert s["accepted"] == 59 and s["stops"] == 1
    assert s["rejected_by_reason"]["sync"] == len(b"garbage from a half-read frame 12,3") + len(
        codec.motion(target)
    )
    # The 12-bit frame maps back to the target within the resolution (0.4 m / 4095 / 2).
    np.testing.assert_allclose(s["target"], target.lengths, atol=0.4 / 4095 / 2 + 1e-6)
    cols = read_columns_csv(telemetry, ["state", "l1", "z"])
    assert 1 in cols["state"] and cols["state"][-1] == 0
    # The achieved pose (FK of the simulated lengths) at the end of tracking: the 12-bit
    # quantisation of the lengths moves it by well under 1 mm.
    engaged = np.flatnonzero(cols["state"] == 1)
    assert cols["z"][engaged[-1]] == pytest.approx(0.02, abs=1e-3)
    # Parked at the end: low on the stops (heave positive down).
    assert cols["z"][-1] > 0.2


@pytest.mark.slow
def test_keyed_native_session_against_mock_rig_process(tmp_path):
    # seacue mock-rig --key-file: the rig speaks v2 only. A host with the key engages, runs
    # and parks over a real UDP link; a host without it (v1) is refused and cannot read the
    # rig's answers.
    from seacue.link.nativecodec import NativeCodec
    from seacue.wire import load_key

    key_file = tmp_path / "rig.key"
    key_file.write_text(bytes(range(7, 39)).hex() + "\n")
    key_file.chmod(0o600)
    key = load_key(key_file)
    args = ["--key-file", str(key_file), "--ramp-speed", "1.0", "--json"]
    with MockRigProcess(args, capture_stdout=True) as rig:
        codec = NativeCodec(GEOM, key=key)
        session = RigSession(codec, GEOM, soft_start_s=0.2, feedback_timeout_s=0.5)
        neutral = Setpoint(np.zeros(6), GEOM.home_lengths.copy())
        with open_transport(f"udp://127.0.0.1:{rig.port}") as link:
            # First a v1 host, before anyone engages (the rig is free).
            plain = NativeCodec(GEOM)
            with open_transport(f"udp://127.0.0.1:{rig.port}") as old:
                for _ in range(5):
                    old.send(plain.engage(neutral))
                    time.sleep(0.01)
                time.sleep(0.05)
                assert [s for d in old.receive() for s in plain.decode(d)] == []
                assert plain.rejected["keyed"] >= 5
            t0 = time.monotonic()
            parked_at = None
            while time.monotonic() - t0 < 4.0:
                now = time.monotonic() - t0
                statuses = [s for d in link.receive() for s in codec.decode(d)]
                if session.phase is Phase.READY:
                    session.request_engage()
                if session.phase is Phase.RUNNING and parked_at is None:
                    session.request_park()
                    parked_at = now
                if session.phase is Phase.PARKED:
                    break
                link.send(session.tick(now, neutral, statuses))
                time.sleep(0.01)
        assert session.phase is Phase.PARKED, session.transitions
        assert codec.accepted > 10 and codec.rejected == {} and codec.foreign == 0
        code = rig.stop()
    assert code == 0
    summary = json.loads(rig.stdout)
    assert summary["version"] == 2 and summary["final_state"] == "PARKED"
    assert summary["rejected_by_reason"] == {"unkeyed": 5}
    assert summary["states"] == ["PARKED", "ENGAGING", "ENGAGED", "PARKING", "PARKED"]


def test_mock_rig_key_file_errors(tmp_path):
    import subprocess
    import sys

    short = tmp_path / "short.key"
    short.write_text("abcd\n")

    def run(*extra):
        return subprocess.run(
            [sys.executable, "-m", "seacue", "mock-rig", "--port", "0", *extra],
            capture_output=True,
            text=True,
            timeout=60,
        )

    r = run("--key-file", str(short))
    assert r.returncode == 2 and "--key-file: the key in" in r.stderr and "2 bytes" in r.stderr
    r = run("--key-file", str(tmp_path / "missing.key"))
    assert r.returncode == 2 and "cannot read the key file" in r.stderr
    good = tmp_path / "rig.key"
    good.write_text("00" * 32)
    good.chmod(0o600)
    r = run("--key-file", str(good), "--protocol", "moog")
    assert r.returncode == 2 and "native protocol v2 only" in r.stderr
    assert "Traceback" not in r.stderr


def test_moog_and_template_mock_rigs_obey_the_host_that_engaged_them():
    from seacue.link.moog import MCW, MoogState, encode_frame
    from seacue.rigsim.actuators import MockRigParams
    from seacue.rigsim.moog import MoogMockRig
    from seacue.rigsim.template import TemplateMockRig

    params = MockRigParams(power_up_s=0.0, ramp_speed=1.0, timeout_s=0.2)
    cfg = MoogConfig()
    codec = MoogCodec(cfg, GEOM)
    neutral = Setpoint(np.zeros(6), GEOM.home_lengths.copy())
    mbc = MoogMockRig(GEOM, params, cfg, 0.0)
    t = 0.01
    assert mbc.handle_input(codec.connect(neutral), t, peer="A")
    # Before anyone engages, the MBC is free: B's mode word is taken as anyone's would be.
    assert mbc.handle_input(codec.connect(neutral), t, peer="B") and not mbc.bound
    while mbc.state is not MoogState.ENGAGED and t < 2.0:
        t += 0.01
        mbc.handle_input(codec.engage(neutral), t, peer="A")
    assert mbc.state is MoogState.ENGAGED and mbc.bound and mbc.peer == "A"
    # B's frames, however valid, are rejected unread: no motion, no watchdog, no fault.
    moved = Setpoint.from_pose(GEOM, [0.0, 0.0, 0.0, 0.1, 0.0, 0.0])
    target = mbc.target.copy()
    assert not mbc.handle_input(codec.motion(moved), t, peer="B")
    assert not mbc.handle_input(encode_frame(MCW.PARK, (0.0,) * 6), t, peer="B")
    assert np.array_equal(mbc.target, target) and mbc.state is MoogState.ENGAGED
    for _ in range(30):  # A silent, B streaming: the watchdog still trips after 0.2 s
        t += 0.01
        mbc.handle_input(codec.motion(moved), t, peer="B")
    assert mbc.state is MoogState.FAULT2 and mbc.rejected["foreign_host"] == 32
    assert mbc.summary()["rejected_by_reason"] == {"foreign_host": 32}
    # Settled on the park lengths (0.19 m at 1 m/s), A resets; once the MBC has been at rest
    # for a second it is free for B.
    t += 1.0
    assert mbc.handle_input(encode_frame(MCW.RESET, (0.0,) * 6), t, peer="A")
    assert mbc.state is MoogState.IDLE and mbc.parked and mbc.bound
    assert not mbc.handle_input(codec.engage(neutral), t + 0.99, peer="B")
    assert mbc.handle_input(codec.engage(neutral), t + 1.0, peer="B") and mbc.peer == "B"
    assert mbc.state is MoogState.STANDBY

    tcodec = TemplateCodec(TemplateConfig(), GEOM.stroke, geometry=GEOM)
    ctl = TemplateMockRig(GEOM, params, tcodec, 0.0)
    assert ctl.handle_input(tcodec.motion(neutral), 0.1, peer="A") and ctl.peer == "A"
    high = Setpoint.from_pose(GEOM, [0.0, 0.0, -0.05, 0.0, 0.0, 0.0])
    assert not ctl.handle_input(tcodec.motion(high), 0.11, peer="B")
    assert not ctl.handle_input(tcodec.park(high), 0.12, peer="B")  # nor stop it
    assert ctl.summary()["rejected_by_reason"] == {"foreign_host": 2} and ctl.stops == 0
    # A stops; parked for a second, the controller is free.
    ctl.park(0.2)
    ctl.advance(1.0)
    assert not ctl.handle_input(tcodec.motion(high), 1.0, peer="B")
    assert ctl.handle_input(tcodec.motion(high), ctl.transitions[-1][0] + 1.0, peer="B")
    assert ctl.peer == "B"
