"""``seacue run`` killed with SIGKILL mid-run: the telemetry file holds its header and every
row up to within ``flush_s`` of the kill (CSV, and Parquet through its Arrow stream); a
telemetry path that cannot be written stops the run before anything reaches the rig."""

import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from seacue.rigsim.process import MockRigProcess
from seacue.service.telemetry import (
    COLUMNS,
    FORMAT_VERSION,
    read_telemetry,
    read_telemetry_header,
)

pytestmark = pytest.mark.slow

FLUSH_S = 1.0  # the default [telemetry] flush_s


def _last_t_csv(path):
    """Tick time of the last complete row in a CSV telemetry file (None before the first)."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return None
    lines = [ln for ln in text.split("\n")[:-1] if ln and not ln.startswith("#")]
    return float(lines[-1].split(",", 1)[0]) if len(lines) > 1 else None


def _last_t_stream(path):
    try:
        c = read_telemetry(path)
    except Exception:  # not created yet, or only the schema so far
        return None
    return float(c["t"][-1]) if c["t"].size else None


def _run_and_kill(tmp_path, service_tools, tele, last_t, fmt):
    """Start the service, watch the file grow for about 3 s of rows, kill -9 it.

    Returns the kill's tick time (estimated from the writes seen: within the 50 ms poll, less
    the lateness of the tick that made the write) and the tick times of the writes seen.
    """
    tools = service_tools
    src_port = tools.free_udp_port()
    with MockRigProcess(["--ramp-speed", "0.5"]) as rig:
        cfg = tools.write_config(tmp_path / "svc.toml", rig.port, src_port, tele)
        if fmt != "csv":
            with open(cfg, "a") as fh:
                fh.write(f'format = "{fmt}"\n')
        sender = tools.MotionSender(src_port)
        sender.start()
        svc = tools.start_service(cfg)
        try:
            # Poll the file every 50 ms. A write first seen at `seen` (not yet at `before`)
            # holds the row of tick time t: it was made in (before, seen], so the run's clock
            # started at or after before - t. The largest such bound is kept.
            start_bound = -float("inf")
            writes = []
            prev, before = None, time.monotonic()
            t_end = time.monotonic() + 30.0  # start-up bound (imports, the ship model)
            while time.monotonic() < t_end and svc.poll() is None:
                t = last_t(tele)
                seen = time.monotonic()
                if t is not None and t != prev:
                    writes.append(t)
                    start_bound = max(start_bound, before - t)
                    prev = t
                    if t > 3.0:
                        break
                before = seen
                time.sleep(0.05)
            assert svc.poll() is None, svc.communicate()[1].decode()
            # Kill late in a flush period: 0.8 s after a write was seen (the worst case is
            # just before the next write, flush_s after the last).
            time.sleep(0.8)
            killed_at = time.monotonic()
            svc.kill()
            svc.communicate(timeout=30)
        finally:
            sender.stop()
            if svc.poll() is None:
                svc.kill()
                svc.communicate()
    assert svc.returncode == -9
    return killed_at - start_bound, writes


def _check(tele, read_path, kill_t, writes, cfg_name):
    # Rows reached the file while the service was running: one write at the start, then
    # one per flush_s of tick time (a write is made on the first tick at or past the last
    # one's time plus flush_s: 10 ms at 100 Hz, plus slots a deadline miss skipped).
    assert len(writes) >= 3
    assert np.max(np.diff(writes)) <= FLUSH_S + 0.05, writes
    header = read_telemetry_header(read_path)
    assert header[0] == FORMAT_VERSION
    assert any(ln.startswith("config ") and ln.endswith(f"{cfg_name}:") for ln in header)
    assert '  kind = "udp"' in header and "  [telemetry]" in header  # the whole config
    c = read_telemetry(read_path)
    assert list(c) == list(COLUMNS)
    t = c["t"]
    # At most flush_s of rows is lost. The margin, 0.35 s: the kill's tick time is known to
    # the 50 ms poll, and on this shared 2-core machine a tick (and so the write it makes) can
    # run a few hundred ms late; a lost second plus 0.35 s still fails a file written only at
    # the end (no rows at all) or one that lost more than a flush period.
    assert t[-1] >= kill_t - FLUSH_S - 0.35, (t[-1], kill_t)
    # Every tick up to there, at 100 Hz; a deadline miss skips slots (a few per thousand
    # ticks here, more under load: hence 0.8).
    assert t.size >= 0.8 * 100 * t[-1]
    assert "running" in set(c["phase"]) or "soft_start" in set(c["phase"])


def test_kill9_loses_at_most_flush_s_of_csv_rows(tmp_path, service_tools):
    tele = tmp_path / "run.csv"
    kill_t, writes = _run_and_kill(tmp_path, service_tools, tele, _last_t_csv, "csv")
    _check(tele, tele, kill_t, writes, "svc.toml")
    assert not tele.read_text().rstrip("\n").endswith("rows")  # no end line: it was killed


@pytest.mark.soak  # the same rule as the CSV case above, through the Arrow stream (11 s)
def test_kill9_loses_at_most_flush_s_of_parquet_rows(tmp_path, service_tools):
    pytest.importorskip("pyarrow")  # in the dev extra: this runs in CI
    tele = tmp_path / "run.parquet"
    stream = tmp_path / "run.parquet.arrows"
    kill_t, writes = _run_and_kill(tmp_path, service_tools, tele, _last_t_stream, "parquet")
    assert not tele.exists() and stream.exists()  # killed before the conversion
    _check(tele, tele, kill_t, writes, "svc.toml")  # read from the stream
    out = subprocess.run(
        [sys.executable, "-m", "seacue.service.recover", str(tele)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert tele.exists() and not stream.exists()
    _check(tele, tele, kill_t, writes, "svc.toml")


def test_unwritable_telemetry_path_exits_2_and_sends_nothing(tmp_path, service_tools):
    rig = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rig.bind(("127.0.0.1", 0))
    rig.settimeout(1.0)
    bad = tmp_path / "missing" / "run.csv"
    cfg = service_tools.write_config(
        tmp_path / "svc.toml", rig.getsockname()[1], service_tools.free_udp_port(), bad
    )
    svc = service_tools.start_service(cfg)
    out, err = svc.communicate(timeout=60)
    assert svc.returncode == 2 and not out.strip()
    text = err.decode()  # (found by the pre-run checks, which name the key)
    assert "cannot write the telemetry file" in text and "telemetry.file" in text
    assert str(bad) in err.decode()
    with pytest.raises(TimeoutError):
        rig.recv(100)  # nothing reached the rig
    rig.close()
