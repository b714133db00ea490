"""Pieces shared by the test directories: a lossy UDP proxy between a client and a rig."""

import random
import select
import socket
import struct
import threading
import time

import pytest


class LossyProxy(threading.Thread):
    """Forwards service <-> rig datagrams. Service -> rig: dropped with ``drop``, duplicated
    with ``dup``, held back by 1-3 packets with ``hold``; rig -> service: dropped with
    ``drop_back``, or all of it once ``cut_feedback`` is set. Records the seq (bytes 4-8, as
    in the native protocol) of every datagram delivered to the rig in ``delivered``, and the
    events in ``counts``. Seeded; stops after ``max_s``."""

    def __init__(self, rig_addr, drop=0.0, dup=0.0, hold=0.0, drop_back=0.0, seed=3, max_s=60.0):
        super().__init__(daemon=True)
        self.rig_addr = rig_addr
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.address = self.sock.getsockname()
        self.port = self.address[1]
        self.rng = random.Random(seed)
        self.drop, self.dup, self.hold, self.drop_back = drop, dup, hold, drop_back
        self.cut_feedback = threading.Event()
        self.max_s = max_s
        self.client = None
        self.counts = {
            "forwarded": 0,
            "dropped": 0,
            "duplicated": 0,
            "held": 0,
            "back_forwarded": 0,
            "back_dropped": 0,
        }
        self.delivered = []
        self._held = []  # [datagram, packets still to pass before release]
        self._halt = threading.Event()

    def run(self):
        t_end = time.monotonic() + self.max_s
        while not self._halt.is_set() and time.monotonic() < t_end:
            ready, _, _ = select.select([self.sock], [], [], 0.005)
            if not ready:
                continue
            data, addr = self.sock.recvfrom(4096)
            if addr == self.rig_addr:
                if self.client is None:
                    continue
                if self.cut_feedback.is_set() or self.rng.random() < self.drop_back:
                    self.counts["back_dropped"] += 1
                else:
                    self.sock.sendto(data, self.client)
                    self.counts["back_forwarded"] += 1
                continue
            self.client = addr
            r = self.rng.random()
            if r < self.drop:
                self.counts["dropped"] += 1
            elif r < self.drop + self.hold:
                self._held.append([data, self.rng.randint(1, 3)])
                self.counts["held"] += 1
            else:
                self._forward(data)
                if self.rng.random() < self.dup:
                    self._forward(data)
                    self.counts["duplicated"] += 1
            keep = []
            for item in self._held:
                item[1] -= 1
                if item[1] <= 0:
                    self._forward(item[0])
                else:
                    keep.append(item)
            self._held = keep

    def _forward(self, data):
        self.sock.sendto(data, self.rig_addr)
        self.counts["forwarded"] += 1
        if len(data) >= 8:
            self.delivered.append(struct.unpack_from("<I", data, 4)[0])

    def stop(self):
        self._halt.set()
        self.join(5)
        self.sock.close()


@pytest.fixture
def lossy_proxy():
    """The :class:`LossyProxy` class."""
    return LossyProxy
