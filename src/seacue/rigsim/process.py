"""``seacue mock-rig`` as a child process, for the demo, tests and benchmarks."""

from __future__ import annotations

import logging
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from seacue.errors import SeacueError

__all__ = ["MockRigProcess"]

log = logging.getLogger(__name__)


class MockRigProcess:
    """``seacue mock-rig`` as a child process on a free loopback port.

    Use as a context manager; on exit the child gets SIGTERM (it parks and exits 0).
    """

    def __init__(
        self,
        extra_args: list[str] | None = None,
        start_timeout_s: float = 20.0,
        capture_stdout: bool = False,
    ) -> None:
        self._dir = tempfile.TemporaryDirectory(prefix="seacue-mockrig-")
        self.port_file = Path(self._dir.name) / "port"
        self._stderr_path = Path(self._dir.name) / "stderr"
        self._stderr = self._stderr_path.open("wb")
        cmd = [
            sys.executable,
            "-m",
            "seacue",
            "mock-rig",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--port-file",
            str(self.port_file),
            *(extra_args or []),
        ]
        self.proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE if capture_stdout else subprocess.DEVNULL,
            stderr=self._stderr,
        )
        self.stdout = ""
        self.stderr = ""
        deadline = time.monotonic() + start_timeout_s
        while not self.port_file.exists():
            if self.proc.poll() is not None:
                err = self._stderr_path.read_text(errors="replace")
                raise SeacueError(f"mock rig exited with {self.proc.returncode}: {err.strip()}")
            if time.monotonic() > deadline:
                self.proc.kill()
                raise SeacueError(f"mock rig did not start within {start_timeout_s} s")
            time.sleep(0.02)
        self.port = int(self.port_file.read_text().strip())
        self.returncode: int | None = None

    def stop(self, timeout_s: float = 10.0) -> int:
        """SIGTERM the rig and wait for it; returns its exit status (idempotent)."""
        if self.returncode is not None:
            return self.returncode
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            out, _ = self.proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            log.error("mock rig did not exit within %.1f s; killing it", timeout_s)
            self.proc.kill()
            out, _ = self.proc.communicate()
        self.stdout = out.decode(errors="replace") if out else ""
        self._stderr.close()
        self.stderr = self._stderr_path.read_text(errors="replace")
        self.returncode = self.proc.returncode
        self._dir.cleanup()
        return self.returncode

    def __enter__(self) -> MockRigProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
