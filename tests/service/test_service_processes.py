"""``seacue run`` with real processes on loopback: an external UDP motion source and
``seacue mock-rig``. Input stopping and resuming, SIGTERM, a lossy link, lost feedback,
malformed input, and a config with a typo."""

import json
import math
import signal
import socket
import struct
import time
import zlib

import numpy as np
import pytest

from seacue.motion import read_columns_csv
from seacue.platform import StewartGeometry
from seacue.rigsim.process import MockRigProcess
from seacue.service.motioninput import encode_motion
from seacue.service.telemetry import read_telemetry

pytestmark = pytest.mark.slow
GEOM = StewartGeometry.default()
RUNNING = "running"


def _finish(proc, timeout=30.0):
    try:
        out, err = proc.communicate(timeout=timeout)
    except BaseException:
        proc.kill()  # never leave a service running after a failed test
        proc.communicate()
        raise
    return proc.returncode, json.loads(out.decode()) if out.strip() else None, err.decode()


def test_input_stops_fades_resumes_and_sigterm_parks(tmp_path, service_tools):
    tools = service_tools
    src_port = tools.free_udp_port()
    tele = tmp_path / "run.csv"
    with MockRigProcess(["--ramp-speed", "0.5", "--json"], capture_stdout=True) as rig:
        cfg = tools.write_config(tmp_path / "svc.toml", rig.port, src_port, tele)
        sender = tools.MotionSender(src_port)
        svc = tools.start_service(cfg)
        try:
            assert tools.wait_until_bound(src_port)  # the service is up
            sender.start()
            time.sleep(3.0)  # connect, engage (ramp at 0.5 m/s), 1 s soft start, run
            sender.paused.set()  # the external simulator stops
            time.sleep(1.5)
            sender.paused.clear()  # and comes back
            time.sleep(2.5)
            svc.send_signal(signal.SIGTERM)
            code, res, err = _finish(svc)
        finally:
            sender.stop()
            if svc.poll() is None:
                svc.kill()
        rig.stop()
    assert code == 0, err
    assert res["stop_reason"] == "SIGTERM" and res["rig_final_state"] == "PARKED"
    assert res["source_stale_events"] == 1 and res["held_unsafe"] == 0
    assert res["phases"] == [
        "connecting",
        "ready",
        "engaging",
        "soft_start",
        "running",
        "park_fade",
        "parking",
        "parked",
    ]
    # The rig never timed out: one engagement, one park, no timeout fault.
    mock = json.loads(rig.stdout)
    assert mock["states"] == ["PARKED", "ENGAGING", "ENGAGED", "PARKING", "PARKED"]
    c = read_telemetry(tele)
    t, gain, age, phase = c["t"], c["cue_gain"], c["source_age"], c["phase"]
    assert np.all(phase[(t > 2.0) & (t < t[-1] - 1.5)] == RUNNING)
    stale = age > 0.25 + 0.5 + 0.05  # stale limit, plus the 0.5 s fade, plus scheduling slack
    assert stale.any() and np.all(gain[stale] == 0.0)  # faded to neutral while silent
    after = (t > t[np.flatnonzero(stale)[-1]] + 0.6) & (phase == RUNNING)
    assert after.any() and gain[after].max() == 1.0  # and fully back afterwards
    # The fade is smooth: the gain moves by at most dt / fade per tick (raised cosine).
    assert np.max(np.abs(np.diff(gain))) <= math.pi / 2 * 0.01 / 0.5 + 1e-9
    lengths = np.column_stack([c[f"cmd_l{i}"] for i in range(1, 7)])
    lo, hi = GEOM.stroke
    assert np.all(np.isfinite(lengths)) and lengths.min() > lo and lengths.max() < hi


def test_lossy_link_nothing_unsafe_and_loss_detected(tmp_path, service_tools):
    tools = service_tools
    src_port = tools.free_udp_port()
    tele = tmp_path / "rig.csv"
    with MockRigProcess(
        ["--ramp-speed", "0.5", "--json", "--telemetry", str(tele)], capture_stdout=True
    ) as rig:
        proxy = tools.LossyProxy(
            ("127.0.0.1", rig.port), drop=0.2, dup=0.1, hold=0.1, drop_back=0.2
        )
        proxy.start()
        cfg = tools.write_config(
            tmp_path / "svc.toml", proxy.port, src_port, tmp_path / "s.csv", duration_s=5.0
        )
        sender = tools.MotionSender(src_port)
        sender.start()
        svc = tools.start_service(cfg)
        try:
            code, res, err = _finish(svc)
        finally:
            sender.stop()
            proxy.stop()
        rig.stop()
    assert code == 0, err
    assert res["rig_final_state"] == "PARKED"
    assert res["link_gaps"] > 0 and res["feedback_missing_ticks"] > 0  # the loss is seen
    mock = json.loads(rig.stdout)
    # Duplicated and reordered commands are dropped as stale by the rig, never applied.
    assert mock["rejected_by_reason"].get("stale", 0) > 0
    assert set(mock["rejected_by_reason"]) <= {"stale"}
    assert "PARKING" not in mock["states"][:-2]  # no timeout while running
    c = read_columns_csv(tele)
    cmd = np.column_stack([c[k] for k in c if k.startswith("cmd_l")])
    lo, hi = GEOM.stroke
    assert np.all(np.isfinite(cmd)) and cmd.min() >= lo and cmd.max() <= hi
    seq = c["seq"] if "seq" in c else None
    if seq is not None:
        assert np.all(np.diff(seq) >= 0)  # what the rig applied only moves forward


def test_lost_feedback_latches_a_fault_and_parks(tmp_path, service_tools):
    tools = service_tools
    src_port = tools.free_udp_port()
    with MockRigProcess(["--ramp-speed", "0.5", "--json"], capture_stdout=True) as rig:
        proxy = tools.LossyProxy(("127.0.0.1", rig.port))
        proxy.start()
        cfg = tools.write_config(
            tmp_path / "svc.toml",
            proxy.port,
            src_port,
            tmp_path / "s.csv",
            engage={"park_timeout_s": 2.0},
        )
        sender = tools.MotionSender(src_port)
        sender.start()
        svc = tools.start_service(cfg)
        try:
            # Wait for about 2.5 s of feedback (the rig engaged and the cue blended in; the
            # service's start-up takes a variable second or two), bounded.
            t_end = time.monotonic() + 20.0
            while proxy.counts["back_forwarded"] < 250 and time.monotonic() < t_end:
                time.sleep(0.05)
            proxy.cut_feedback.set()  # the rig's feedback no longer arrives
            code, res, err = _finish(svc)
        finally:
            sender.stop()
            proxy.stop()
        rig.stop()
    assert code == 3, err
    assert "no rig feedback" in res["session_error"]
    assert res["session_phase"] == "fault"
    mock = json.loads(rig.stdout)
    assert mock["final_state"] == "PARKED"  # the PARK commands still reached the rig
    assert "PARKING" in mock["states"]


def test_malformed_and_nonfinite_input_is_counted_never_applied(tmp_path, service_tools):
    tools = service_tools
    src_port = tools.free_udp_port()
    tele = tmp_path / "run.csv"
    nan_frame = bytearray(encode_motion(10**6, 0, (0, 0, -9.8), (0, 0, 0), (0, 0, 0)))
    nan_frame[16:20] = struct.pack("<f", math.nan)
    nan_frame[52:56] = struct.pack("<I", zlib.crc32(bytes(nan_frame[:52])))
    bad = [
        b"garbage",
        bytes(nan_frame),
        encode_motion(1, 0, (0, 0, -9.8), (0, 0, 0), (0, 0, 0))[:-1] + b"\x00",
        b'{"f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0], "yaw": 1}',
    ]
    with MockRigProcess(["--ramp-speed", "0.5", "--json"], capture_stdout=True) as rig:
        cfg = tools.write_config(tmp_path / "svc.toml", rig.port, src_port, tele, duration_s=5.0)
        sender = tools.MotionSender(src_port)
        svc = tools.start_service(cfg)
        try:
            assert tools.wait_until_bound(src_port)  # the service listens
            sender.start()
            time.sleep(1.0)
            for _ in range(5):
                sender.extra.extend(bad)
                time.sleep(0.2)
            code, res, err = _finish(svc)
        finally:
            sender.stop()
        rig.stop()
    assert code == 0, err
    rejected = res["source"]["rejected"]
    # Each bad datagram once per round, five rounds: counted by reason (the NaN frame carries
    # a huge seq but is refused before its seq is looked at, so later frames stay valid).
    assert rejected == {"size": 5, "nonfinite": 5, "crc": 5, "json": 5}
    c = read_telemetry(tele)
    inputs = np.column_stack([c[k] for k in ("f_x", "f_y", "f_z")])
    got = inputs[~np.isnan(inputs[:, 0])]
    assert got.size and np.all(np.isfinite(got))
    assert res["held_unsafe"] == 0 and res["rig_final_state"] == "PARKED"


def test_config_typo_clear_error_nothing_sent(tmp_path, service_tools):
    rig = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rig.bind(("127.0.0.1", 0))
    rig.settimeout(1.0)
    cfg = tmp_path / "typo.toml"
    cfg.write_text(
        f'[link]\nurl = "udp://127.0.0.1:{rig.getsockname()[1]}"\n[engage]\nsoft_strat_s = 2.0\n'
    )
    svc = service_tools.start_service(cfg)
    code, res, err = _finish(svc)
    assert code == 2 and res is None
    assert "typo.toml: engage: unknown key(s) soft_strat_s; valid keys:" in err
    assert "soft_start_s" in err
    with pytest.raises(TimeoutError):
        rig.recv(100)  # nothing reached the rig
    rig.close()
