"""``seacue config check`` as a library call: the report of a config file."""

import json

import pytest

from seacue.errors import ConfigError
from seacue.service.checkreport import check_config_file, unreadable_report
from seacue.service.config import EXAMPLE_CONFIG

REPORT_KEYS = [
    "file",
    "valid",
    "rate_hz",
    "source",
    "washout_algorithm",
    "washout",
    "washout_attitude_channel",
    "protocol",
    "rig_url",
    "stroke_m",
    "telemetry",
    "rig_config",
    "errors",
    "warnings",
]


def test_the_example_config_is_valid(tmp_path):
    f = tmp_path / "svc.toml"
    f.write_text(EXAMPLE_CONFIG)
    check = check_config_file(str(f))
    res = check.as_dict()
    assert list(res) == REPORT_KEYS  # the keys and order seacue config check --json prints
    assert res["valid"] is True and res["errors"] == [] and check.errors == []
    assert res["file"] == str(f) and res["rig_config"] is None
    assert res["protocol"] == "native" and res["rig_url"] == "udp://127.0.0.1:7701"
    json.dumps(res)  # JSON as it is


def test_errors_and_warnings_are_split(tmp_path):
    f = tmp_path / "svc.toml"
    f.write_text('[telemetry]\nfile = "/nonexistent-dir/t.csv"\n')
    check = check_config_file(f)
    assert [e.keys for e in check.errors] == [("telemetry.file",)]
    assert sorted(map(str, check.findings)) == sorted(map(str, check.errors + check.warnings))
    res = check.as_dict()
    assert res["valid"] is False and res["errors"][0]["keys"] == ["telemetry.file"]


def test_an_unreadable_config_raises_and_has_its_report(tmp_path):
    f = tmp_path / "svc.toml"
    f.write_text("[servic]\n")
    with pytest.raises(ConfigError, match="servic") as exc:
        check_config_file(f)
    res = unreadable_report(f, exc.value)
    assert res["valid"] is False and res["warnings"] == []
    assert res["errors"] == [{"level": "error", "keys": [], "message": str(exc.value)}]
