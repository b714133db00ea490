"""Replay sources: a recorded VehicleMotion CSV and a real IMU log (the vessel capture cut in
tests/data) through the service loop, ending at the end of the recording with a park."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from seacue.errors import ConfigError
from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.service.config import ServiceConfig, SourceSettings
from seacue.service.runner import ServiceRunner
from seacue.service.sources import ReplaySource, make_source
from seacue.service.telemetry import read_telemetry

DATA = Path(__file__).parent.parent / "data"


def test_replay_interpolates_and_finishes():
    t = np.arange(0.0, 2.0, 0.1)
    f = np.tile([0.0, 0.0, -G], (t.size, 1))
    f[:, 0] = t  # a ramp: linear interpolation is exact on it
    yaw = np.where(t < 1.0, 3.1, -3.1)  # wraps through +-pi
    m = VehicleMotion(t, f, np.zeros((t.size, 3)), np.column_stack([0 * t, 0 * t, yaw]))
    src = ReplaySource(m, speed=2.0)
    src.start(100.0)
    fx, _, e = src.read(100.0 + 0.475)  # replay time 0.95 s
    assert fx[0] == pytest.approx(0.95, abs=1e-12)
    # Yaw is interpolated on the unwrapped angle, not through zero.
    assert abs(e[2]) > 3.0
    # The recording spans 1.9 s: 0.95 s of wall time at twice the speed.
    assert src.read(100.0 + 0.94) is not None and not src.finished
    assert src.read(100.0 + 0.96) is None and src.finished


def _cfg(settings, tmp_path):
    base = ServiceConfig()
    return replace(
        base,
        rate_hz=50.0,
        source=settings,
        engage=replace(base.engage, soft_start_s=0.5, park_fade_s=0.3),
        telemetry=replace(base.telemetry, file=str(tmp_path / "t.csv")),
    )


@pytest.mark.slow
def test_real_vessel_imu_log_through_the_service(tmp_path, service_tools):
    settings = SourceSettings(
        kind="replay",
        file=str(DATA / "canboat_furuno-130842_cut.csv"),
        format="canboat-csv",
        mounting="FRD",
        specific_force="gravity+centripetal",
        speed=10.0,
    )
    cfg = _cfg(settings, tmp_path)
    import time

    runner = ServiceRunner(cfg, transport=service_tools.InProcessRig(clock=time.monotonic))
    res = runner.run()
    assert res["stop_reason"] == "end of replay" and res["exit_code"] == 0
    assert res["phases"][-1] == "parked" and res["held_unsafe"] == 0
    assert res["source"]["kind"] == "replay" and res["source"]["samples"] > 100
    c = read_telemetry(cfg.telemetry.file)
    running = c["cue_gain"] > 0.99
    # The steady port turn heels the vessel; the attitude channel reproduces its roll.
    ship_roll = c["roll"][running]
    plat_roll = c["pose_roll"][running]
    assert np.all(np.isfinite(ship_roll)) and ship_roll.size > 50
    assert np.corrcoef(ship_roll, plat_roll)[0, 1] > 0.9


def test_replay_of_an_imu_log_needs_a_mounting(tmp_path):
    settings = SourceSettings(
        kind="replay",
        file=str(DATA / "canboat_furuno-130842_cut.csv"),
        format="canboat-csv",
        specific_force="gravity",
    )
    with pytest.raises(ConfigError, match=r"source\.replay\.mounting: .* is an IMU log"):
        make_source(settings, 0.02)


def test_replay_of_a_motion_csv(tmp_path):
    t = np.arange(0.0, 3.0, 0.02)
    roll = 0.05 * np.sin(t)
    f = np.column_stack([0 * t, -G * np.sin(roll), -G * np.cos(roll)])
    w = np.column_stack([0.05 * np.cos(t), 0 * t, 0 * t])
    VehicleMotion(t, f, w, np.column_stack([roll, 0 * t, 0 * t])).to_csv(tmp_path / "m.csv")
    src = make_source(SourceSettings(kind="replay", file=str(tmp_path / "m.csv")), 0.02)
    src.start(0.0)
    _, _, e1 = src.read(1.0)
    assert e1[0] == pytest.approx(0.05 * np.sin(1.0), abs=1e-12)
