"""The OMCT benchmark's choice of washout (no test is run here)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "omct.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("seacue_bench_omct", _PATH)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("argv", [["--set", "boat"], ["--set", "optimal", "--preset", "ship"]])
def test_bad_set_is_refused(bench, argv, capsys):
    with pytest.raises(SystemExit) as exc:
        bench.main(argv)
    assert exc.value.code == 2
    assert "--set: one of ship, ship-classical, flight, optimal, mpc, mpc-preview" in (
        capsys.readouterr().err
    )


def test_help_names_the_sets(bench, capsys):
    with pytest.raises(SystemExit) as exc:
        bench.main(["--help"])
    assert exc.value.code == 0
    assert "--set NAME" in capsys.readouterr().out
