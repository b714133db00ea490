"""Transports that carry rig messages: a small interface, UDP, serial, and a URL factory.

A transport moves opaque bytes; it knows nothing of what they mean (the codecs do). Every
call is non-blocking so the real-time loop owns timing.

- :class:`UdpTransport`: one datagram per message.
- :class:`SerialTransport` (pyserial): a byte stream; ``receive`` returns the bytes that have
  arrived as one chunk, and stream-aware decoders find the frames in it.
- :func:`open_transport` builds either from a URL:
  ``udp://HOST:PORT[?bind=HOST:PORT][&reply_port=N|any]`` (``reply_port``: see
  :class:`UdpTransport`),
  ``serial:///dev/ttyUSB0?baud=115200`` (``serial://COM3?baud=...`` on Windows), or a pyserial
  ``loop://`` URL for tests.
"""

from __future__ import annotations

import logging
import os
import socket
import sys
from typing import Any, Protocol, runtime_checkable
from urllib.parse import parse_qs, urlsplit

from seacue.errors import ConfigError

__all__ = ["RigTransport", "SerialTransport", "UdpTransport", "open_transport", "parse_url"]

log = logging.getLogger(__name__)


@runtime_checkable
class RigTransport(Protocol):
    """What the service needs from a link to a rig."""

    def send(self, data: bytes) -> None:
        """Send one message (never blocks)."""

    def receive(self, max_messages: int = 64) -> list[bytes]:
        """All messages waiting now, at most ``max_messages`` (never blocks)."""

    def close(self) -> None:
        """Release the link."""


class UdpTransport:
    """Datagrams to one remote address, from a bound local socket.

    Only the rig may feed the session a status: by default a datagram is accepted only from
    the rig's exact address and port (the one commands go to); any other is dropped and
    counted in ``foreign`` (the first one logged as a warning), so that neither another
    machine nor another program on the rig's machine can pose as the rig.

    Parameters
    ----------
    remote : (str, int)
        Rig address ``(host, port)``.
    bind : (str, int)
        Local address; port 0 takes a free port.
    max_size : int
        Largest datagram read [bytes]; larger ones are truncated by the OS and then rejected
        by the codec's size check.
    reply_port : int or "any", optional
        For a rig that answers from another port than it listens on: the one port its
        answers come from (an integer in 1..65535), or ``"any"`` to accept every port of the
        rig's address (logged as a warning: any program on the rig's machine can then pose
        as the rig). Default: the port in ``remote``.
    only_from_remote_host : bool
        False turns the filter off altogether (logged as a warning), for a rig that answers
        from another address; nothing then stops a forged status from any machine.

    Attributes
    ----------
    sent, received, send_errors, foreign : int
        Counters.
    reply_port : int or "any" or None
        The port datagrams are accepted from (None: no filter at all).

    Raises
    ------
    ConfigError
        If the rig's host name does not resolve or ``reply_port`` is not a port.
    """

    def __init__(
        self,
        remote: tuple[str, int],
        bind: tuple[str, int] = ("127.0.0.1", 0),
        max_size: int = 2048,
        only_from_remote_host: bool = True,
        reply_port: int | str | None = None,
    ) -> None:
        self.remote = (remote[0], int(remote[1]))
        self.max_size = int(max_size)
        self.only_from_remote_host = bool(only_from_remote_host)
        try:
            self.remote_ip = socket.gethostbyname(self.remote[0])
        except OSError as exc:
            raise ConfigError(f"cannot resolve the rig's host {self.remote[0]!r}: {exc}") from None
        self.reply_port: int | str | None
        if not self.only_from_remote_host:
            self.reply_port = None
            log.warning(
                "UDP link to %s:%d accepts datagrams from any address: any machine on the "
                "network can pose as the rig",
                *self.remote,
            )
        elif reply_port is None:
            self.reply_port = self.remote[1]
        elif reply_port == "any":
            self.reply_port = "any"
            log.warning(
                "UDP link to %s:%d accepts datagrams from any port of %s: any program on the "
                "rig's machine can pose as the rig",
                *self.remote,
                self.remote_ip,
            )
        elif isinstance(reply_port, int) and 1 <= reply_port <= 65535:
            self.reply_port = reply_port
        else:
            raise ConfigError(f"reply_port must be a port in 1..65535 or 'any', got {reply_port!r}")
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(bind)
        self.sock.setblocking(False)
        self.sent = 0
        self.received = 0
        self.send_errors = 0
        self.foreign = 0

    def _from_rig(self, addr: tuple[str, int]) -> bool:
        rp = self.reply_port
        if rp is None:
            return True
        return addr[0] == self.remote_ip and (rp == "any" or addr[1] == rp)

    @property
    def local_address(self) -> tuple[str, int]:
        """The bound ``(host, port)``."""
        host, port = self.sock.getsockname()[0:2]
        return host, port

    def send(self, data: bytes) -> None:
        """Send one datagram; an OS error (for example a full buffer) is counted and logged."""
        try:
            self.sock.sendto(data, self.remote)
            self.sent += 1
        except OSError as exc:
            self.send_errors += 1
            log.warning("UDP send to %s:%d failed: %s", *self.remote, exc)

    def receive(self, max_messages: int = 64) -> list[bytes]:
        """Datagrams waiting now (from the rig's address and reply port only)."""
        out: list[bytes] = []
        for _ in range(max_messages):
            try:
                data, addr = self.sock.recvfrom(self.max_size)
            except (BlockingIOError, InterruptedError):
                break
            except ConnectionRefusedError:
                # An ICMP port-unreachable from an earlier send: the rig is not there (yet).
                continue
            if not self._from_rig(addr):
                self.foreign += 1
                level = logging.WARNING if self.foreign == 1 else logging.DEBUG
                log.log(
                    level,
                    "dropped a datagram from %s:%d (not the rig at %s:%s)",
                    *addr[0:2],
                    self.remote_ip,
                    self.reply_port,
                )
                continue
            out.append(data)
            self.received += 1
        return out

    def close(self) -> None:
        """Close the socket."""
        self.sock.close()

    def __enter__(self) -> UdpTransport:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class SerialTransport:
    """A serial port (pyserial), non-blocking.

    Parameters
    ----------
    port : str
        A device (``/dev/ttyUSB0``, ``COM3``) or a pyserial URL (``loop://``).
    baudrate : int
        Baud rate [bit/s].

    Attributes
    ----------
    sent, received : int
        Messages written in full, chunks read.
    dropped : int
        Messages dropped because the port took none of their bytes, or the previous one had
        not left the output buffer (the link is slower than the message rate); never queued,
        so nothing stale is sent later.
    send_errors : int
        Writes that failed.

    Notes
    -----
    A write that the OS takes only in part keeps its remainder, which is written first on the
    next :meth:`send`, so frames are never cut; if that remainder still cannot go out, the new
    message is dropped (and counted).

    On POSIX the bytes go straight to the port's non-blocking file descriptor with
    ``os.write``: a full output buffer (a far end that does not read, a link slower than the
    stream) takes nothing and the message is dropped. pyserial's own ``write`` with
    ``write_timeout=0`` retries EAGAIN in a loop (pyserial 3.5), i.e. spins until the far end
    drains. Other ports (Windows, ``loop://``) use pyserial's ``write``.
    """

    def __init__(self, port: str, baudrate: int = 115200) -> None:
        import serial

        self.port_name = port
        self.baudrate = int(baudrate)
        kw: dict[str, Any] = {"baudrate": self.baudrate, "timeout": 0}
        if not port.startswith("loop://"):
            kw["write_timeout"] = 0  # non-blocking writes on a real port
        try:
            self.port = serial.serial_for_url(port, **kw)
        except (serial.SerialException, ValueError) as exc:
            raise ConfigError(f"cannot open serial port {port!r}: {exc}") from None
        self._fd = self._posix_fd()
        self._pending = b""
        self.sent = 0
        self.received = 0
        self.dropped = 0
        self.send_errors = 0

    def _posix_fd(self) -> int | None:
        """The port's file descriptor, set non-blocking (None where there is none)."""
        if sys.platform == "win32":
            return None
        fileno = getattr(self.port, "fileno", None)
        if fileno is None:
            return None
        try:
            fd = int(fileno())
            os.set_blocking(fd, False)
        except (OSError, ValueError, AttributeError):
            return None
        return fd

    def _write(self, data: bytes) -> bytes:
        """Write what the port takes now; return the rest."""
        import serial

        if self._fd is not None:
            try:
                n = os.write(self._fd, data)
            except (BlockingIOError, InterruptedError):
                n = 0
            except OSError as exc:
                self.send_errors += 1
                log.warning("serial write to %s failed: %s", self.port_name, exc)
                return b""
            return data[n:]
        try:
            n = self.port.write(data)
        except serial.SerialTimeoutException:
            n = 0
        except serial.SerialException as exc:
            self.send_errors += 1
            log.warning("serial write to %s failed: %s", self.port_name, exc)
            return b""
        n = len(data) if n is None else int(n)
        return data[n:]

    def send(self, data: bytes) -> None:
        """Write one message (never blocks; dropped and counted if the port cannot take it)."""
        if self._pending:
            self._pending = self._write(self._pending)
            if self._pending:
                self.dropped += 1
                return
        if not data:
            return
        rest = self._write(bytes(data))
        if rest and len(rest) == len(data):
            self.dropped += 1  # nothing went out: nothing is left half-sent either
            return
        self._pending = rest
        self.sent += 1

    def receive(self, max_messages: int = 64) -> list[bytes]:
        """The bytes waiting now as one chunk (empty list if none)."""
        import serial

        try:
            n = self.port.in_waiting
            data = self.port.read(n) if n else b""
        except serial.SerialException as exc:
            log.warning("serial read from %s failed: %s", self.port_name, exc)
            return []
        if not data:
            return []
        self.received += 1
        return [bytes(data)]

    def close(self) -> None:
        """Close the port."""
        self.port.close()

    def __enter__(self) -> SerialTransport:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _host_port(text: str, url: str, what: str) -> tuple[str, int]:
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) <= 65535:
        raise ConfigError(f"bad {what} in {url!r}: expected HOST:PORT with PORT in 0..65535")
    return host.strip("[]"), int(port)


def parse_url(url: str) -> dict[str, Any]:
    """Split a transport URL into ``{"kind": "udp", "remote", "bind", "reply_port"}`` or
    ``{"kind": "serial", "port", "baudrate"}``.

    Raises
    ------
    ConfigError
        Naming what is wrong: the scheme, the host or port, the device, or a query key.
    """
    if url.startswith("loop://"):
        return {"kind": "serial", "port": url, "baudrate": 115200}
    parts = urlsplit(url)
    query = parse_qs(parts.query, keep_blank_values=True)
    if parts.scheme == "udp":
        bad = sorted(set(query) - {"bind", "reply_port"})
        if bad:
            raise ConfigError(
                f"unknown option(s) {', '.join(bad)} in {url!r}; valid: bind, reply_port"
            )
        remote = _host_port(parts.netloc, url, "address")
        bind = _host_port(query["bind"][0], url, "bind address") if "bind" in query else None
        reply_port: int | str | None = None
        if "reply_port" in query:
            text = query["reply_port"][0]
            if text == "any":
                reply_port = "any"
            elif text.isdigit() and 1 <= int(text) <= 65535:
                reply_port = int(text)
            else:
                raise ConfigError(f"bad reply_port {text!r} in {url!r}: expected 1..65535 or any")
        return {"kind": "udp", "remote": remote, "bind": bind, "reply_port": reply_port}
    if parts.scheme == "serial":
        bad = sorted(set(query) - {"baud"})
        if bad:
            raise ConfigError(f"unknown option(s) {', '.join(bad)} in {url!r}; valid: baud")
        device = parts.netloc + parts.path
        if not device:
            raise ConfigError(f"no serial device in {url!r}: expected serial:///dev/ttyUSB0")
        baud = query.get("baud", ["115200"])[0]
        if not baud.isdigit() or not 50 <= int(baud) <= 4_000_000:
            raise ConfigError(f"bad baud rate {baud!r} in {url!r}: expected 50..4000000")
        return {"kind": "serial", "port": device, "baudrate": int(baud)}
    raise ConfigError(
        f"unsupported transport URL {url!r}: expected udp://HOST:PORT, serial://DEVICE?baud=N "
        "or loop://"
    )


def open_transport(url: str) -> UdpTransport | SerialTransport:
    """Open the transport a URL names (see :func:`parse_url`)."""
    spec = parse_url(url)
    if spec["kind"] == "udp":
        bind = spec["bind"] or (
            "127.0.0.1" if spec["remote"][0] in ("127.0.0.1", "localhost") else "0.0.0.0",
            0,
        )
        return UdpTransport(spec["remote"], bind, reply_port=spec["reply_port"])
    return SerialTransport(spec["port"], spec["baudrate"])
