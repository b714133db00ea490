"""Serving a mock rig: UDP or serial I/O, feedback timing, telemetry, clean stop on signals.

:func:`serve` runs one of the mock rigs (native :class:`~seacue.rigsim.native.MockRig`,
Moog :class:`~seacue.rigsim.moog.MoogMockRig`, template
:class:`~seacue.rigsim.template.TemplateMockRig`) on a UDP socket or a serial port:
every datagram (or serial chunk) is handed to the rig with its sender's ``(address, port)``,
its reply (if the protocol has one) goes back to the sender at once, and at least every
``feedback_period_s`` to the last sender of an applied command (the host the rig is bound to,
if it is: each mock rig obeys only the host that engaged it until it has been at rest for a
second; see :mod:`seacue.rigsim.native`). SIGINT or SIGTERM parks the rig (ramping at
``ramp_speed``) and returns; while it parks, datagrams are still answered (the rig's state,
PARKING) but not applied.

:data:`MOCK_RIGS` holds the mock rig of each protocol, keyed by the names of
:data:`seacue.link.registry.PROTOCOLS`; :func:`make_mock_rig` builds one by name.
"""

from __future__ import annotations

import csv
import errno
import logging
import math
import select
import signal
import socket
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from seacue.errors import ConfigError
from seacue.link.codec import PoseTracker
from seacue.link.moog import MoogConfig
from seacue.link.registry import PROTOCOLS, rig_protocol
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.link.transport import SerialTransport, parse_url
from seacue.platform.geometry import StewartGeometry
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.moog import MoogMockRig
from seacue.rigsim.native import MockRig
from seacue.rigsim.template import TemplateMockRig

__all__ = ["MOCK_RIGS", "PROTOCOLS", "MockFrontEnd", "TelemetryWriter", "make_mock_rig", "serve"]

log = logging.getLogger(__name__)


class MockFrontEnd(Protocol):
    """What :func:`serve` needs from a mock rig."""

    protocol: str
    lengths: np.ndarray
    target: np.ndarray

    def handle_input(
        self, data: bytes, now: float, stream: bool = False, peer: object = None
    ) -> bool:
        """Process input from ``peer`` (the sender: ``(address, port)`` on UDP); True if a
        command was applied."""

    def reply(self, now: float, peer: object = None) -> bytes:
        """The reply to send now to ``peer`` (empty if none)."""

    def advance(self, now: float) -> None:
        """Integrate up to ``now``."""

    def park(self, now: float) -> None:
        """Start parking."""

    @property
    def parked(self) -> bool:
        """At rest."""

    @property
    def state_code(self) -> int:
        """Numeric state for telemetry."""

    def summary(self) -> dict[str, object]:
        """Counters for a report."""


def _check_key(protocol: str, key: bytes | None) -> None:
    if key is not None and not rig_protocol(protocol).keyed:
        raise ConfigError(
            f"a key (--key-file) is for the native protocol v2 only; the {protocol} protocol "
            "has no integrity check (run it on a dedicated network or cable)"
        )


def _native_rig(
    geometry: StewartGeometry,
    params: MockRigParams,
    now: float,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
) -> MockFrontEnd:
    return MockRig(geometry, params, now, key=key)


def _moog_rig(
    geometry: StewartGeometry,
    params: MockRigParams,
    now: float,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
) -> MockFrontEnd:
    return MoogMockRig(geometry, params, moog, now)


def _template_rig(
    geometry: StewartGeometry,
    params: MockRigParams,
    now: float,
    moog: MoogConfig,
    template: TemplateConfig,
    key: bytes | None,
) -> MockFrontEnd:
    return TemplateMockRig(geometry, params, TemplateCodec(template, geometry.stroke), now)


#: The mock rig of each protocol of :data:`seacue.link.registry.PROTOCOLS`:
#: ``make(geometry, params, now, moog, template, key)``.
MOCK_RIGS: dict[
    str,
    Callable[
        [StewartGeometry, MockRigParams, float, MoogConfig, TemplateConfig, bytes | None],
        MockFrontEnd,
    ],
] = {"native": _native_rig, "moog": _moog_rig, "template": _template_rig}
assert tuple(MOCK_RIGS) == PROTOCOLS  # a mock rig for every protocol, in the same order


def make_mock_rig(
    protocol: str,
    geometry: StewartGeometry,
    params: MockRigParams,
    now: float,
    moog: MoogConfig | None = None,
    template: TemplateConfig | None = None,
    key: bytes | None = None,
) -> MockFrontEnd:
    """The mock rig for ``protocol`` (``native``, ``moog`` or ``template``); ``key`` (native
    only) makes the native rig speak v2."""
    rig_protocol(protocol)  # ConfigError for an unknown name
    _check_key(protocol, key)
    make = MOCK_RIGS[protocol]
    return make(geometry, params, now, moog or MoogConfig(), template or TemplateConfig(), key)


class TelemetryWriter:
    """CSV telemetry of a mock rig: time, state, commanded and measured lengths, and the
    achieved pose by forward kinematics (NaN where it fails).

    Columns: ``t`` [s], ``state`` (the protocol's numeric state), ``cmd_l1..cmd_l6`` [m],
    ``l1..l6`` [m], ``x, y, z`` [m], ``roll, pitch, yaw`` [rad]; ``#`` header lines name the
    protocol and state codes. Readable with :func:`seacue.motion.read_columns_csv`.
    """

    COLUMNS = (
        "t",
        "state",
        *(f"cmd_l{i}" for i in range(1, 7)),
        *(f"l{i}" for i in range(1, 7)),
        "x",
        "y",
        "z",
        "roll",
        "pitch",
        "yaw",
    )

    def __init__(self, path: str | Path, geometry: StewartGeometry, header: list[str]) -> None:
        self.geometry = geometry
        self._fh = Path(path).open("w", encoding="utf-8", newline="")
        for line in header:
            self._fh.write(f"# {line}\n")
        self._csv = csv.writer(self._fh)
        self._csv.writerow(self.COLUMNS)
        self._pose = PoseTracker(geometry)
        self.rows = 0

    def write(self, t: float, rig: MockFrontEnd) -> None:
        """One row for ``rig`` at time ``t`` [s] since start."""
        pose = self._pose(rig.lengths)
        if pose is None:
            pose = np.full(6, math.nan)
        row = [t, rig.state_code, *rig.target.tolist(), *rig.lengths.tolist(), *pose.tolist()]
        self._csv.writerow([f"{v:.9g}" for v in row])
        self.rows += 1

    def close(self) -> None:
        """Flush and close."""
        self._fh.close()


class _UdpLink:
    def __init__(self, host: str, port: int) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, port))
        except OSError as exc:
            self.sock.close()
            why = "the port is in use" if exc.errno == errno.EADDRINUSE else exc.strerror
            raise ConfigError(
                f"cannot listen on udp://{host}:{port}: {why} (--host, --port; --port 0 takes "
                "any free port)"
            ) from None
        self.sock.setblocking(False)
        self.address = self.sock.getsockname()[0:2]

    def wait(self, timeout: float) -> None:
        select.select([self.sock], [], [], timeout)

    def recv(self) -> list[tuple[bytes, Any]]:
        out = []
        for _ in range(256):
            try:
                data, addr = self.sock.recvfrom(2048)
            except (BlockingIOError, InterruptedError):
                break
            except ConnectionResetError:  # pragma: no cover - Windows ICMP
                continue
            out.append((data, addr))
        return out

    def send(self, data: bytes, addr: Any) -> None:
        try:
            self.sock.sendto(data, addr)
        except OSError as exc:
            log.debug("reply to %s failed: %s", addr, exc)

    def close(self) -> None:
        self.sock.close()


class _SerialLink:
    stream = True

    def __init__(self, url: str) -> None:
        spec = parse_url(url)
        if spec["kind"] != "serial":
            raise ConfigError(f"--serial needs a serial URL, got {url!r}")
        self.transport = SerialTransport(spec["port"], spec["baudrate"])
        self.address = (spec["port"], spec["baudrate"])
        fileno = getattr(self.transport.port, "fileno", None)
        try:
            self._fd = fileno() if fileno is not None else None
        except Exception:  # loop:// has no file descriptor
            self._fd = None

    def wait(self, timeout: float) -> None:
        if self._fd is not None:
            select.select([self._fd], [], [], timeout)
        else:
            time.sleep(min(timeout, 0.001))

    def recv(self) -> list[tuple[bytes, Any]]:
        return [(chunk, "serial") for chunk in self.transport.receive()]

    def send(self, data: bytes, addr: Any) -> None:
        self.transport.send(data)

    def close(self) -> None:
        self.transport.close()


def serve(
    geometry: StewartGeometry,
    params: MockRigParams,
    host: str = "127.0.0.1",
    port: int = 0,
    port_file: str | Path | None = None,
    max_duration_s: float | None = None,
    protocol: str = "native",
    moog: MoogConfig | None = None,
    template: TemplateConfig | None = None,
    serial_url: str | None = None,
    telemetry: str | Path | None = None,
    telemetry_period_s: float = 0.01,
    restore_signals: bool = True,
    key: bytes | None = None,
) -> dict[str, object]:
    """Run a mock rig until SIGINT or SIGTERM (or ``max_duration_s``); then park and return.

    Parameters
    ----------
    geometry, params
        The simulated rig and its behaviour.
    host, port
        UDP address to listen on (port 0: any free port); unused with ``serial_url``.
    port_file : path, optional
        Written with the bound UDP port (or ``0`` for serial) once listening.
    max_duration_s : float, optional
        Park and return after this long [s].
    protocol : {"native", "moog", "template"}
        What the rig speaks.
    moog, template
        Protocol options (defaults: :class:`MoogConfig`, :class:`TemplateConfig`).
    serial_url : str, optional
        Listen on this serial port instead of UDP (``serial:///dev/ttyUSB0?baud=115200``,
        ``loop://``). The Moog protocol is UDP only.
    telemetry : path, optional
        Write :class:`TelemetryWriter` CSV here, one row per ``telemetry_period_s`` [s].
    restore_signals : bool
        On return, put back the SIGINT / SIGTERM handlers found on entry (for a caller that
        goes on running). False ignores both signals from then on (``SIG_IGN``, which, unlike
        a Python handler, the interpreter keeps while it shuts down): for a process that
        exits next (``seacue mock-rig``), so that a second signal (a second Ctrl-C, a
        supervisor's SIGTERM after SIGINT) cannot kill it between parking and exit status 0.
    key : bytes, optional
        The shared key (native protocol only): the rig then speaks v2 only.

    Returns
    -------
    dict
        The rig's summary plus ``host``, ``port`` (or ``serial``), ``datagrams`` (inputs
        received) and, with telemetry, ``telemetry_rows``.
    """
    spec = rig_protocol(protocol)
    if not spec.serial and serial_url is not None:
        raise ConfigError(f"the {spec.summary} is Ethernet (UDP) only; drop --serial")
    _check_key(protocol, key)
    link: _UdpLink | _SerialLink = _SerialLink(serial_url) if serial_url else _UdpLink(host, port)
    stream = serial_url is not None
    stop = {"flag": False}

    def _on_signal(signum: int, _frame: object) -> None:
        log.info("signal %d: parking and exiting", signum)
        stop["flag"] = True

    old = {s: signal.signal(s, _on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    start = time.monotonic()
    rig = make_mock_rig(protocol, geometry, params, start, moog, template, key)
    writer = None
    if telemetry is not None:
        writer = TelemetryWriter(
            telemetry,
            geometry,
            [
                f"seacue mock-rig telemetry, protocol {protocol}",
                "t [s] since start, state (protocol's numeric state), cmd_l* commanded and l* "
                "measured lengths [m], x y z [m] roll pitch yaw [rad] by forward kinematics",
            ],
        )
    if port_file is not None:
        tmp = Path(f"{port_file}.tmp")
        tmp.write_text(f"{link.address[1] if not stream else 0}\n", encoding="ascii")
        tmp.replace(port_file)
    where = (
        f"{link.address[0]} at {link.address[1]} baud"
        if stream
        else f"udp://{link.address[0]}:{link.address[1]}"
    )
    sys.stderr.write(f"mock {protocol} rig listening on {where}\n")
    sys.stderr.flush()
    last_sender: Any = "serial" if stream else None
    next_feedback = start + params.feedback_period_s
    next_row = start
    datagrams = 0
    park_deadline: float | None = None
    try:
        while True:
            now = time.monotonic()
            if max_duration_s is not None and now - start > max_duration_s:
                stop["flag"] = True
            if stop["flag"] and park_deadline is None:
                rig.park(now)
                span = geometry.stroke[1] - geometry.stroke[0]
                park_deadline = now + span / params.ramp_speed + 1.0
            if park_deadline is not None and (rig.parked or now > park_deadline):
                break
            link.wait(max(0.0, min(next_feedback - now, 0.01)))
            now = time.monotonic()
            for data, addr in link.recv():
                datagrams += 1
                # While parking the rig applies nothing, but still answers every datagram.
                # A rig bound to a host applies only that host's commands, so the last
                # sender of an applied command (who gets the periodic feedback) is that host.
                if (
                    park_deadline is None
                    and rig.handle_input(data, now, stream, addr)
                    and not stream
                ):
                    last_sender = addr
                reply = rig.reply(now, addr)
                if reply:
                    link.send(reply, addr)
            if now >= next_feedback:
                rig.advance(now)
                reply = rig.reply(now, last_sender) if last_sender is not None else b""
                if reply:
                    link.send(reply, last_sender)
                next_feedback = now + params.feedback_period_s
            if writer is not None and now >= next_row:
                rig.advance(now)
                writer.write(now - start, rig)
                next_row = max(next_row + telemetry_period_s, now)
    finally:
        for s, h in old.items():
            signal.signal(s, h if restore_signals else signal.SIG_IGN)
        if last_sender is not None:
            reply = rig.reply(time.monotonic(), last_sender)
            if reply:
                link.send(reply, last_sender)
        link.close()
        if writer is not None:
            writer.write(time.monotonic() - start, rig)
            writer.close()
    out = rig.summary()
    if stream:
        out.update({"serial": link.address[0]})
    else:
        out.update({"host": link.address[0], "port": link.address[1]})
    out["datagrams"] = datagrams
    if writer is not None:
        out["telemetry_rows"] = writer.rows
    return out
