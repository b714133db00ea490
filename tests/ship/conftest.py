"""Shared, session-scoped compiled ship models (each is compiled once per machine and cached),
the independent manoeuvre reference of tests/data, and a check of dealt direction shares."""

from pathlib import Path

import numpy as np
import pytest

from seacue.ship.maneuvers import Maneuvers
from seacue.ship.presets import KVLCC2, KVLCC2_MODEL


@pytest.fixture(scope="session")
def model_maneuvers():
    """KVLCC2 L7 model, 4-DOF, dt = 0.1 s, at U0 = 1.179 m/s and the self-propulsion rate."""
    return Maneuvers(KVLCC2_MODEL, dt=0.1, dof=4)


@pytest.fixture(scope="session")
def model_turn_35(model_maneuvers):
    return model_maneuvers.turning(35.0)


@pytest.fixture(scope="session")
def full_maneuvers():
    """KVLCC2 at full scale, 3-DOF, the Froude-scaled step 0.1 sqrt(45.714) s."""
    return Maneuvers(KVLCC2, dt=0.1 * (320.0 / 7.0) ** 0.5, dof=3)


@pytest.fixture(scope="session")
def maneuver_reference():
    """tests/data/kvlcc2_l7_maneuvers.csv as ``{name: value}`` (units in the file); computed
    by tests/ship/mmg_reference.py, an implementation of the MMG equations without seacue."""
    path = Path(__file__).parents[1] / "data" / "kvlcc2_l7_maneuvers.csv"
    rows = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    if rows[0] != "name,value,unit":
        raise ValueError(f"{path}: expected the header name,value,unit, got {rows[0]!r}")
    return {name: float(val) for name, val, _ in (r.split(",") for r in rows[1:])}


def _check_dealt_largest_first(var, groups):
    """The shares of a largest-first deal of sub-bins (variances ``var``) to directions
    (``groups``, one boolean mask per direction), as ``deal_directions`` does it.

    When a direction got its last (smallest) sub-bin it held the least variance, so its final
    load exceeds the final minimum by at most that sub-bin: an exact property of the rule, for
    any seed. The shares are thus ``1/n`` to within the smallest sub-bins (checked: 1 % of a
    share).
    """
    var = np.asarray(var)
    load = np.array([var[g].sum() for g in groups])
    assert load.sum() == pytest.approx(var.sum(), rel=1e-12)  # each sub-bin in one direction
    last = np.array([var[g].min() for g in groups])
    # 1e-9 of the total: the rule's tie-break nudge is 1e-12 of the largest sub-bin.
    assert np.all(load - load.min() <= last + 1e-9 * var.sum())
    share = load / var.sum()
    assert np.max(np.abs(share - 1.0 / len(groups))) <= 0.01 / len(groups)


@pytest.fixture(scope="session")
def dealt_largest_first():
    """Checks the direction shares of a dealt sea (see ``_check_dealt_largest_first``)."""
    return _check_dealt_largest_first
