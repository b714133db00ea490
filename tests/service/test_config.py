"""Service config: the example runs as it is, errors name file, key, value and range."""

import tomllib

import pytest

from seacue.cli import main
from seacue.errors import ConfigError
from seacue.service.config import EXAMPLE_CONFIG, ServiceConfig, load_config, parse_config


def test_example_parses_to_the_defaults(tmp_path):
    path = tmp_path / "seacue.toml"
    path.write_text(EXAMPLE_CONFIG)
    cfg = load_config(path)
    assert cfg.rate_hz == 100.0 and cfg.source.kind == "ship"
    assert cfg.link.url == "udp://127.0.0.1:7701" and cfg.link.protocol == "native"
    assert cfg.washout.attitude_channel
    assert cfg.source.scenario.ship == "bulk-160"  # the 'seaway' preset
    assert cfg.text == EXAMPLE_CONFIG


def _err(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_config(path)
    return str(exc.value)


def test_errors_name_file_key_value_and_range(tmp_path):
    msg = _err(tmp_path, "[service]\nrate_hz = 5000\n")
    assert "bad.toml: service.rate_hz: 5000.0 is outside the allowed range [1.0, 2000.0]" in msg
    msg = _err(tmp_path, "[servce]\nrate_hz = 50\n")
    assert "bad.toml: unknown key(s) servce; valid keys:" in msg and "service" in msg
    msg = _err(tmp_path, '[link]\nprotocol = "mog"\n')
    assert "link.protocol: 'mog' is not one of native, moog, template" in msg
    msg = _err(tmp_path, '[link]\nurl = "tcp://x:1"\n')
    assert "link.url: unsupported transport URL" in msg
    msg = _err(tmp_path, "[washout.classical]\ntilt_rate_limt_deg = 2\n")
    assert "washout.classical: unknown classical washout parameter(s) tilt_rate_limt_deg" in msg
    msg = _err(tmp_path, "[source.ship]\nhs = 40\n")
    assert "scenario.hs: 40.0 is outside [0.0, 30.0]" in msg
    msg = _err(tmp_path, '[source]\nkind = "replay"\n')
    assert "source.replay.file: required" in msg
    msg = _err(tmp_path, "[rig]\nstroke = [0.9]\n")
    assert "rig.stroke: expected 2 values, got 1" in msg
    msg = _err(tmp_path, "[service\n")
    assert "bad.toml: invalid TOML" in msg


def test_overrides():
    cfg = ServiceConfig().with_overrides(
        source="udp://127.0.0.1:9000",
        rig="serial:///dev/ttyUSB0?baud=250000",
        duration_s=5,
        telemetry="t.csv",
    )
    assert cfg.source.kind == "udp" and cfg.source.listen == ("127.0.0.1", 9000)
    assert cfg.link.url.startswith("serial://") and cfg.duration_s == 5.0
    assert cfg.telemetry.file == "t.csv"
    with pytest.raises(ConfigError, match="--source: expected udp://HOST:PORT"):
        ServiceConfig().with_overrides(source="serial:///dev/ttyS0")
    # Before: --source tcp://... answered "expected udp://..., serial://... or loop://", and
    # --source loop:// then "--source: expected udp://HOST:PORT". Now one message, no loop://.
    for url in ("loop://", "tcp://x:1"):
        with pytest.raises(ConfigError) as exc:
            ServiceConfig().with_overrides(source=url)
        assert "expected udp://HOST:PORT" in str(exc.value) and "loop" not in str(exc.value)[:60]
    assert ServiceConfig().with_overrides(rig="loop://").link.url == "loop://"
    with pytest.raises(ConfigError, match="--rig: bad address"):
        ServiceConfig().with_overrides(rig="udp://nohost")


def test_config_cli(tmp_path, capsys):
    assert main(["config", "example"]) == 0
    out = capsys.readouterr().out
    assert tomllib.loads(out)["link"]["url"] == "udp://127.0.0.1:7701"
    path = tmp_path / "c.toml"
    path.write_text(out)
    assert main(["config", "check", str(path), "--json"]) == 0
    assert '"valid": true' in capsys.readouterr().out
    path.write_text("[engage]\nsoft_start_s = -1\n")
    assert main(["config", "check", str(path)]) == 2
    assert "engage.soft_start_s: -1.0 is outside the allowed range" in capsys.readouterr().err


def test_parse_config_without_file():
    cfg = parse_config({"service": {"rate_hz": 250}})
    assert cfg.dt == pytest.approx(0.004)


def test_mock_rig_table_is_checked_and_kept(tmp_path):
    cfg = parse_config({"mock_rig": {"timeout_s": 0.5, "ramp_speed": 0.2}})
    assert cfg.mock_rig == {"timeout_s": 0.5, "ramp_speed": 0.2}
    msg = _err(tmp_path, "[mock_rig]\nramp_sped = 1\n")
    assert "bad.toml: mock_rig: unknown key(s) ramp_sped" in msg
    msg = _err(tmp_path, "[mock_rig]\nramp_speed = 100\n")
    assert "bad.toml: mock_rig.ramp_speed must be in [0.001, 10.0], got 100.0" in msg
    assert "[mock_rig]" in EXAMPLE_CONFIG


@pytest.mark.parametrize("value", ['"big"', '[1, "x", 2]', "true"])
def test_a_string_for_a_washout_number_is_a_config_error(tmp_path, value):
    # Before: ValueError "could not convert string to float: 'b'" with a traceback.
    msg = _err(tmp_path, f"[washout.classical]\nforce_scale = {value}\n")
    assert "washout.classical: force_scale must be a number or 3 numbers, got" in msg


def test_scenario_errors_name_the_table_once(tmp_path):
    msg = _err(tmp_path, '[source.ship]\nrudder_times = "x"\n')
    # Before: "bad.toml: source.ship: bad.toml: source.ship: could not convert ...".
    assert msg.count("source.ship") == 1 and msg.startswith(str(tmp_path / "bad.toml"))


def test_a_bad_scenario_value_names_its_key_and_type(tmp_path):
    # Before: "bad.toml: source.ship: could not convert string to float: 'x'" (no key named).
    msg = _err(tmp_path, '[source.ship]\nrudder_times = "x"\n')
    assert "bad.toml: source.ship.rudder_times: expected a list of numbers, got 'x'" in msg
    msg = _err(tmp_path, '[source.ship]\nhs = "big"\n')
    assert "bad.toml: source.ship.hs: expected a number, got 'big'" in msg
