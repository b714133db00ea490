"""A ship scenario by built-in name or from a TOML file."""

import pytest

from seacue.errors import ConfigError
from seacue.ship.scenariofile import load_scenario, read_scenario_file
from seacue.ship.simulation import Scenario, scenario_preset


def test_a_name_is_a_builtin_scenario():
    assert load_scenario("seaway") == scenario_preset("seaway")
    with pytest.raises(ConfigError, match="unknown scenario 'storm'; valid scenarios"):
        load_scenario("storm")


def test_a_toml_file_is_read(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[scenario]\nship = "yacht-12"\nrudder_times = [0.0]\nrudder_deg = [15.0]\n')
    sc = load_scenario(str(f))
    assert sc == Scenario(ship="yacht-12", rudder_times=(0.0,), rudder_deg=(15.0,))
    assert read_scenario_file(f) == sc
    (tmp_path / "empty.toml").write_text("")
    assert load_scenario(tmp_path / "empty.toml") == Scenario()  # no table: the defaults


def test_file_errors_name_the_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[scenario]\nshipp = "yacht-12"\n')
    with pytest.raises(ConfigError, match=r"s\.toml: scenario: unknown key\(s\) shipp"):
        load_scenario(str(f))
    f.write_text('[scenari]\nship = "yacht-12"\n')
    with pytest.raises(ConfigError, match=r"unknown key\(s\) scenari; valid keys: scenario"):
        load_scenario(str(f))
