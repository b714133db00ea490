"""Transports: UDP on loopback, pyserial over loop:// and over a real pseudo-terminal pair,
the URL factory and its errors, and a native rig served over a serial stream."""

import os
import signal
import socket
import time

import pytest

from seacue.errors import ConfigError
from seacue.link.transport import (
    RigTransport,
    SerialTransport,
    UdpTransport,
    open_transport,
    parse_url,
)


def _read_until(fd, n, timeout=2.0):
    out = b""
    deadline = time.monotonic() + timeout
    while len(out) < n and time.monotonic() < deadline:
        try:
            out += os.read(fd, n - len(out))
        except BlockingIOError:
            time.sleep(0.005)
    return out


def test_loop_url_round_trip_and_protocol():
    with open_transport("loop://") as link:
        assert isinstance(link, SerialTransport) and isinstance(link, RigTransport)
        assert link.receive() == []
        link.send(b"\xff\xffF1")
        link.send(b"")  # nothing to send is not an error
        assert link.receive() == [b"\xff\xffF1"]
        assert link.sent == 1 and link.received == 1


def test_pseudo_terminal_pair_both_ways():
    master, slave = os.openpty()
    os.set_blocking(master, False)
    try:
        name = os.ttyname(slave)
        with open_transport(f"serial://{name}?baud=115200") as link:
            assert link.baudrate == 115200
            frame = bytes(range(256)) * 2  # every byte value, through a raw tty
            link.send(frame)
            assert _read_until(master, len(frame)) == frame
            os.write(master, b"hello rig")
            got = b""
            deadline = time.monotonic() + 2.0
            while got != b"hello rig" and time.monotonic() < deadline:
                got += b"".join(link.receive())
                time.sleep(0.005)
            assert got == b"hello rig"
    finally:
        os.close(master)
        os.close(slave)


def test_udp_url_and_datagrams():
    rig = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rig.bind(("127.0.0.1", 0))
    rig.settimeout(2.0)
    try:
        port = rig.getsockname()[1]
        with open_transport(f"udp://127.0.0.1:{port}") as link:
            link.send(b"abc")
            data, addr = rig.recvfrom(2048)
            assert data == b"abc" and addr == link.local_address
            rig.sendto(b"status", addr)  # the rig answers from the port it listens on
            assert _receive_n(link, 1) == [b"status"] and link.foreign == 0
    finally:
        rig.close()


@pytest.mark.parametrize(
    ("url", "match"),
    [
        ("tcp://1.2.3.4:5", "unsupported transport URL"),
        ("udp://127.0.0.1", r"bad address in 'udp://127.0.0.1': expected HOST:PORT"),
        ("udp://127.0.0.1:70000", "PORT in 0..65535"),
        ("udp://127.0.0.1:1?bnd=1", r"unknown option\(s\) bnd .*; valid: bind, reply_port"),
        ("udp://127.0.0.1:1?reply_port=x", r"bad reply_port 'x' .*: expected 1..65535 or any"),
        ("udp://127.0.0.1:1?reply_port=0", r"bad reply_port '0'"),
        ("serial://", "no serial device"),
        ("serial:///dev/ttyUSB0?baud=fast", "bad baud rate 'fast'"),
        ("serial:///dev/ttyUSB0?parity=N", r"unknown option\(s\) parity"),
    ],
)
def test_bad_urls(url, match):
    with pytest.raises(ConfigError, match=match):
        parse_url(url)


def test_missing_serial_device_is_a_clear_error():
    with pytest.raises(ConfigError, match="cannot open serial port '/dev/nonexistent-tty'"):
        open_transport("serial:///dev/nonexistent-tty?baud=9600")
    assert parse_url("serial://COM3?baud=9600") == {
        "kind": "serial",
        "port": "COM3",
        "baudrate": 9600,
    }


def test_native_stream_decoder_resyncs_on_magic_and_crc():
    from seacue.link.native import (
        FEEDBACK_MAGIC,
        Command,
        Kind,
        NativeStreamDecoder,
        encode_command,
    )

    good = encode_command(Command(1, 2, Kind.LENGTHS, (1.0,) * 6))
    corrupt = good[:30] + bytes([good[30] ^ 1]) + good[31:]
    dec = NativeStreamDecoder()
    out = dec.feed(b"xxSQ" + corrupt + good[:20])
    assert out == [] and dec.rejected["crc"] == 1
    assert dec.feed(good[20:] + good) == [good, good]
    # Skipped: the 4 bytes before the corrupt message's magic, and its 47 bytes after the
    # first (that first byte is the step taken when its CRC failed).
    assert dec.rejected["sync"] == 4 + len(corrupt) - 1
    assert NativeStreamDecoder(FEEDBACK_MAGIC).feed(good) == []


@pytest.mark.slow
@pytest.mark.parametrize("keyed", [False, True], ids=["v1", "v2"])
def test_native_mock_rig_over_a_pseudo_terminal(keyed, tmp_path):
    import json

    from seacue.link.native import (
        FEEDBACK_MAGIC,
        Command,
        Kind,
        NativeStreamDecoder,
        RigState,
        decode_feedback,
        encode_command,
    )
    from seacue.platform import StewartGeometry
    from seacue.rigsim.process import MockRigProcess

    home = tuple(StewartGeometry.default().home_lengths.tolist())
    key, extra = None, []
    if keyed:
        key = bytes(range(100, 132))
        (tmp_path / "rig.key").write_bytes(key)  # raw bytes (not hex) are a key too
        (tmp_path / "rig.key").chmod(0o600)
        extra = ["--key-file", str(tmp_path / "rig.key")]
    master, slave = os.openpty()
    os.set_blocking(master, False)
    feedback = NativeStreamDecoder(FEEDBACK_MAGIC, key=key)
    states = []
    try:
        url = f"serial://{os.ttyname(slave)}?baud=115200"
        with MockRigProcess(
            ["--serial", url, "--ramp-speed", "1.0", "--json", *extra], capture_stdout=True
        ) as rig:
            for seq in range(1, 101):
                os.write(master, encode_command(Command(seq, seq, Kind.LENGTHS, home), key))
                time.sleep(0.01)
                try:
                    chunk = os.read(master, 4096)
                except BlockingIOError:
                    chunk = b""
                states += [decode_feedback(m, key).state for m in feedback.feed(chunk)]
            code = rig.stop()
    finally:
        os.close(master)
        os.close(slave)
    assert code == 0
    s = json.loads(rig.stdout)
    assert s["accepted"] == 100 and s["final_state"] == "PARKED" and "serial" in s
    assert RigState.ENGAGED in states and feedback.dropped == 0
    assert s["version"] == (2 if keyed else 1)
    assert len(states) > 50


def test_full_serial_output_buffer_drops_messages_instead_of_spinning():
    # The far end never reads: once the pty's buffer is full, send() must return at once,
    # dropping (and counting) messages and never cutting one. An alarm ends the test if a
    # send() spins (pyserial's write with write_timeout=0 retries EAGAIN for ever).
    def _alarm(*_):
        raise TimeoutError("SerialTransport.send did not return within 10 s")

    master, slave = os.openpty()
    os.set_blocking(master, False)
    frame = b"\xff\xffF1" + bytes(range(1, 25))  # 28 bytes, all distinct after the magic
    n = 5000  # 140 kB: far more than a pty buffers
    old = signal.signal(signal.SIGALRM, _alarm)
    try:
        link = SerialTransport(os.ttyname(slave), 115200)
        signal.alarm(10)
        for _ in range(n):
            link.send(frame)
        signal.alarm(0)
        assert link.dropped > 0 and link.sent + link.dropped == n
        # What reached the far end is whole frames, then the start of the one still pending.
        got = b""
        while True:
            try:
                chunk = os.read(master, 65536)
            except BlockingIOError:
                break
            if not chunk:
                break
            got += chunk
        pending = len(link._pending)
        assert len(got) == link.sent * len(frame) - pending
        whole, part = divmod(len(got), len(frame))
        assert got == frame * whole + frame[:part]
        link.close()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
        os.close(master)
        os.close(slave)


def _udp(host="127.0.0.1"):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((host, 0))
    return s


def test_udp_accepts_datagrams_only_from_the_rig_address_and_port():
    # Everything in 127.0.0.0/8 is loopback: 127.0.0.2 stands for another machine, and a
    # second socket on 127.0.0.1 for another program on the rig's machine (a spoofer).
    rig, spoofer, other = _udp(), _udp(), _udp("127.0.0.2")
    try:
        with UdpTransport(rig.getsockname()) as link:
            addr = link.local_address
            other.sendto(b"forged status", addr)
            spoofer.sendto(b"spoofed status", addr)  # the rig's address, another port
            rig.sendto(b"status", addr)
            got = _receive_n(link, 1)
            assert got == [b"status"] and link.foreign == 2 and link.received == 1
    finally:
        for s in (rig, spoofer, other):
            s.close()


def test_udp_reply_port_escapes(caplog):
    rig, replies, spoofer, other = _udp(), _udp(), _udp(), _udp("127.0.0.2")
    try:
        # A rig that answers from one other fixed port: only that port is heard.
        with UdpTransport(rig.getsockname(), reply_port=replies.getsockname()[1]) as link:
            addr = link.local_address
            rig.sendto(b"from the listening port", addr)
            replies.sendto(b"status", addr)
            assert _receive_n(link, 1) == [b"status"] and link.foreign == 1
        # Any port of the rig's host, if asked for, with a warning.
        with caplog.at_level("WARNING", logger="seacue.link.transport"):
            link = UdpTransport(rig.getsockname(), reply_port="any")
        assert "from any port" in caplog.text
        with link:
            addr = link.local_address
            other.sendto(b"forged status", addr)
            spoofer.sendto(b"status", addr)
            assert _receive_n(link, 1) == [b"status"] and link.foreign == 1
        # No filter at all (a rig that answers from another address), with a warning.
        with caplog.at_level("WARNING", logger="seacue.link.transport"):
            link = UdpTransport(("localhost", 9), only_from_remote_host=False)
        assert "from any address" in caplog.text
        with link:
            assert link.remote_ip == "127.0.0.1"
            other.sendto(b"anyone", link.local_address)
            assert _receive_n(link, 1) == [b"anyone"] and link.foreign == 0
    finally:
        for s in (rig, replies, spoofer, other):
            s.close()


def test_udp_url_reply_port():
    assert parse_url("udp://10.0.0.5:991?reply_port=992") == {
        "kind": "udp",
        "remote": ("10.0.0.5", 991),
        "bind": None,
        "reply_port": 992,
    }
    assert parse_url("udp://10.0.0.5:991")["reply_port"] is None
    assert parse_url("udp://10.0.0.5:991?reply_port=any")["reply_port"] == "any"
    rig = _udp()
    try:
        port = rig.getsockname()[1]
        with open_transport(f"udp://127.0.0.1:{port}?reply_port={port + 1}") as link:
            assert link.reply_port == port + 1
        with open_transport(f"udp://127.0.0.1:{port}") as link:
            assert link.reply_port == port
    finally:
        rig.close()


def test_udp_rig_host_that_does_not_resolve_is_a_clear_error(monkeypatch):
    # No name lookup leaves this machine in tests: the resolver is replaced by one that fails.
    def _fail(name):
        raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")

    monkeypatch.setattr(socket, "gethostbyname", _fail)
    with pytest.raises(ConfigError, match=r"cannot resolve the rig's host 'rig\.example'"):
        UdpTransport(("rig.example", 9))


def _receive_n(link, n, timeout=2.0):
    got = []
    deadline = time.monotonic() + timeout
    while len(got) < n and time.monotonic() < deadline:
        got += link.receive()
        time.sleep(0.005)
    time.sleep(0.05)  # and nothing else arrives after them
    return got + link.receive()
