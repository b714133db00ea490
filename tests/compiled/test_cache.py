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


def _named(name: str, scale: float) -> ca.Function:
    x = ca.SX.sym("x", 2)
    return ca.Function(name, [x], [scale * x[0] + x[1]])


def test_load_or_compile_builds_only_when_absent(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("SEACUE_CACHE_DIR", str(tmp_path))
    calls = []

    def build():
        calls.append(1)
        return [_named("seacue_test_g", 2.0)]

    caplog.set_level("INFO", logger="seacue.compiled.cache")
    out = ccache.load_or_compile("test|a", ["seacue_test_g"], build, "a keyed function")
    assert out is not None and calls == [1]
    assert out[0][0]([3.0, 1.0]).full().ravel()[0] == 7.0
    assert caplog.text.count("compiling a keyed function to C") == 1
    caplog.clear()
    again = ccache.load_or_compile("test|a", ["seacue_test_g"], build, "a keyed function")
    # Cached: loaded by name, the functions are not built again, nothing is announced.
    assert again is not None and again[1] == out[1] and calls == [1]
    assert again[0][0]([3.0, 1.0]).full().ravel()[0] == 7.0
    assert "compiling" not in caplog.text
    other = ccache.load_or_compile("test|b", ["seacue_test_g"], build, "a keyed function")
    assert other is not None and other[1] != out[1] and calls == [1, 1]
    with pytest.raises(ValueError, match="expected"):
        ccache.load_or_compile("test|c", ["seacue_other"], build, "a keyed function")


def test_expected_duration_from_the_last_compile(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("SEACUE_CACHE_DIR", str(tmp_path))
    tmp_path.mkdir(exist_ok=True)
    # 1e6 s per MB of C: the announced figure is the code size times that rate (the C of
    # this small function is a few kB, so some thousands of seconds); a compilation of under
    # 50 kB does not overwrite the rate (the compiler's start-up would dominate it).
    (tmp_path / "compile_times.json").write_text('{"seconds_per_mb": 1000000.0}')
    caplog.set_level("INFO", logger="seacue.compiled.cache")
    assert ccache.compile_casadi([_named("seacue_test_h", 3.0)], "a timed function") is not None
    line = next(r.getMessage() for r in caplog.records if "compiling a timed" in r.getMessage())
    kb = float(line.split("(")[1].split(" kB")[0])
    secs = float(line.split("expected about ")[1].split(" s")[0])
    assert kb >= 2.0
    assert secs == pytest.approx(1e3 * kb, rel=0.25)  # kB is printed to 1 kB
    assert "1000000.0" in (tmp_path / "compile_times.json").read_text()


def test_source_digest_follows_the_content(tmp_path):
    a = tmp_path / "a.py"
    a.write_text("x = 1\n")
    d1 = ccache.source_digest([a])
    assert ccache.source_digest([a]) == d1
    a.write_text("x = 2\n")
    assert ccache.source_digest([a]) != d1
