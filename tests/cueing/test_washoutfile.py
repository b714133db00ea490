"""Where ``seacue washout plot`` takes its ``[washout]`` table from."""

import pytest

from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.cueing.washoutfile import washout_table
from seacue.errors import ConfigError


def test_a_preset_by_name():
    assert washout_table() == ({"preset": "ship"}, "preset", "preset ship")
    assert washout_table(preset_from="--preset").where == "--preset"
    for name in CLASSICAL_PRESETS:
        assert washout_table(preset=name).table == {"preset": name}
    with pytest.raises(ConfigError, match="--preset: unknown preset 'nope'; valid: ship, "):
        washout_table(preset="nope", preset_from="--preset")


def test_a_file_with_a_washout_table(tmp_path):
    f = tmp_path / "w.toml"
    f.write_text('[washout]\npreset = "flight"\n[washout.classical]\ntilt_limit_deg = 12\n')
    table, where, name = washout_table(str(f), preset="ship")  # the file wins over the preset
    assert table == {"preset": "flight", "classical": {"tilt_limit_deg": 12}}
    assert where == f"{f}: washout" and name == f"{f} (preset flight)"
    f.write_text("[washout.classical]\ntilt_limit_deg = 12\n")
    assert washout_table(f).name == f"{f} (preset ship)"  # the preset a table defaults to
    f.write_text("[rig]\nhome_height = 1.0\n")
    with pytest.raises(ConfigError, match=r"w\.toml: no \[washout\] table"):
        washout_table(f)
