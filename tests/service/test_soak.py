"""Soak: ``seacue run`` against ``seacue mock-rig`` for 10 minutes (``make soak``).

Checks that nothing was missed (every tick's command sent and accepted by the rig, no tick
slot skipped, no unsafe hold, no rejected feedback, no fault), nothing leaked (the service's
resident memory after the first minute stays flat within 5 MB) and nothing was left unparked.
``SEACUE_SOAK_SECONDS`` shortens it.

Deadline misses (a tick that ends after the next one was due, then caught up) are allowed at
one per 10,000 ticks: this virtual machine stalls for several milliseconds now and then
(``benchmarks/service.py`` sees period-jitter maxima of 2-17 ms at every rate), and one of two
10-minute soaks here had one such miss in 60,395 ticks, the other none.
"""

import json
import os
import subprocess
import sys
import time

import pytest

from seacue.rigsim.process import MockRigProcess

pytestmark = pytest.mark.soak


def _rss_kb(pid):
    with open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_ten_minutes_against_the_mock_rig(tmp_path):
    seconds = float(os.environ.get("SEACUE_SOAK_SECONDS", "600"))
    cfg = tmp_path / "soak.toml"
    tele = tmp_path / "soak.csv"
    with MockRigProcess(["--json"], capture_stdout=True) as rig:
        cfg.write_text(
            f"[service]\nrate_hz = 100.0\nduration_s = {seconds}\nstatus_interval_s = 0.0\n"
            f'[link]\nurl = "udp://127.0.0.1:{rig.port}"\n'
            f'[telemetry]\nfile = "{tele}"\n'
        )
        svc = subprocess.Popen(
            [sys.executable, "-m", "seacue", "run", "--config", str(cfg), "--json", "--no-keys"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        samples = []
        t0 = time.monotonic()
        while svc.poll() is None and time.monotonic() - t0 < seconds + 120:
            try:
                samples.append((time.monotonic() - t0, _rss_kb(svc.pid)))
            except (FileNotFoundError, RuntimeError):
                break
            time.sleep(5.0)
        out, err = svc.communicate(timeout=120)
        rig.stop()
    assert svc.returncode == 0, err.decode()
    res = json.loads(out)
    assert res["rig_final_state"] == "PARKED" and res["phases"][-1] == "parked"
    assert json.loads(rig.stdout)["final_state"] == "PARKED"
    timing = res["timing"]
    assert res["deadline_misses"] <= max(1, res["ticks"] // 10_000), timing
    assert timing["skipped_slots"] == 0, timing
    assert res["packets_sent"] == res["ticks"]
    mock = json.loads(rig.stdout)
    assert mock["rejected"] == 0, mock
    assert mock["accepted"] == res["packets_sent"], mock  # loopback: nothing lost
    assert res["held_unsafe"] == 0 and res["session_error"] is None
    assert res["feedback_rejected"] == {} and res["telemetry_overflow"] == 0
    steady = [kb for t, kb in samples if t > min(60.0, seconds / 4)]  # after the warm-up
    assert len(steady) >= 2
    assert max(steady) - min(steady) < 5 * 1024, samples
