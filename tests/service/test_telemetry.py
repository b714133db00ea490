"""Streamed telemetry: rows reach the file while the run goes on, the buffer stays small,
Parquet round trips (and a cut Parquet run is readable and recoverable), and a bad path or a
missing pyarrow stops the run before anything is sent to the rig."""

import math
import signal
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from seacue.errors import ConfigError
from seacue.frames import G
from seacue.platform import StewartGeometry
from seacue.service.config import ServiceConfig, TelemetrySettings
from seacue.service.runner import ServiceRunner
from seacue.service.telemetry import (
    COLUMNS,
    FORMAT_VERSION,
    TelemetryWriter,
    check_telemetry,
    header_lines,
    open_telemetry,
    read_telemetry,
    read_telemetry_header,
    recover_parquet,
)

GEOM = StewartGeometry.default()


class SteadySource:
    name = "test"
    finished = False

    def start(self, now):
        pass

    def read(self, now):
        return (np.array([0.2 * np.sin(now), 0.0, -G]), np.zeros(3), np.zeros(3))

    def stats(self):
        return {}

    def close(self):
        pass


class RecordingTransport:
    """Stands in for the rig link: records every send, answers nothing."""

    def __init__(self):
        self.sent = []

    def send(self, data):
        self.sent.append(data)

    def receive(self, max_messages=64):
        return []

    def close(self):
        pass


def _tolerant_rig(service_tools):
    """The in-process mock rig on the monotonic clock, with a 2 s command timeout instead of
    0.2 s: these tests are about the telemetry, and on a loaded machine a stall of the test
    process longer than 0.2 s would otherwise fault the rig."""
    import time

    from seacue.rigsim.actuators import MockRigParams
    from seacue.rigsim.native import MockRig

    link = service_tools.InProcessRig(clock=time.monotonic)
    link.rig = MockRig(GEOM, MockRigParams(ramp_speed=1.0, timeout_s=2.0), link.now)
    return link


def _row(t, phase="running", gate="", refusal="", rejected=0):
    """A row in COLUMNS order with values that depend on t (to check round trips)."""
    vals = [t] + [math.sin(t + i) for i in range(17)]
    vals.append(phase)
    vals += [1.0 + 0.01 * math.cos(t + i) for i in range(12)]
    vals += ["ENGAGED", 12.5 + t, 0.01 * t, "interpolate", gate, refusal, rejected]
    assert len(vals) == len(COLUMNS)
    return tuple(vals)


def _cfg(tmp_path, rate_hz=100.0, **tele):
    base = ServiceConfig()
    return replace(
        base,
        rate_hz=rate_hz,
        telemetry=TelemetrySettings(**{"file": str(tmp_path / "t.csv"), **tele}),
        origin="test.toml",
        text='[service]\nrate_hz = 100.0\n[telemetry]\nfile = "t.csv"\n',
    )


def test_csv_rows_reach_the_file_within_flush_s_of_tick_time(tmp_path):
    path = tmp_path / "t.csv"
    w = TelemetryWriter(path, "csv", header_lines("test.toml", "a = 1"), flush_s=1.0, max_rows=500)
    # The header is on disk before the first row.
    assert read_telemetry_header(path)[0] == FORMAT_VERSION
    assert read_telemetry(path)["t"].size == 0
    worst = 0.0
    for k in range(400):
        t = k * 0.01
        w.add(_row(t))
        if k % 7 == 0:
            on_disk = read_telemetry(path)["t"]
            # What is not on disk yet is the rows since the last write: at most flush_s of
            # tick time (the write happens on the first row at or past last + flush_s).
            lag = t - on_disk[-1]
            worst = max(worst, lag)
            assert lag < 1.0, (t, on_disk[-1])
            assert w.buffered <= 100  # 1 s at 100 Hz
    assert worst > 0.9  # the check above looked at a nearly full buffer (it can fail)
    w.close()
    w.close()  # idempotent
    c = read_telemetry(path)
    assert c["t"].size == 400 and w.rows == 400 and w.overflow == 0
    assert path.read_text().endswith("# end of telemetry: 400 rows\n")
    # Floats round trip exactly (shortest repr), strings and counts keep their types.
    np.testing.assert_array_equal(c["f_x"], [math.sin(k * 0.01 + 0) for k in range(400)])
    assert c["phase"].dtype == object and set(c["phase"]) == {"running"}
    assert c["input_rejected"].dtype == np.int64


def test_string_values_cannot_break_a_csv_line(tmp_path):
    path = tmp_path / "t.csv"
    w = TelemetryWriter(path, "csv", header_lines())
    geom = np.zeros(6)
    w.record(0.0, None, 0.0, 0.0, geom, "fault", geom + 1, None, "NONE", 1.0, math.nan,
             "hold", "velocity+acceleration", 'roll 0.2, "outside"\nrange', 3)  # fmt: skip
    w.close()
    c = read_telemetry(path)
    assert c["refusal"][0] == "roll 0.2; 'outside' range"
    assert c["gate"][0] == "velocity+acceleration" and c["rig_state"][0] == "NONE"
    assert math.isnan(c["f_x"][0]) and math.isnan(c["fb_l1"][0]) and c["input_rejected"][0] == 3


def test_a_2000_hz_writer_keeps_its_buffer_bounded(tmp_path):
    cfg = _cfg(tmp_path, rate_hz=2000.0)
    w = open_telemetry(cfg)
    biggest = 0
    for k in range(30_000):
        w.add(_row(k * 0.0005))
        biggest = max(biggest, w.buffered)
    # 256 rows at most (0.128 s at 2000 Hz), whatever the run's length: 3e4 rows (15 s) would
    # have been 3e4 rows in memory before.
    assert biggest <= 256 and w.max_rows == 256
    w.close()
    assert w.rows == 30_000 and read_telemetry(cfg.telemetry.file)["t"].size == 30_000


def test_a_write_error_is_counted_and_the_loop_goes_on(tmp_path, caplog):
    w = TelemetryWriter(tmp_path / "t.csv", "csv", header_lines(), flush_s=0.1)

    def full_disk():
        raise OSError(28, "No space left on device")

    w.add(_row(0.0))
    sink = w._sink

    def failing_take():  # the rows are handed over, then the write fails
        sink.discard()
        return full_disk

    sink.take = failing_take
    for k in range(1, 50):
        w.add(_row(k * 0.01))  # never raises
    w.close()
    assert w.rows == 1 and w.overflow == 49 and "No space left" in w.error
    assert "writing failed" in caplog.text


def test_bad_path_fails_before_anything_is_sent(tmp_path):
    bad = tmp_path / "no such dir" / "t.csv"
    cfg = _cfg(tmp_path, file=str(bad))
    link = RecordingTransport()
    with pytest.raises(ConfigError, match=r"telemetry\.file: cannot write") as exc:
        ServiceRunner(cfg, source=SteadySource(), transport=link)
    assert str(bad) in str(exc.value)
    assert link.sent == []
    with pytest.raises(ConfigError, match=r"telemetry\.file: .*does not exist"):
        check_telemetry(cfg.telemetry)
    with pytest.raises(ConfigError, match=r"telemetry\.file: .*is a directory"):
        check_telemetry(TelemetrySettings(file=str(tmp_path)))


def test_missing_pyarrow_fails_before_anything_is_sent(tmp_path, monkeypatch):
    for name in ("pyarrow", "pyarrow.ipc", "pyarrow.parquet"):
        monkeypatch.setitem(sys.modules, name, None)  # import raises ImportError
    cfg = _cfg(tmp_path, file=str(tmp_path / "t.parquet"), format="parquet")
    link = RecordingTransport()
    with pytest.raises(ConfigError, match=r"telemetry\.format = 'parquet' needs pyarrow") as e:
        ServiceRunner(cfg, source=SteadySource(), transport=link)
    assert "pip install 'seacue[parquet]'" in str(e.value)
    assert link.sent == [] and list(tmp_path.iterdir()) == []
    with pytest.raises(ConfigError, match="needs pyarrow"):
        check_telemetry(cfg.telemetry)


def test_parquet_round_trip(tmp_path):
    pytest.importorskip("pyarrow")  # in the dev extra: this runs in CI
    cfg = _cfg(tmp_path, file=str(tmp_path / "t.parquet"), format="parquet")
    w = open_telemetry(cfg)
    staging = tmp_path / "t.parquet.arrows"
    rows = [_row(k * 0.01, gate="velocity" if k % 10 == 0 else "", rejected=k // 3)
            for k in range(1000)]  # fmt: skip
    for r in rows:
        w.add(r)
    assert staging.exists() and not (tmp_path / "t.parquet").exists()  # streaming
    w.close()
    assert not staging.exists()
    c = read_telemetry(tmp_path / "t.parquet")
    assert list(c) == list(COLUMNS)
    for i, name in enumerate(COLUMNS):
        want = [r[i] for r in rows]
        if c[name].dtype == object:
            assert c[name].tolist() == want, name
        else:
            np.testing.assert_array_equal(c[name], want, err_msg=name)
    header = read_telemetry_header(tmp_path / "t.parquet")
    assert header[0] == FORMAT_VERSION and "config test.toml:" in header
    assert '  file = "t.csv"' in header


def test_a_cut_parquet_run_is_readable_and_recoverable(tmp_path):
    pytest.importorskip("pyarrow")
    path = tmp_path / "t.parquet"
    w = TelemetryWriter(path, "parquet", header_lines("cut.toml"), flush_s=0.5)
    for k in range(230):
        w.add(_row(k * 0.01))
    w._sink.fh.flush()  # the process dies here: no close, no conversion
    staging = tmp_path / "t.parquet.arrows"
    size = staging.stat().st_size
    with open(staging, "r+b") as fh:
        fh.truncate(size - 40)  # and its last write was cut short
    c = read_telemetry(path)  # falls back to the stream
    # Rows up to the last complete batch: the flushes at t = 0, 0.5, 1.0, 1.5 wrote rows up
    # to t = 1.5; the last batch (up to t = 2.0) was cut.
    assert c["t"][-1] == pytest.approx(1.5, abs=1e-9) and c["t"].size == 151
    # A new run refuses to overwrite the rows of the cut one.
    with pytest.raises(ConfigError, match="earlier run that did not finish"):
        TelemetryWriter(path, "parquet", header_lines())
    out = subprocess.run(
        [sys.executable, "-m", "seacue.service.recover", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert "151 rows" in out.stdout and not staging.exists()
    np.testing.assert_array_equal(read_telemetry(path)["t"], c["t"])
    assert read_telemetry_header(path)[-1] == "config cut.toml:"
    assert recover_parquet is not None


def test_the_run_closes_telemetry_before_restoring_signal_handlers(tmp_path, monkeypatch,
                                                                   service_tools):  # fmt: skip
    base = ServiceConfig()
    cfg = replace(
        _cfg(tmp_path, rate_hz=50.0),
        duration_s=4.0,
        status_interval_s=0.0,
        engage=replace(base.engage, soft_start_s=0.2, park_fade_s=0.2),
    )

    runner = ServiceRunner(cfg, source=SteadySource(), transport=_tolerant_rig(service_tools))
    events = []
    close = runner.telemetry.close
    real_signal = signal.signal

    def closing():
        events.append("close")
        close()

    def setting(sig, handler):
        events.append(("signal", sig, handler == runner._on_signal))
        return real_signal(sig, handler)

    monkeypatch.setattr(runner.telemetry, "close", closing)
    monkeypatch.setattr(signal, "signal", setting)
    res = runner.run()
    assert res["exit_code"] == 0
    # Installed (True), then closed, then restored (False).
    assert events[:2] == [("signal", signal.SIGINT, True), ("signal", signal.SIGTERM, True)]
    assert events[2] == "close"
    assert events[3:] == [("signal", signal.SIGINT, False), ("signal", signal.SIGTERM, False)]
    c = read_telemetry(cfg.telemetry.file)
    assert c["t"].size == res["ticks"]
    # The phases as strings, the soft start and the park fade included; rig_state is NONE
    # until the first feedback and a state name after it.
    phases = list(dict.fromkeys(c["phase"]))
    assert phases == [
        "connecting",
        "ready",
        "engaging",
        "soft_start",
        "running",
        "park_fade",
        "parking",
        "parked",
    ]
    assert c["rig_state"][0] == "NONE" and set(c["rig_state"][1:]) <= {
        "PARKED",
        "ENGAGING",
        "ENGAGED",
        "PARKING",
    }
    assert runner.write_telemetry() == cfg.telemetry.file  # closed already: idempotent


def test_telemetry_plot_gives_the_cue_gain_its_own_axis(tmp_path):
    pytest.importorskip("matplotlib")
    from seacue.service.telemetry import plot_telemetry

    path = tmp_path / "t.csv"
    w = TelemetryWriter(path, "csv", header_lines())
    phases = ["engaging"] * 50 + ["soft_start"] * 100 + ["running"] * 200 + ["park_fade"] * 50
    for k, ph in enumerate(phases):
        w.add(_row(k * 0.01, phase=ph))
    w.close()
    png = tmp_path / "t.png"
    fig = plot_telemetry(read_telemetry(path), GEOM.stroke, png, "test run")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert fig._suptitle.get_text().startswith("test run: telemetry over 4.0 s")
    att, gain, pos, lengths = fig.axes
    assert att.get_ylabel() == "angle [deg]" and gain.get_ylabel() == "cue gain [0-1]"
    assert pos.get_ylabel() == "position [m]" and lengths.get_ylabel() == "actuator length [m]"
    assert lengths.get_xlabel() == "time [s]"
    names = [t.get_text() for t in att.get_legend().get_texts()]
    assert names == ["ship roll", "platform roll", "ship pitch", "platform pitch"]  # no gain
    names = [t.get_text() for t in gain.get_legend().get_texts()]
    assert names == ["phase engaging", "phase soft_start", "phase park_fade", "cue gain"]
    for a in fig.axes:
        assert a.get_title()
    assert "stroke limits" in [t.get_text() for t in lengths.get_legend().get_texts()]


def test_a_crash_in_the_loop_keeps_every_row_recorded(tmp_path, service_tools):

    base = ServiceConfig()
    cfg = replace(
        _cfg(tmp_path, rate_hz=50.0),
        status_interval_s=0.0,
        engage=replace(base.engage, soft_start_s=0.2),
    )
    runner = ServiceRunner(cfg, source=SteadySource(), transport=_tolerant_rig(service_tools))

    class Broken:
        """A washout stage that fails on its 20th step."""

        def __init__(self, inner):
            self.inner, self.k = inner, 0

        def reset(self):
            self.inner.reset()

        def step(self, f, w, euler=None):
            self.k += 1
            if self.k == 20:
                raise RuntimeError("stage failed")
            return self.inner.step(f, w, euler)

    runner.washout = Broken(runner.washout)
    res = runner.run()  # the failure fades to neutral and parks; it does not escape
    assert res["exit_code"] == 3 and res["error"] == "RuntimeError: stage failed"
    # Every tick is in the file, the failing one included (it records the last safe
    # setpoint), through the park, and the file was closed.
    rows = runner.stats.ticks + runner.stats.errors
    text = (tmp_path / "t.csv").read_text()
    c = read_telemetry(tmp_path / "t.csv")
    assert runner.stats.errors == 1
    assert c["t"].size == rows and text.endswith(f"{rows} rows\n")
    assert c["phase"][-1] == "parked" and "park_fade" in set(c["phase"])


def test_a_value_of_the_wrong_kind_is_recorded_as_nan_never_raised(tmp_path, caplog):
    path = tmp_path / "t.csv"
    w = TelemetryWriter(path, "csv", header_lines())
    ok = np.ones(6)
    # A pose that is not an array and a count that is not a number: the tick goes on.
    w.record(0.0, None, 0.0, 1.0, None, "running", [1.0] * 6, ok, "ENGAGED", 5.0, 0.0,
             "hold", "", "", "many")  # fmt: skip
    w.record(0.01, None, 0.0, 1.0, ok * 0.1, "running", ok, ok, "ENGAGED", 5.0, 0.0,
             "hold", "", "", 2)  # fmt: skip
    w.close()
    c = read_telemetry(path)
    assert c["t"].tolist() == [0.0, 0.01] and w.overflow == 0
    assert np.isnan(c["pose_x"][0]) and c["pose_x"][1] == 0.1
    assert c["cmd_l1"][0] == 1.0 and c["input_rejected"].tolist() == [-1, 2]
    assert "recorded as nan" in caplog.text


def test_background_writer_keeps_every_row_and_reports_a_failed_write(tmp_path):
    # The service's writer writes on its own thread: every row still reaches the file in
    # order, and a write that fails there is counted like one in the caller.
    path = tmp_path / "bg.csv"
    w = TelemetryWriter(path, "csv", header_lines(), flush_s=0.05, background=True)
    for k in range(2000):
        w.add(_row(k * 0.001))
    w.close()
    c = read_telemetry(path)
    assert w.rows == 2000 and c["t"].size == 2000
    np.testing.assert_array_equal(c["t"], np.arange(2000) * 0.001)  # (written with %r)
    bad = TelemetryWriter(tmp_path / "bg2.csv", "csv", header_lines(), flush_s=0.05,
                          background=True)  # fmt: skip
    bad.add(_row(0.0))
    bad.flush()
    sink = bad._sink

    def failing_take():
        sink.discard()

        def full_disk():
            raise OSError(28, "No space left on device")

        return full_disk

    sink.take = failing_take
    for k in range(1, 100):
        bad.add(_row(k * 0.01))
    bad.close()
    assert bad.rows + bad.overflow == 100 and bad.overflow > 0 and "No space" in bad.error
