"""``ServiceRunner`` owns what it opens: as a context manager it closes its transport (the one
given or the configured link), its source and its telemetry file on the way out, also when
the block raises, and a runner that fails half-way through construction closes what it had
opened. Closing twice closes once."""

import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from seacue.errors import ConfigError
from seacue.frames import G
from seacue.service.config import ServiceConfig
from seacue.service.iothread import ThreadedSender
from seacue.service.runner import ServiceRunner


class CountingSource:
    """Level, still motion; counts start() and close()."""

    name = "test"
    finished = False

    def __init__(self):
        self.closed = 0

    def start(self, now):
        pass

    def read(self, now):
        return np.array([0.0, 0.0, -G]), np.zeros(3), np.zeros(3)

    def stats(self):
        return {}

    def close(self):
        self.closed += 1


def _counting(transport):
    """``transport`` with its close() calls counted in ``transport.closed``."""
    transport.closed = 0
    inner = transport.close

    def close():
        transport.closed += 1
        inner()

    transport.close = close
    return transport


def _cfg(tmp_path, **over):
    base = ServiceConfig()
    return replace(
        base,
        rate_hz=50.0,
        status_interval_s=0.0,
        engage=replace(base.engage, soft_start_s=0.2, park_fade_s=0.2),
        telemetry=replace(base.telemetry, file=str(tmp_path / "t.csv")),
        **over,
    )


def _ended(path):
    return path.read_text().splitlines()[-1].startswith("# end of telemetry")


def test_the_with_block_closes_the_given_transport_source_and_telemetry(tmp_path, service_tools):
    link = _counting(service_tools.InProcessRig())
    src = CountingSource()
    cfg = _cfg(tmp_path)
    with ServiceRunner(cfg, source=src, transport=link) as runner:
        runner.session.request_engage()
        for k in range(20):
            link.now = k * cfg.dt
            runner.tick(k * cfg.dt, k * cfg.dt)
        assert link.closed == 0 and src.closed == 0 and not _ended(tmp_path / "t.csv")
    assert link.closed == 1 and src.closed == 1 and _ended(tmp_path / "t.csv")
    runner.close()  # idempotent
    assert link.closed == 1 and src.closed == 1


def test_the_transport_is_closed_when_the_block_raises(tmp_path, service_tools):
    link = _counting(service_tools.InProcessRig())
    src = CountingSource()
    with pytest.raises(RuntimeError, match="the body failed"):
        with ServiceRunner(_cfg(tmp_path), source=src, transport=link):
            raise RuntimeError("the body failed")
    assert link.closed == 1 and src.closed == 1 and _ended(tmp_path / "t.csv")


def test_a_run_inside_the_block_closes_each_thing_once(tmp_path, service_tools):
    link = _counting(service_tools.InProcessRig(clock=time.monotonic))
    src = CountingSource()
    with ServiceRunner(_cfg(tmp_path, duration_s=1.0), source=src, transport=link) as runner:
        res = runner.run()
        # run() closes the source and the telemetry; the link stays open for the caller.
        assert src.closed == 1 and link.closed == 0 and _ended(tmp_path / "t.csv")
    assert res["exit_code"] == 0 and res["rig_final_state"] == "PARKED"
    assert link.closed == 1 and src.closed == 1
    assert runner.write_telemetry() == str(tmp_path / "t.csv")  # still answers after close


def test_the_configured_link_is_opened_and_closed_by_the_runner(tmp_path, service_tools):
    port = service_tools.free_udp_port()
    base = ServiceConfig()
    cfg = replace(_cfg(tmp_path), link=replace(base.link, url=f"udp://127.0.0.1:{port}"))
    assert cfg.send_thread  # the default: the link behind the sender thread
    with ServiceRunner(cfg, source=CountingSource()) as runner:
        sender = runner.transport
        assert isinstance(sender, ThreadedSender)
        sock = sender.transport.sock
        assert sock.fileno() >= 0 and sender._thread.is_alive()
    assert sock.fileno() == -1  # the socket is closed
    assert not sender._thread.is_alive()


def test_a_failed_construction_closes_what_it_had_opened(tmp_path, service_tools):
    writers = sum(t.name == "seacue-telemetry" for t in threading.enumerate())
    link = _counting(service_tools.InProcessRig())
    cue = lambda t: np.zeros(6)  # noqa: E731 - a cue without its source is refused
    with pytest.raises(ConfigError, match="a cue function needs its source"):
        ServiceRunner(_cfg(tmp_path), transport=link, cue=cue)
    # The telemetry file had been opened (before the source and the link): it is closed and
    # its writer thread gone; the given transport is not the runner's yet.
    assert _ended(tmp_path / "t.csv")
    assert sum(t.name == "seacue-telemetry" for t in threading.enumerate()) == writers
    assert link.closed == 0
