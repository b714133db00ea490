"""Public names that moved still resolve at their old path, with a DeprecationWarning that
points at the importing line."""

from __future__ import annotations

import importlib
import subprocess
import sys
import warnings

import pytest

import seacue.imu
import seacue.tools
from seacue._moved import MOVED_MODULES

#: (old module, a public name it had, where that name is now). The names are those the old
#: docs showed (docs/protocol.md: RigCodec; docs/rigs.md: open_transport; docs/ship.md:
#: CFLAGS; docs/imu.md: read_imu_log, to_vehicle_motion) and one per split module.
CASES = [
    ("seacue.platform.codec", "RigCodec", "seacue.link.codec"),
    ("seacue.platform.codec", "RigSession", "seacue.link.session"),
    ("seacue.platform.codec", "Setpoint", "seacue.platform.setpoint"),
    ("seacue.platform.transport", "open_transport", "seacue.link.transport"),
    ("seacue.platform.native", "NativeCodec", "seacue.link.nativecodec"),
    ("seacue.platform.native", "encode_command", "seacue.link.native"),
    ("seacue.platform.mockrig", "MockRig", "seacue.rigsim.native"),
    ("seacue.platform.mockrig", "MockRigParams", "seacue.rigsim.actuators"),
    ("seacue.ccache", "CFLAGS", "seacue.compiled.cache"),
    ("seacue.cueing.filters", "ContinuousFilter", "seacue.filters"),
    ("seacue.ship.spectra", "jonswap_spectrum", "seacue.ship.waves.spectra"),
    ("seacue.tools.imulog", "read_imu_log", "seacue.imu.readers"),
    ("seacue.tools.imulog", "ImuLog", "seacue.imu.log"),
    ("seacue.tools.imumotion", "to_vehicle_motion", "seacue.imu.motion"),
]


@pytest.mark.parametrize(("old", "name", "new"), CASES)
def test_old_module_paths_resolve_with_a_warning(old: str, name: str, new: str) -> None:
    sys.modules.pop(old, None)  # the warning is given when the old path is first imported
    with pytest.warns(DeprecationWarning, match=rf"{old} moved to .*{new}"):
        module = importlib.import_module(old)
    assert getattr(module, name) is getattr(importlib.import_module(new), name)
    assert name in module.__all__


def test_every_old_module_path_imports() -> None:
    # Each target module exists and the stand-in lists the public names of all its targets.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for old, targets in MOVED_MODULES.items():
            sys.modules.pop(old, None)
            module = importlib.import_module(old)
            for t in targets:
                for n in getattr(importlib.import_module(t), "__all__", ()):
                    assert hasattr(module, n), f"{old}.{n}"
    with pytest.raises(AttributeError, match="has no attribute 'nothing_here'"):
        _ = module.nothing_here


def test_the_warning_points_at_the_importing_line(tmp_path) -> None:
    # A user sees the warning (Python shows DeprecationWarning where __main__ triggers it)
    # with their own file and line, not a line of the import machinery.
    script = tmp_path / "user.py"
    script.write_text("import seacue.platform.transport\n", encoding="utf-8")
    out = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=60, check=True
    )
    assert f"{script}:1: DeprecationWarning: seacue.platform.transport moved" in out.stderr


def test_a_module_that_exists_is_not_shadowed() -> None:
    import seacue.platform.chain

    assert type(seacue.platform.chain).__name__ == "module"
    assert "seacue.platform.chain" not in MOVED_MODULES


@pytest.mark.parametrize("name", ["read_imu_log", "to_vehicle_motion", "ImuLog", "Mounting"])
def test_tools_names_resolve_to_the_imu_package_with_a_warning(name: str) -> None:
    with pytest.warns(DeprecationWarning, match=rf"seacue\.tools\.{name} moved to seacue\.imu"):
        old = getattr(seacue.tools, name)
    assert old is getattr(seacue.imu, name)


def test_unknown_names_still_raise() -> None:
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        _ = seacue.tools.nothing_here
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        _ = seacue.imu.nothing_here


def test_a_moved_attribute_warning_points_at_the_reading_line(tmp_path) -> None:
    script = tmp_path / "user.py"
    script.write_text("import seacue.tools\nseacue.tools.read_imu_log\n", encoding="utf-8")
    out = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=60, check=True
    )
    assert f"{script}:2: DeprecationWarning: seacue.tools.read_imu_log moved" in out.stderr
