"""Public names that moved still resolve at their old path, with a DeprecationWarning."""

from __future__ import annotations

import importlib
import sys

import pytest

import seacue.imu
import seacue.tools


@pytest.mark.parametrize("name", ["read_imu_log", "to_vehicle_motion", "ImuLog", "Mounting"])
def test_tools_names_resolve_to_the_imu_package_with_a_warning(name: str) -> None:
    with pytest.warns(DeprecationWarning, match=rf"seacue\.tools\.{name} moved to seacue\.imu"):
        old = getattr(seacue.tools, name)
    assert old is getattr(seacue.imu, name)


@pytest.mark.parametrize(
    ("old", "new", "name"),
    [
        ("seacue.tools.imulog", "seacue.imu.readers", "read_imu_log"),
        ("seacue.tools.imumotion", "seacue.imu.motion", "to_vehicle_motion"),
    ],
)
def test_old_modules_reexport_with_a_warning(old: str, new: str, name: str) -> None:
    sys.modules.pop(old, None)  # the warning is given when the shim is first imported
    with pytest.warns(DeprecationWarning, match=rf"{old} moved to {new}"):
        module = importlib.import_module(old)
    assert getattr(module, name) is getattr(importlib.import_module(new), name)


def test_unknown_names_still_raise() -> None:
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        _ = seacue.tools.nothing_here
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        _ = seacue.imu.nothing_here
