"""``seacue rig jog`` as a process against ``seacue mock-rig``: one actuator moves and the
others stay, the summary shows it, and an amplitude beyond the workspace is refused before
anything is sent."""

import json
import subprocess
import sys

import pytest

from seacue.rigsim.process import MockRigProcess

pytestmark = pytest.mark.slow


def _config(path, port):
    path.write_text(
        "[service]\nrate_hz = 100.0\nstatus_interval_s = 0.5\n"
        f'[link]\nurl = "udp://127.0.0.1:{port}"\n'
        "[engage]\nsoft_start_s = 0.5\npark_fade_s = 0.5\npark_timeout_s = 10.0\n"
    )
    return path


def _jog(cfg, *args):
    cmd = [sys.executable, "-m", "seacue", "rig", "jog", "--config", str(cfg), "--json", *args]
    return subprocess.run(cmd, capture_output=True, timeout=60)


def test_jog_one_actuator_moves_that_actuator_only(tmp_path):
    with MockRigProcess(["--ramp-speed", "1.0", "--json"], capture_stdout=True) as rig:
        cfg = _config(tmp_path / "svc.toml", rig.port)
        done = _jog(
            cfg, "--actuator", "3", "--amplitude-m", "0.01", "--period-s", "2", "--cycles", "1"
        )
        rig.stop()
    assert done.returncode == 0, done.stderr.decode()
    res = json.loads(done.stdout)
    j = res["jog"]
    assert res["rig_final_state"] == "PARKED" and j["actuator"] == 3
    # The jogged actuator spans about twice the amplitude (less the soft start's blend); the
    # others stay within the mock rig's servo noise (1 mm).
    assert 0.012 < j["measured_range_m"][2] <= 0.0201
    others = [r for i, r in enumerate(j["measured_range_m"]) if i != 2]
    assert max(others) < 1e-3
    assert j["correlation"][2] > 0.95  # measured follows commanded with the servo lag
    assert "jog t" in done.stderr.decode() and "measured" in done.stderr.decode()


def test_jog_refuses_an_amplitude_outside_the_workspace_before_sending(tmp_path):
    with MockRigProcess(["--json"], capture_stdout=True) as rig:
        cfg = _config(tmp_path / "svc.toml", rig.port)
        done = _jog(cfg, "--dof", "heave", "--amplitude", "0.5")
        rig.stop()
    assert done.returncode == 2
    assert "leaves the workspace" in done.stderr.decode()
    assert json.loads(rig.stdout)["datagrams"] == 0
