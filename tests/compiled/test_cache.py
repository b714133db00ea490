"""The compiled-library cache: one compilation per code and CPU, and a fallback to portable
flags for a compiler that refuses ``-march=native``."""

from __future__ import annotations

import os
import shutil
import stat

import casadi as ca
import pytest

from seacue.compiled import cache as ccache

pytestmark = pytest.mark.skipif(ccache.compiler() is None, reason="no C compiler")


def _func() -> ca.Function:
    x = ca.SX.sym("x", 2)
    return ca.Function("seacue_test_f", [x], [ca.vertcat(x[0] * x[1], ca.sin(x[0]))])


def test_compile_cache_and_values(tmp_path, monkeypatch):
    monkeypatch.setenv("SEACUE_CACHE_DIR", str(tmp_path))
    out = ccache.compile_casadi([_func()], "a test function")
    assert out is not None
    (f,), lib = out
    # Exact arithmetic: 2*3 and sin(2) as computed by libm (IEEE kept, no -ffast-math).
    y = f([2.0, 3.0]).full().ravel()
    assert y[0] == 6.0
    assert y[1] == pytest.approx(0.9092974268256817, abs=1e-15)
    mtime = os.stat(lib).st_mtime_ns
    again = ccache.compile_casadi([_func()], "a test function")
    assert again is not None and again[1] == lib
    assert os.stat(lib).st_mtime_ns == mtime  # reused, not rebuilt
    assert len(list(tmp_path.glob("*.so"))) == 1


def test_compiler_without_march_native_gets_portable_flags(tmp_path, monkeypatch):
    real_cc = shutil.which(ccache.compiler()[0])
    wrapper = tmp_path / "cc-no-native"
    wrapper.write_text(
        "#!/bin/sh\n"
        'for a in "$@"; do case "$a" in -march=*) echo "unknown $a" >&2; exit 1;; esac; done\n'
        f'exec "{real_cc}" "$@"\n'
    )
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("CC", str(wrapper))
    monkeypatch.setenv("SEACUE_CACHE_DIR", str(tmp_path / "cache"))
    out = ccache.compile_casadi([_func()], "a test function")
    assert out is not None
    assert out[0][0]([2.0, 3.0]).full().ravel()[0] == 6.0


def test_failing_compiler_returns_none(tmp_path, monkeypatch, caplog):
    bad = tmp_path / "cc-broken"
    bad.write_text("#!/bin/sh\necho broken >&2\nexit 1\n")
    bad.chmod(bad.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("CC", str(bad))
    monkeypatch.setenv("SEACUE_CACHE_DIR", str(tmp_path / "cache"))
    assert ccache.compile_casadi([_func()], "a test function") is None
    assert "broken" in caplog.text
    assert not list((tmp_path / "cache").glob("*.so"))
