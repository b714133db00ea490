"""The rig commands: ``seacue rig info`` (text and JSON, config file) and the mock-rig's option
errors, through ``main([...])``."""

import json
import math
import socket
import subprocess
import sys

import pytest

from seacue.cli import main
from seacue.platform import StewartGeometry
from seacue.service.config import EXAMPLE_CONFIG


def test_rig_info_json_default_rig(capsys):
    assert main(["rig", "info", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    g = StewartGeometry.default()
    assert res["stroke_m"] == [0.86, 1.26]
    assert res["home_lengths_m"] == pytest.approx(g.home_lengths.tolist(), abs=1e-12)
    # Heave ends in closed form (pure heave keeps each leg's horizontal offset r).
    d = g.platform_joints[0] - g.base_joints[0]
    r2 = d[0] ** 2 + d[1] ** 2
    neg, pos = res["excursions"]["heave"]
    assert pos == pytest.approx(0.9 - math.sqrt(0.86**2 - r2), abs=1e-6)
    assert neg == pytest.approx(0.9 - math.sqrt(1.26**2 - r2), abs=1e-6)
    assert res["excursions_deg"]["roll"][1] == pytest.approx(
        math.degrees(res["excursions"]["roll"][1])
    )
    assert 1.0 < res["condition_number_home"] < 10.0


def test_rig_info_text_and_config(tmp_path, capsys):
    cfg = tmp_path / "rig.toml"
    cfg.write_text("[rig]\nhome_height = 1.0\nstroke = [0.95, 1.45]\nbase_radius = 1.0\n")
    assert main(["rig", "info", "--config", str(cfg)]) == 0
    out = capsys.readouterr().out
    assert "stroke 0.95 .. 1.45 m" in out and "heave" in out and "deg" in out
    cfg.write_text("[rig]\nhome_height = 1.0\n[washot]\nx = 1\n")
    assert main(["rig", "info", "--config", str(cfg)]) == 2
    err = capsys.readouterr().err
    # A rig file or a service config: the valid tables are the service config's.
    assert "unknown key(s) washot; valid keys: engage, limits, link, mock_rig, moog, rig" in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--protocol", "moog", "--serial", "loop://"], "Ethernet (UDP) only"),
        (["--protocol", "template", "--template", "<A1><A2>"], "exactly once"),
        (["--serial", "tcp://x:1"], "unsupported transport URL"),
    ],
)
def test_mock_rig_option_errors(args, message, capsys):
    assert main(["mock-rig", "--port", "0", *args]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("cmd", [["rig"], ["rig", "info"]])
def test_help(cmd, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--help"])
    assert exc.value.code == 0
    assert "usage: seacue rig" in capsys.readouterr().out


def test_rig_info_reads_the_service_config(tmp_path, capsys):
    # Before: "unknown key(s) engage, limits, link, ..." and exit 2 for the service config.
    cfg = tmp_path / "svc.toml"
    cfg.write_text(
        EXAMPLE_CONFIG.replace("# [rig] ", "[rig]  ").replace(
            "# stroke = [0.86, 1.26]", "stroke = [0.90, 1.30]"
        )
    )
    assert main(["rig", "info", "--config", str(cfg), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stroke_m"] == [0.9, 1.3]
    # The whole file is validated, as seacue run would: a bad key elsewhere is named.
    cfg.write_text(EXAMPLE_CONFIG.replace("soft_start_s = 5.0", "soft_start_s = -5.0"))
    assert main(["rig", "info", "--config", str(cfg)]) == 2
    assert "engage.soft_start_s: -5.0 is outside the allowed range" in capsys.readouterr().err


def test_mock_rig_config_errors_name_the_file(tmp_path, capsys):
    assert main(["mock-rig", "--config", str(tmp_path / "gone.toml")]) == 2
    assert "gone.toml" in capsys.readouterr().err
    cfg = tmp_path / "svc.toml"
    cfg.write_text(EXAMPLE_CONFIG + "\n[mock_rig]\ntimeout_s = 100\n")
    assert main(["mock-rig", "--config", str(cfg)]) == 2
    assert "svc.toml: mock_rig.timeout_s must be in [0.01, 60.0], got 100.0" in (
        capsys.readouterr().err
    )
    cfg.write_text(EXAMPLE_CONFIG + "\n[mock_rig]\ntimeoutt = 1\n")
    assert main(["mock-rig", "--config", str(cfg)]) == 2
    assert "svc.toml: mock_rig: unknown key(s) timeoutt" in capsys.readouterr().err
    assert main(["mock-rig", "--port", "0", "--telemetry", str(tmp_path / "no/t.csv")]) == 2
    assert "--telemetry: cannot write" in capsys.readouterr().err


def _free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def test_mock_rig_takes_protocol_address_and_tables_from_the_service_config(tmp_path):
    port = _free_udp_port()
    cfg = tmp_path / "svc.toml"
    text = EXAMPLE_CONFIG.replace('protocol = "native"', 'protocol = "moog"').replace(
        "udp://127.0.0.1:7701", f"udp://127.0.0.1:{port}"
    )
    cfg.write_text(text + "\n[mock_rig]\npower_up_s = 0.1\n")
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "seacue",
            "mock-rig",
            "--config",
            str(cfg),
            "--max-duration",
            "0.3",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert res["protocol"] == "moog" and res["host"] == "127.0.0.1" and res["port"] == port
    assert f"mock moog rig listening on udp://127.0.0.1:{port}" in r.stderr


def test_mock_rig_on_a_busy_port_is_a_clear_error():
    busy = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    busy.bind(("127.0.0.1", 0))
    port = busy.getsockname()[1]
    try:
        # Before: OSError "Address already in use" with a traceback, exit 1.
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "seacue",
                "mock-rig",
                "--port",
                str(port),
                "--max-duration",
                "0.2",
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
    finally:
        busy.close()
    assert r.returncode == 2
    assert f"cannot listen on udp://127.0.0.1:{port}: the port is in use" in r.stderr
    assert "Traceback" not in r.stderr


def test_mock_rig_help_shows_the_default_address(capsys):
    with pytest.raises(SystemExit):
        main(["mock-rig", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "(default 127.0.0.1," in out and "(default 7701," in out
