"""The UDP motion source against other peers, floods, restarts and spoofed sequences (issue 10,
items 3, 6 and 7), over real loopback sockets with a fake receiver clock, and the status face
(age, health, accepted, rejected, mode) the runner reads."""

import logging
import math
import os
import socket
import time
from dataclasses import replace

import pytest

from seacue.errors import ConfigError
from seacue.frames import G
from seacue.service.config import SourceSettings
from seacue.service.motioninput import encode_json_motion, encode_motion
from seacue.service.sources import UdpSource

F0 = (0.0, 0.0, -G)
Z = (0.0, 0.0, 0.0)
KEY = bytes(range(32))
BASE = SourceSettings(kind="udp", read_budget_us=1e5)  # no wall-clock drops on a busy machine


class Peer:
    """A sender on its own port."""

    def __init__(self, src, key=None):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.src, self.key, self.seq = src, key, 0

    def send(self, t, seq=None, f=F0):
        self.seq = self.seq + 1 if seq is None else seq
        data = encode_motion(self.seq, round(t * 1e6), f, Z, Z, key=self.key)
        self.sock.sendto(data, self.src.address)

    def raw(self, data):
        self.sock.sendto(data, self.src.address)

    def close(self):
        self.sock.close()


@pytest.fixture
def udp():
    made = []

    def make(settings=BASE, **kw):
        src = UdpSource("127.0.0.1", 0, replace(settings, **kw))
        peers = [Peer(src, kw.get("key")) for _ in range(2)]
        made.append((src, peers))
        return src, *peers

    yield make
    for src, peers in made:
        src.close()
        for p in peers:
            p.close()


def test_allow_list_accepts_only_the_listed_peer(udp, caplog):
    probe = Peer(type("S", (), {"address": ("127.0.0.1", 9)})())
    port_a = probe.port
    probe.close()  # the port is free again: bind it for the allowed peer
    src = UdpSource("127.0.0.1", 0, replace(BASE, allow=(f"localhost:{port_a}",)))
    a, b = Peer(src), Peer(src)
    a.sock.close()
    a.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    a.sock.bind(("127.0.0.1", port_a))
    try:
        with caplog.at_level(logging.WARNING):
            for k in range(5):
                a.send(1.0 + 0.01 * k)
                b.send(1.0 + 0.01 * k)
                src.read(0.01 * k)
        assert src.accepted == 5 and dict(src.rejected) == {"peer": 5}
        warn = [r.getMessage() for r in caplog.records if "peer" in r.getMessage()]
        assert len(warn) == 1  # once per reason
        assert f"127.0.0.1:{b.port}" in warn[0] and "source.udp.allow" in warn[0]
    finally:
        a.close(), b.close(), src.close()


def test_allow_host_without_port_and_bad_entries():
    src = UdpSource("127.0.0.1", 0, replace(BASE, allow=("127.0.0.1",)))
    a, b = Peer(src), Peer(src)
    try:
        a.send(1.0, seq=1)
        b.send(1.01, seq=2)
        src.read(0.0)
        assert src.accepted == 2 and not src.rejected
    finally:
        a.close(), b.close(), src.close()
    with pytest.raises(ConfigError, match=r"source\.udp\.allow: 'host:x'"):
        UdpSource("127.0.0.1", 0, replace(BASE, allow=("host:x",)))


def test_first_sender_is_latched_then_released_after_seq_forget(udp, caplog):
    src, a, b = udp(seq_forget_s=0.5)
    with caplog.at_level(logging.INFO):
        for k in range(10):
            a.send(10.0 + 0.01 * k)
            b.send(50.0 + 0.01 * k)
            src.read(0.01 * k)
    assert src.accepted == 10 and dict(src.rejected) == {"peer": 10}
    assert src.stats()["sender"] == f"127.0.0.1:{a.port}"
    logs = [r.getMessage() for r in caplog.records]
    assert any(f"listening to 127.0.0.1:{a.port}" in m for m in logs)
    assert any(f"127.0.0.1:{b.port} refused" in m and "source.udp.allow" in m for m in logs)
    # a goes quiet; b's datagrams stay refused until 0.5 s without an accepted sample.
    with caplog.at_level(logging.INFO):
        for k in range(10, 100):
            b.send(50.0 + 0.01 * k)
            src.read(0.01 * k)
    # Released at the first read more than 0.5 s after a's last sample (t = 0.09 s).
    assert src.stats()["sender"] == f"127.0.0.1:{b.port}"
    assert src.rejected["peer"] == 10 + (59 - 10 + 1)  # ticks 10..59 refused, 60.. heard
    assert any("released" in r.getMessage() for r in caplog.records)


def test_key_file_accepts_v2_only(udp, tmp_path):
    path = tmp_path / "motion.key"
    path.write_text(KEY.hex() + "\n")
    os.chmod(path, 0o600)
    src, a, _ = udp(key_file=str(path))
    keyed = Peer(src, KEY)
    try:
        keyed.send(1.0)
        a.send(1.01)  # v1
        a.raw(encode_json_motion(F0, Z, Z, t=1.02))
        src.read(0.0)
        assert src.accepted == 1 and dict(src.rejected) == {"unkeyed": 2}
        assert src.stats()["keyed"] is True
    finally:
        keyed.close()


def test_read_budget_bounds_count_and_newest_valid_sample_wins(udp):
    src, a, _ = udp(read_max=64)
    bad = bytearray(encode_motion(1, 1, F0, Z, Z))
    bad[30] ^= 0xFF  # bad CRC
    for _ in range(150):  # fits the socket's default receive buffer
        a.raw(bytes(bad))
    a.send(5.0, f=(0.25, 0.0, -G))  # the newest, valid
    out = src.read(0.0)
    assert out is not None and out[0][0] == pytest.approx(0.25)
    # 64 decoded (the newest first: 1 valid, 63 bad CRC), 87 dropped undecoded.
    assert src.accepted == 1 and dict(src.rejected) == {"crc": 63, "budget": 87}


def test_read_budget_bounds_time_under_a_json_flood(udp):
    """A flood of JSON lines that parse in full before they are refused (an unknown key with
    380 numbers, about 2 kB: the longest the decoder parses). Before: up to 256 were parsed
    per tick with no time bound (with nested lines, ticks of up to 514 ms)."""
    src, a, _ = udp(replace(BASE, read_budget_us=500.0, read_max=10_000))
    pad = ", ".join(["1.5"] * 380)
    line = '{"f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0], "pad": [' + pad + "]}"
    n = 40  # the flood that fits the socket's default receive buffer (the kernel drops more)
    for _ in range(n):
        a.raw(line.encode())
    a.send(5.0)
    t0 = time.perf_counter()
    out = src.read(0.0)
    took = time.perf_counter() - t0
    assert src.datagrams == n + 1
    assert out is not None  # the valid newest one was decoded first
    assert src.rejected["budget"] > 0 and sum(src.rejected.values()) == n
    # Decoding stops after the first line past 0.5 ms (one line takes about 0.1 ms): 10 ms
    # allows for a loaded test machine; all 40 lines take several ms.
    assert took < 0.01


def test_restarted_simulator_is_heard_after_seq_forget(udp):
    """Before: a simulator restarted and counting from 1 was rejected for good (400 of 400)."""
    src, a, _ = udp(seq_forget_s=2.0)
    for k in range(300):
        a.send(100.0 + 0.01 * k, seq=1000 + k)
        src.read(0.01 * k)
    heard = None
    for k in range(400):  # restart: seq from 1, its clock from 0
        now = 3.0 + 0.01 * k
        a.send(0.01 * k, seq=1 + k)
        src.read(now)
        if heard is None and src.accepted > 300:
            heard = now
    # Forgotten 2 s after the last accepted sample (t = 2.99 s): heard at 4.99-5.00 s.
    assert heard == pytest.approx(2.99 + 2.0, abs=0.011)  # one tick: the first read past 2 s
    refused = sum(src.rejected.values())
    assert set(src.rejected) <= {"stale", "clock"} and refused in (199, 200)
    assert src.accepted == 300 + 400 - refused
    assert src.stats()["forgotten"] == 1


def test_spoofed_seq_locks_out_at_most_seq_forget(udp):
    src, a, b = udp(seq_forget_s=0.5)
    for k in range(50):
        a.send(1.0 + 0.01 * k)
        src.read(0.01 * k)
    # From another port: refused as a peer, no effect on the sequence.
    b.send(1.5, seq=a.seq + 2**31 - 1)
    a.send(1.5)
    src.read(0.5)
    assert src.accepted == 51 and src.rejected == {"peer": 1}
    # From the sender's own port (the worst case): the spoof is accepted once, then the
    # real stream is stale, but only until 0.5 s without an accepted sample.
    a.send(1.51, seq=a.seq + 2**31 - 1)
    src.read(0.51)
    a.seq -= 2**31 - 1
    back = None
    for k in range(2, 150):
        a.send(1.5 + 0.01 * k)
        src.read(0.5 + 0.01 * k)
        if back is None and src.accepted > 52:
            back = 0.5 + 0.01 * k
    assert back is not None and back - 0.51 <= 0.5 + 0.011


def test_time_stamp_far_from_the_sender_clock_is_refused_and_does_not_block(udp):
    src, a, _ = udp(seq_forget_s=2.0)
    for k in range(20):
        a.raw(encode_json_motion(F0, Z, Z, t=50.0 + 0.01 * k))
        src.read(0.01 * k)
    a.raw(encode_json_motion(F0, Z, Z, t=1e300))  # before: blocked every later line
    a.raw(encode_json_motion(F0, Z, Z, t=5000.0))  # valid JSON, 4950 s from the clock
    a.raw(encode_json_motion(F0, Z, Z, t=50.2))
    src.read(0.2)
    assert src.accepted == 21 and dict(src.rejected) == {"json": 1, "clock": 1}
    assert (
        "clock" in src.receiver.messages["clock"]
        and "seq_forget_s" in (src.receiver.messages["clock"])
    )


def test_status_face_ages_and_health(udp):
    src, a, _ = udp(replace(BASE, stale_s=0.2))
    assert src.health(0.0) == "no data yet" and src.age(0.0) == math.inf
    assert src.mode == "interpolate" and src.accepted == 0
    a.send(1.0)
    src.read(0.0)
    assert src.health(0.1) == "ok" and src.age(0.1) == pytest.approx(0.1)
    bad = b'{"f": [0, 0, -9.8], "omega": [0, 0, 0], "eulr": [0, 0, 0]}'
    out = []
    for k in range(1, 6):
        a.raw(bad)
        out.append(src.read(0.1 * k))
    # The sample is given while it is at most stale_s old, then not.
    assert [o is not None for o in out] == [True, True, False, False, False]
    assert src.health(0.5) == "rejecting" and src.age(0.5) == pytest.approx(0.5)
    assert src.health(0.8) == "silent"
    st = src.stats()
    assert st["accepted"] == 1 and st["rejected"] == {"json": 5} and st["mode"] == "interpolate"
