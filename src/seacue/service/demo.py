"""``seacue demo``: the whole chain in real time against a mock rig on loopback.

The built-in ``seaway`` scenario (a 160 m bulk carrier in a 3 m sea with wind and current,
:func:`seacue.ship.simulation.scenario_preset`) goes through seacue's default washout (the ship
set), the default rig's limits and inverse kinematics, and the native protocol over UDP to
``seacue mock-rig``, started as a subprocess on a free loopback port. The rig engages, the cue
is blended in, the run lasts ``duration_s``, and then the cue fades out and the rig is parked
and the mock rig stopped. This is ``seacue run`` on its embedded defaults.
"""

from __future__ import annotations

import logging
from dataclasses import replace
from pathlib import Path
from typing import Any

from seacue.errors import SeacueError
from seacue.rigsim.process import MockRigProcess
from seacue.service.config import ServiceConfig, TelemetrySettings
from seacue.service.runner import ServiceRunner
from seacue.service.telemetry import plot_telemetry, read_telemetry

__all__ = ["demo_config", "run_demo"]

log = logging.getLogger(__name__)


def demo_config(
    duration_s: float, rate_hz: float, port: int, telemetry: str | None = None
) -> ServiceConfig:
    """The demo's configuration: the defaults, with the mock rig's port."""
    base = ServiceConfig()
    return replace(
        base,
        rate_hz=float(rate_hz),
        duration_s=float(duration_s),
        status_interval_s=0.0,
        link=replace(base.link, url=f"udp://127.0.0.1:{port}"),
        telemetry=TelemetrySettings(file=telemetry),
        origin="seacue demo (embedded defaults)",
    )


def run_demo(
    duration_s: float = 20.0,
    rate_hz: float = 100.0,
    out_dir: str | Path | None = None,
) -> dict[str, Any]:
    """Run the demo; returns the summary printed by ``seacue demo``.

    Keys: those of :meth:`ServiceRunner.summary` (``duration_s``, ``rate_hz``, ``ticks``,
    ``deadline_misses``, ``packets_sent``, ``feedback_received``, ``rig_final_state``,
    ``min_length_m``, ``max_length_m``, ``stroke_m``, ...) plus ``mock_rig_exit_code``,
    ``mock_rig`` (its own summary) and, with ``out_dir``, ``files``.
    """
    if not (0.0 < duration_s <= 3600.0):
        raise SeacueError(f"duration must be in (0, 3600] s, got {duration_s}")
    if not (1.0 <= rate_hz <= 1000.0):
        raise SeacueError(f"rate must be in [1, 1000] Hz, got {rate_hz}")
    out = None if out_dir is None else Path(out_dir)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    telemetry = None if out is None else str(out / "telemetry.csv")
    with MockRigProcess(["--json"], capture_stdout=True) as rig:
        cfg = demo_config(duration_s, rate_hz, rig.port, telemetry)
        with ServiceRunner(cfg) as runner:
            summary = runner.run()
        exit_code = rig.stop()
    summary["duration_s"] = float(duration_s)
    summary["mock_rig_exit_code"] = exit_code
    try:
        import json

        summary["mock_rig"] = json.loads(rig.stdout) if rig.stdout.strip() else None
    except ValueError:
        summary["mock_rig"] = None
    if out is not None:
        runner.write_telemetry()  # (closed by the run already; idempotent)
        png = out / "telemetry.png"
        title = f"seacue demo ({duration_s:g} s at {rate_hz:g} Hz, mock rig)"
        csv = out / "telemetry.csv"  # (the telemetry file of the config)
        plot_telemetry(read_telemetry(csv), cfg.geometry.stroke, png, title)
        summary["files"] = [str(csv), str(png)]
    return summary
