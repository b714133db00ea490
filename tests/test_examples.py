"""The service configs shipped in examples/: each passes ``seacue config check``, and the DIY
serial one drives ``seacue mock-rig --protocol template --serial`` through a pseudo-terminal
pair (the two ends joined by a relay thread, as a USB-serial cable joins host and board)."""

import json
import os
import select
import subprocess
import sys
import threading
import tomllib
from pathlib import Path

import pytest

from seacue.cli import main
from seacue.rigsim.process import MockRigProcess
from seacue.service.config import load_config

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CONFIGS = sorted(EXAMPLES.glob("*.toml"))


def test_the_examples_are_there():
    assert {p.name for p in CONFIGS} >= {"moog-6dof2000e.toml", "diy-serial.toml"}


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_example_passes_config_check(path, capsys):
    assert main(["config", "check", str(path), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["valid"] is True and res["errors"] == []
    # The only warning allowed: a serial device that is not plugged in on this machine.
    assert all(w["keys"] == ["link.url"] for w in res["warnings"]), res["warnings"]


def test_moog_example_is_60_hz_on_a_non_privileged_port():
    cfg = load_config(EXAMPLES / "moog-6dof2000e.toml")
    assert cfg.link.protocol == "moog" and cfg.rate_hz == 60.0 and cfg.moog.mode == "dof"
    port = int(cfg.link.url.rsplit(":", 1)[1])
    assert port >= 1024
    text = (EXAMPLES / "moog-6dof2000e.toml").read_text()
    assert "documentation" in text and "dedicated network" in text
    assert cfg.engage.auto_engage is False  # the operator engages once everybody is clear


def test_diy_example_is_a_template_over_serial():
    doc = tomllib.loads((EXAMPLES / "diy-serial.toml").read_text())
    assert doc["link"]["protocol"] == "template" and doc["link"]["url"].startswith("serial://")
    cfg = load_config(EXAMPLES / "diy-serial.toml")
    assert cfg.template.bits == 16 and cfg.template.start and cfg.template.stop


class _Relay:
    """Copies bytes both ways between two pseudo-terminal masters until stopped."""

    def __init__(self, a: int, b: int) -> None:
        self.a, self.b = a, b
        self.bytes = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            ready, _, _ = select.select([self.a, self.b], [], [], 0.05)
            for fd in ready:
                try:
                    data = os.read(fd, 4096)
                except OSError:  # the other end closed
                    continue
                os.write(self.b if fd == self.a else self.a, data)
                self.bytes += len(data)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)


@pytest.mark.soak  # about 20 s of real time (make soak); the config check above runs in make test
def test_diy_example_runs_against_the_mock_rig_over_serial(tmp_path):
    path = EXAMPLES / "diy-serial.toml"
    m1, s1 = os.openpty()
    m2, s2 = os.openpty()
    relay = _Relay(m1, m2)
    telemetry = tmp_path / "diy.csv"
    try:
        rig_url = f"serial://{os.ttyname(s1)}?baud=115200"
        host_url = f"serial://{os.ttyname(s2)}?baud=115200"
        # The mock rig takes protocol, geometry, [template] and [mock_rig] from the same file.
        with MockRigProcess(
            ["--config", str(path), "--serial", rig_url, "--json"], capture_stdout=True
        ) as rig:
            run = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "seacue",
                    "run",
                    "--config",
                    str(path),
                    "--rig",
                    host_url,
                    "--duration",
                    "7",
                    "--no-keys",
                    "--telemetry",
                    str(telemetry),
                    "--json",
                ],
                capture_output=True,
                text=True,
                timeout=120,
            )
            code = rig.stop()
    finally:
        relay.stop()
        for fd in (m1, s1, m2, s2):
            os.close(fd)
    assert run.returncode == 0, run.stderr
    res = json.loads(run.stdout)
    assert res["held_unsafe"] == 0 and res["stop_reason"] == "duration"
    # No feedback: the engage ramp (0.045 m at 0.02 m/s, 2.3 s), the 3 s soft start, then
    # running until 7 s; the fade and the park ramp after it.
    assert "running" in res["phases"] and res["phases"][-2:] == ["parking", "parked"]
    assert code == 0
    s = json.loads(rig.stdout)
    assert s["protocol"] == "template"
    assert "mock template rig listening on" in rig.stderr
    # Every frame the service sent arrived whole and decoded (a relay or framing fault would
    # show as rejected bytes): 7 s, the fade and the park ramp at 100 Hz are about 1100
    # frames, every one accepted but the start and stop strings.
    assert (
        s["accepted"] == res["packets_sent"] - 2
        and s["accepted"] >= 1000
        and s["starts"] == 1
        and s["stops"] == 1
    )
    assert sum(s["rejected_by_reason"].values()) == 0, s["rejected_by_reason"]
    assert s["final_state"] == "PARKED"
    assert telemetry.stat().st_size > 1000
