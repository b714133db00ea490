"""``seacue run`` with the model-predictive and the optimal washout, the built-in ship source
and ``seacue mock-rig`` as real processes on loopback at 100 Hz: the run engages, cues, parks,
and the MPC is given the ship's wave preview on every tick it steps."""

import json

import pytest

from seacue.rigsim.process import MockRigProcess

pytestmark = pytest.mark.slow


def _config(path, rig_port, duration_s, washout):
    lines = [
        "[service]",
        "rate_hz = 100.0",
        "status_interval_s = 0.0",
        f"duration_s = {duration_s}",
        "[source]",
        'kind = "ship"',
        "[washout]",
        *washout,
        # The mock rig's servo (20 ms behind commands 10 ms apart) flags actuators commanded
        # faster than about 0.27 m/s, and 25 flags in a second latch a fault. The MPC keeps
        # its own actuator speeds within half the rig's 0.4 m/s, but this test's 1 s soft
        # start multiplies its pose by a gain rising at up to pi/2 per second, which adds
        # speed the MPC does not see: the service's rate limiter at 0.2 m/s keeps every
        # command below the servo's limit (the rig is unchanged).
        "[rig]",
        "max_velocity = 0.2",
        "[link]",
        f'url = "udp://127.0.0.1:{rig_port}"',
        "feedback_timeout_s = 0.5",
        "[engage]",
        "soft_start_s = 1.0",
        "park_fade_s = 0.5",
        "park_timeout_s = 8.0",
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


def _run(tmp_path, service_tools, duration_s, washout):
    with MockRigProcess(["--ramp-speed", "0.5", "--json"], capture_stdout=True) as rig:
        cfg = _config(tmp_path / "svc.toml", rig.port, duration_s, washout)
        svc = service_tools.start_service(cfg)
        try:
            out, err = svc.communicate(timeout=60.0)
        except BaseException:
            svc.kill()  # never leave a service running after a failed test
            svc.communicate()
            raise
        rig.stop()
    assert svc.returncode == 0, err.decode()
    return json.loads(out.decode()), json.loads(rig.stdout)


def test_run_with_the_mpc_and_the_wave_preview(tmp_path, service_tools):
    res, mock = _run(
        tmp_path, service_tools, 5.0, ['algorithm = "mpc"', "[washout.mpc]", "preview = true"]
    )
    assert res["stop_reason"] == "duration" and res["rig_final_state"] == "PARKED"
    assert "running" in res["phases"] and res["held_unsafe"] == 0
    assert mock["states"] == ["PARKED", "ENGAGING", "ENGAGED", "PARKING", "PARKED"]
    wo = res["washout"]
    assert wo["algorithm"] == "mpc" and wo["class"] == "MPCWashout"
    solver = wo["solver"]
    # About 3 s of cue at 100 Hz; a preview from the ship source on every tick the MPC
    # stepped, none missing.
    assert solver["solves"] > 150
    assert wo["preview"]["asked"] and wo["preview"]["given"] == solver["solves"]
    assert wo["preview"]["missing"] == 0 and wo["preview"]["errors"] == 0
    assert solver["failures"] == 0
    # Real time on a shared machine: solves over the 8 ms budget fall back (counted); a few
    # may, most may not; and the loop keeps its schedule.
    assert solver["fallbacks"] <= 0.05 * solver["solves"]
    assert res["deadline_misses"] <= 0.05 * res["ticks"]
    assert res["source"]["kind"] == "ship"


def test_run_with_the_optimal_washout(tmp_path, service_tools):
    res, _ = _run(tmp_path, service_tools, 3.0, ['algorithm = "optimal"'])
    assert res["stop_reason"] == "duration" and res["rig_final_state"] == "PARKED"
    assert "running" in res["phases"] and res["held_unsafe"] == 0
    assert res["washout"]["class"] == "OptimalWashout" and res["washout"]["solver"] is None
