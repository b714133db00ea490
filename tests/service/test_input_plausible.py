"""Plausible input only (issue 10, item 2): physical ranges and rates of change on every
sample, for the UDP, ship and replay sources; a rejected sample never reaches the washout."""

import math
import socket
from dataclasses import replace

import numpy as np
import pytest

from seacue.errors import MotionDataError
from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.service.config import PlausibleSettings, ServiceConfig, SourceSettings
from seacue.service.motioninput import MotionInputReceiver, encode_json_motion, encode_motion
from seacue.service.plausible import PlausibilityCheck
from seacue.service.runner import ServiceRunner
from seacue.service.sources import ReplaySource, ShipSource, UdpSource, make_source

DT = 0.01
F0 = (0.0, 0.0, -G)
Z = (0.0, 0.0, 0.0)


def reason(msg):
    return None if msg is None else msg.split(":")[0]


@pytest.mark.parametrize(
    ("f", "w", "e", "why", "names"),
    [
        ((30.5, 0, -G), Z, Z, "f_range", ("f_max_mps2 = 30", "f_x = 30.5")),
        (F0, (0, -2.1, 0), Z, "omega_range", ("omega_max_rad_s = 2", "omega_y = -2.1")),
        (F0, Z, (0, math.radians(61), 0), "attitude_range", ("roll_pitch_max_deg = 60", "pitch")),
        ((3e38, 3e38, 3e38), Z, Z, "f_range", ("f_x = 3e+38",)),
        (F0, Z, (0, 0, math.nan), "attitude_range", ("yaw",)),
        (F0, Z, (0, 0, 50.0), None, ()),  # yaw is an angle: any finite value
    ],
)
def test_ranges_with_reasons_naming_the_key(f, w, e, why, names):
    msg = PlausibilityCheck(PlausibleSettings()).check(0.0, f, w, e)
    assert reason(msg) == why
    for n in names:
        assert n in msg


def test_rates_between_accepted_samples_by_their_time():
    chk = PlausibilityCheck(PlausibleSettings())
    assert chk.check(0.0, F0, Z, Z) is None
    # 6 m/s^2 in 10 ms is 600 m/s^3 > 500: rejected, and the reference stays the first sample.
    msg = chk.check(0.01, (6.0, 0, -G), Z, Z)
    assert reason(msg) == "f_rate" and "f_rate_max_mps3 = 500" in msg and "f_x" in msg
    # The same step 20 ms after the accepted one is 300 m/s^3: accepted.
    assert chk.check(0.02, (6.0, 0, -G), Z, Z) is None
    msg = chk.check(0.03, (6.0, 0, -G), (0.0, 0.0, 0.6), Z)  # 60 rad/s^2 > 50
    assert reason(msg) == "omega_rate" and "omega_z" in msg
    # Two samples at (nearly) the same time are compared over MIN_RATE_DT_S (10 ms), not 0.
    assert chk.check(0.02 + 1e-9, (6.0, 0, -G + 4.0), Z, Z) is None


def test_receiver_rejects_implausible_before_the_sequence_moves():
    rx = MotionInputReceiver(plausible=PlausibilityCheck(PlausibleSettings()))
    assert rx.accept(encode_motion(1, 1000, (1e30, 0, -G), Z, Z), now=0.0) is None
    # The refused seq 1 did not advance the sequence: a good seq 1 is accepted.
    assert rx.accept(encode_motion(1, 1000, F0, Z, Z), now=0.0) is not None
    assert rx.rejected == {"f_range": 1}


def test_issue_case_absurd_json_lines_do_not_pin_the_platform(service_tools):
    """Ten JSON lines {"f": 3e38.., "omega": 3e38.., "euler": 3e38..} among good input, no
    seq or t. Before: accepted, the attitude washout held ~6e34 rad and the platform sat at
    -12 deg roll and pitch for the rest of the run. Now: rejected as f_range, counted, and the
    pose follows the good input."""
    base = ServiceConfig()
    cfg = replace(
        base, source=replace(base.source, kind="udp"), engage=replace(base.engage, soft_start_s=0.3)
    )
    src = UdpSource("127.0.0.1", 0, cfg.source)
    link = service_tools.InProcessRig()
    runner = ServiceRunner(cfg, source=src, transport=link)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    bad = b'{"f": [3e38, 3e38, 3e38], "omega": [3e38, 3e38, 3e38], "euler": [3e38, 3e38, 3e38]}'
    poses = []
    try:
        runner.session.request_engage()
        for k in range(500):
            now = k * DT
            tx.sendto(encode_json_motion(F0, Z, Z, seq=k + 1, t=now), src.address)
            if 200 <= k < 210:
                tx.sendto(bad, src.address)
            link.now = now
            poses.append(runner.tick(now, now).pose.copy())
    finally:
        tx.close()
        src.close()
    assert dict(src.rejected) == {"f_range": 10}
    assert src.stats()["rejected"] == {"f_range": 10}
    p = np.array(poses)
    # Level, still input: the cue stays at neutral (1e-6 rad / m: round-off of the filters).
    assert np.max(np.abs(p[150:])) < 1e-6
    assert runner.cue_gain == 1.0


def test_ship_source_checks_each_sample(monkeypatch):
    from seacue.ship.simulation import scenario_preset

    settings = SourceSettings(plausible=PlausibleSettings(f_max_mps2=10.0))
    src = ShipSource(scenario_preset("calm-turn"), DT, settings)
    src.start(0.0)
    out = [src.read(k * DT) for k in range(5)]
    assert all(o is not None for o in out) and src.accepted == 5
    real = src.sim.step

    def absurd():
        f, w, e = real()
        return f * 1e6, w, e

    monkeypatch.setattr(src.sim, "step", absurd)
    assert src.read(0.05) is None
    assert dict(src.rejected) == {"f_range": 1} and src.stats()["rejected"] == {"f_range": 1}
    assert src.mode == "ship" and src.health(0.05) == "ok"  # the last good one is 10 ms old


def _motion(n=50, dt=0.1, edit=None):
    t = np.arange(n) * dt
    f = np.tile([0.0, 0.0, -G], (n, 1))
    w = np.zeros((n, 3))
    if edit is not None:
        edit(f, w)
    return VehicleMotion(t, f, w, np.zeros((n, 3)))


def test_replay_recording_checked_at_load_names_file_row_and_key(tmp_path):
    m = _motion(edit=lambda f, w: f.__setitem__((7, 1), 1e300))  # accepted before
    path = tmp_path / "ship.csv"
    m.to_csv(path)
    settings = SourceSettings(kind="replay", file=str(path))
    with pytest.raises(MotionDataError) as exc:
        make_source(settings, DT)
    text = str(exc.value)
    assert str(path) in text and "row 8 (t = 0.7 s)" in text
    assert "f_range: source.plausible.f_max_mps2 = 30 exceeded: f_y = 1e+300" in text
    # A rate: 1.5 rad/s of roll rate gained within 10 ms is 150 rad/s^2 (limit 50), though
    # every row is within the 2 rad/s range.
    m2 = _motion(dt=0.01, edit=lambda f, w: w.__setitem__((slice(20, None), 0), 1.5))
    with pytest.raises(MotionDataError, match=r"row 21 \(t = 0.2 s\).*omega_rate.*omega_x"):
        ReplaySource(m2, origin="rec.csv")
    ReplaySource(_motion(), origin="rec.csv")  # a plausible one loads
