"""Rig files: the four tables, a service config read whole, and the mock rig's overrides."""

import ast
from pathlib import Path

import pytest

import seacue.service.config
from seacue.errors import ConfigError
from seacue.rigsim.actuators import MockRigParams
from seacue.service.rigfile import RigConfig, load_rig_config


def _imports(module) -> set[str]:
    tree = ast.parse(Path(module.__file__).read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):  # function-local imports count too
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_the_service_config_does_not_import_the_rig_file_reader():
    # Before: service.config imported service.rigfile inside parse_config, and rigfile
    # imported service.config inside load_rig_config (a cycle).
    assert "seacue.service.rigfile" not in _imports(seacue.service.config)


def test_rig_file_tables_and_errors(tmp_path):
    path = tmp_path / "rig.toml"
    path.write_text(
        "[rig]\nmax_velocity = 0.3\n[mock_rig]\nramp_speed = 0.5\n[moog]\nmode = 'length'\n"
    )
    rig = load_rig_config(path)
    assert rig.geometry.max_velocity == 0.3 and rig.moog.mode == "length"
    assert MockRigParams(**rig.mock_rig).ramp_speed == 0.5 and rig.protocol is None
    path.write_text("[moog]\nheave_sign = 2\n")
    with pytest.raises(ConfigError, match=r"rig\.toml: moog\.heave_sign: 2\.0 is not one of"):
        load_rig_config(path)
    path.write_text("[template]\nbits = 40\n")
    with pytest.raises(
        ConfigError, match=r"template\.bits: 40 is outside the allowed range \[1, 32\]"
    ):
        load_rig_config(path)
    path.write_text("mock_rig = 3\n")
    with pytest.raises(ConfigError, match=r"rig\.toml: \[mock_rig\] must be a table"):
        load_rig_config(path)


def test_a_rig_config_built_in_code_checks_its_mock_rig_table():
    with pytest.raises(ConfigError, match=r"^mock_rig: unknown key\(s\) ramp; valid keys"):
        RigConfig(mock_rig={"ramp": 1.0})
    with pytest.raises(ConfigError, match=r"^mock_rig\.ramp_speed must be in \[0\.001, 10\.0\]"):
        RigConfig(mock_rig={"ramp_speed": 100})
