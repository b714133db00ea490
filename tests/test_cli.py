"""The command line: --help everywhere, the demo end to end with its JSON keys and files."""

import json

import pytest

from seacue.cli import main

DEMO_KEYS = {
    "duration_s",
    "rate_hz",
    "ticks",
    "deadline_misses",
    "packets_sent",
    "feedback_received",
    "rig_final_state",
    "min_length_m",
    "max_length_m",
    "stroke_m",
}


@pytest.mark.parametrize("cmd", [[], ["demo"], ["mock-rig"]])
def test_help(cmd, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--help"])
    assert exc.value.code == 0
    assert "usage: seacue" in capsys.readouterr().out


@pytest.mark.slow
def test_demo_json_and_files(tmp_path, capsys):
    code = main(["demo", "--duration", "3", "--json", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    res = json.loads(out)  # stdout holds exactly one JSON object
    assert code == 0
    assert DEMO_KEYS <= set(res)
    # 3 s of running at 100 Hz, then the fade to neutral and the park take their own ticks.
    assert res["duration_s"] == 3.0 and res["rate_hz"] == 100.0 and res["ticks"] >= 300
    assert res["phases"][-2:] == ["parking", "parked"]
    assert res["rig_final_state"] == "PARKED"
    assert res["packets_sent"] >= 300 and res["feedback_received"] > 0
    assert res["mock_rig"]["final_state"] == "PARKED"
    lo, hi = res["stroke_m"]
    assert lo <= res["min_length_m"] <= res["max_length_m"] <= hi
    assert res["held_unsafe"] == 0 and res["mock_rig_exit_code"] == 0
    assert (tmp_path / "telemetry.csv").stat().st_size > 10_000
    assert (tmp_path / "telemetry.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = (tmp_path / "telemetry.csv").read_text().splitlines()
    header = next(ln for ln in lines if not ln.startswith("#"))
    assert any("config seacue demo" in ln for ln in lines[:5])
    assert header.startswith("t,f_x,") and "fb_l6,rig_state" in header


def test_bad_option_value_is_a_clear_error(capsys):
    assert main(["demo", "--duration", "-1"]) == 2
    assert "duration must be in (0, 3600] s, got -1.0" in capsys.readouterr().err


def test_washout_plot(tmp_path, capsys):
    params = tmp_path / "w.toml"
    params.write_text('[washout]\npreset = "flight"\n[washout.classical]\ntilt_limit_deg = 12\n')
    assert (
        main(
            [
                "washout",
                "plot",
                "--params",
                str(params),
                "--rate",
                "50",
                "--out",
                str(tmp_path),
                "--json",
            ]
        )
        == 0
    )
    res = json.loads(capsys.readouterr().out)
    for name in ("bode.png", "steps.png", "vestibular.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
    # The flight set's surge high-pass at a 10 s period (see the README).
    x = res["at_10s_period"]["acceleration"]["x"]
    assert abs(x["gain"] - 0.24) < 0.01 and abs(x["phase_deg"] - 148) < 2
    params.write_text('[washout]\npreset = "flight"\n[washout.classical]\ntilt_limt = 12\n')
    assert main(["washout", "plot", "--params", str(params), "--out", str(tmp_path)]) == 2
    assert "unknown classical washout parameter(s) tilt_limt" in capsys.readouterr().err


def test_washout_preset_choices(capsys):
    from seacue.cli import WASHOUT_PRESETS
    from seacue.cueing.presets import CLASSICAL_PRESETS

    assert WASHOUT_PRESETS == tuple(CLASSICAL_PRESETS)
    # Before: "--preset.preset: unknown preset 'nope'".
    with pytest.raises(SystemExit) as exc:
        main(["washout", "plot", "--preset", "nope", "--out", "x"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "argument --preset: invalid choice: 'nope'" in err and "--preset.preset" not in err


def test_washout_plot_reads_the_service_config(tmp_path, capsys):
    from seacue.service.config import EXAMPLE_CONFIG

    svc = tmp_path / "svc.toml"
    svc.write_text(EXAMPLE_CONFIG.replace('preset = "ship" ', 'preset = "flight"'))
    assert main(["washout", "plot", "--params", str(svc), "--out", str(tmp_path), "--json"]) == 0
    x = json.loads(capsys.readouterr().out)["at_10s_period"]["acceleration"]["x"]
    assert abs(x["gain"] - 0.24) < 0.01  # the flight set, as in test_washout_plot


@pytest.mark.parametrize("cmd", [["ship", "turning"], ["ship", "zigzag"]])
def test_ship_manoeuvres_say_their_model(cmd, capsys):
    with pytest.raises(SystemExit):
        main([*cmd, "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "4-DOF model (surge, sway, yaw, roll) unless --dof 3" in out
    assert "4 (with roll; the default)" in out


def test_ship_zigzag_reports_the_dof(capsys):
    args = ["ship", "zigzag", "--angle-deg", "10", "--ship", "kvlcc2-model"]
    assert main([*args, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["dof"] == 4
    assert main([*args, "--dof", "3"]) == 0
    assert "(3-DOF)" in capsys.readouterr().out


def test_missing_config_files_are_named(tmp_path, capsys):
    gone = str(tmp_path / "gone.toml")
    for cmd in (["run", "--no-keys"], ["rig", "info"], ["config", "check"]):
        args = [*cmd, gone] if cmd[0] == "config" else [*cmd, "--config", gone]
        assert main(args) == 2, cmd
        err = capsys.readouterr().err
        assert "gone.toml" in err and "Traceback" not in err
