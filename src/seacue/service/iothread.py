"""Sending on an I/O thread, so that the tick does not wait in the kernel.

On loopback and on virtual machines a UDP ``sendto`` can take hundreds of microseconds: the
kernel wakes the receiving process before it returns. :class:`ThreadedSender` takes each
message from the loop (a lock-free append) and sends it from its own thread; the loop's tick
time then no longer includes the system call. The queue holds at most ``depth`` messages: if
the link is slower than the loop, the oldest unsent message is dropped and counted (never a
backlog of stale commands).
"""

from __future__ import annotations

import collections
import logging
import threading

from seacue.link.transport import RigTransport

__all__ = ["ThreadedSender"]

log = logging.getLogger(__name__)


class ThreadedSender:
    """Wraps a transport: :meth:`send` queues, a thread sends; :meth:`receive` is passed on.

    Parameters
    ----------
    transport : RigTransport
        The link.
    depth : int
        Largest number of queued messages.
    """

    def __init__(self, transport: RigTransport, depth: int = 4) -> None:
        self.transport = transport
        self._q: collections.deque[bytes] = collections.deque()
        self._depth = int(depth)
        self._wake = threading.Event()
        self._halt = False
        self.dropped = 0
        self.sent = 0
        self._thread = threading.Thread(target=self._run, name="seacue-sender", daemon=True)
        self._thread.start()

    def send(self, data: bytes) -> None:
        """Queue one message (never blocks)."""
        if len(self._q) >= self._depth:
            self._q.popleft()
            self.dropped += 1
        self._q.append(data)
        self._wake.set()

    def receive(self, max_messages: int = 64) -> list[bytes]:
        """The transport's waiting messages."""
        return self.transport.receive(max_messages)

    def _run(self) -> None:
        while True:
            self._wake.wait(0.5)
            self._wake.clear()
            while self._q:
                try:
                    data = self._q.popleft()
                except IndexError:
                    break
                self.transport.send(data)
                self.sent += 1
            if self._halt:
                return

    def flush(self, timeout: float = 1.0) -> None:
        """Wait (bounded) until the queue is empty."""
        for _ in range(int(timeout / 0.001)):
            if not self._q:
                return
            self._wake.set()
            threading.Event().wait(0.001)

    def close(self) -> None:
        """Send what is queued, stop the thread and close the transport."""
        self.flush()
        self._halt = True
        self._wake.set()
        self._thread.join(2.0)
        self.transport.close()
