"""Shared pieces of the service integration tests: a motion sender, a way to start
``seacue run`` as a real process, and the lossy UDP proxy of ``tests/conftest.py``."""

import json
import math
import socket
import subprocess
import sys
import threading
import time

import pytest

from seacue.frames import G
from seacue.service.motioninput import encode_motion


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class InProcessRig:
    """A transport whose other end is the native MockRig, advanced to ``now`` (set it before
    each tick) or, with ``clock``, to that clock's time."""

    def __init__(self, clock=None, ramp_speed=1.0):
        from seacue.platform import StewartGeometry
        from seacue.rigsim.actuators import MockRigParams
        from seacue.rigsim.native import MockRig

        self.clock = clock
        self.now = 0.0 if clock is None else clock()
        self.rig = MockRig(
            StewartGeometry.default(), MockRigParams(ramp_speed=ramp_speed), self.now
        )
        self.inbox = []
        self.commands = []

    def send(self, data):
        from seacue.link.native import decode_command, encode_feedback

        now = self.now if self.clock is None else self.clock()
        self.commands.append(decode_command(data))
        self.rig.handle(data, now)
        self.inbox.append(encode_feedback(self.rig.feedback(now)))

    def receive(self, max_messages=64):
        out, self.inbox = self.inbox, []
        return out

    def close(self):
        pass


def wait_until_bound(port, timeout=20.0):
    """Wait until something listens on UDP ``port`` (binding it ourselves then fails)."""
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return True
        finally:
            s.close()
        time.sleep(0.05)
    return False


class MotionSender(threading.Thread):
    """Sends vehicle-motion input v1 at ``rate_hz`` to ``port`` until stopped; ``paused``
    suspends it; ``extra`` datagrams (bytes) are sent once each, interleaved."""

    def __init__(self, port, rate_hz=100.0, max_s=60.0):
        super().__init__(daemon=True)
        self.addr = ("127.0.0.1", port)
        self.period = 1.0 / rate_hz
        self.max_s = max_s
        self.paused = threading.Event()
        self.extra = []
        self.sent = 0
        self.seq = 0
        self._halt = threading.Event()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def frame(self, t):
        roll = 0.05 * math.sin(0.6 * t)
        f = (0.2 * math.sin(0.9 * t), -G * math.sin(roll), -G * math.cos(roll))
        w = (0.03 * math.cos(0.6 * t), 0.0, 0.0)
        self.seq += 1
        return encode_motion(self.seq, int(t * 1e6), f, w, (roll, 0.0, 0.0))

    def run(self):
        t0 = time.monotonic()
        k = 0
        while not self._halt.is_set() and time.monotonic() - t0 < self.max_s:
            t = time.monotonic() - t0
            if not self.paused.is_set():
                self.sock.sendto(self.frame(t), self.addr)
                self.sent += 1
                while self.extra:
                    self.sock.sendto(self.extra.pop(0), self.addr)
            k += 1
            time.sleep(max(0.0, t0 + k * self.period - time.monotonic()))

    def stop(self):
        self._halt.set()
        self.join(5)
        self.sock.close()


def write_service_config(path, rig_port, source_port, telemetry, **over):
    """A test config: 100 Hz, UDP source, native rig, short soft start and fades."""
    engage = {
        "soft_start_s": 1.0,
        "park_fade_s": 0.5,
        "park_timeout_s": 8.0,
        **over.pop("engage", {}),
    }
    link = {"url": f"udp://127.0.0.1:{rig_port}", "feedback_timeout_s": 0.5, **over.pop("link", {})}
    lines = [
        "[service]",
        "rate_hz = 100.0",
        "status_interval_s = 0.0",
        f"duration_s = {over.pop('duration_s', 0.0)}",
        "[source]",
        'kind = "udp"',
        "stale_s = 0.25",
        "fade_s = 0.5",
        "[source.udp]",
        f'listen = "127.0.0.1:{source_port}"',
        "[link]",
    ]
    lines += [f"{k} = {json.dumps(v)}" for k, v in link.items()]
    lines += ["[engage]"] + [f"{k} = {json.dumps(v)}" for k, v in engage.items()]
    lines += ["[telemetry]", f'file = "{telemetry}"']
    assert not over, over
    path.write_text("\n".join(lines) + "\n")
    return path


def start_service(config, *args):
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "seacue",
            "run",
            "--config",
            str(config),
            "--json",
            "--no-keys",
            *args,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )


@pytest.fixture
def service_tools(lossy_proxy):
    class Tools:
        pass

    t = Tools()
    t.free_udp_port = free_udp_port
    t.InProcessRig = InProcessRig
    t.wait_until_bound = wait_until_bound
    t.LossyProxy = lossy_proxy
    t.MotionSender = MotionSender
    t.write_config = write_service_config
    t.start_service = start_service
    return t
