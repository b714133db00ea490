"""seacue: motion-platform washout and cueing for ship simulators.

The packages form layers, each importing only from those before it (docs/architecture.md):

- core: :mod:`seacue.frames`, :mod:`seacue.motion`, :mod:`seacue.filters`, :mod:`seacue.wire`,
  :mod:`seacue.compiled` (formulas written once, compiled to C), errors and config helpers;
- models: :mod:`seacue.ship` (ocean waves and ship motion, the source of the cue),
  :mod:`seacue.vestibular` (otolith and semicircular-canal models), :mod:`seacue.cueing`
  (washouts: vehicle motion in, platform pose out), :mod:`seacue.platform` (the mechanism:
  Stewart geometry, kinematics, workspace, the limit chain);
- :mod:`seacue.link`: rig protocols, the rig session and transports;
- :mod:`seacue.rigsim` (mock rigs) and :mod:`seacue.imu` (IMU log readers);
- :mod:`seacue.service`: the real-time loop;
- :mod:`seacue.tools`: offline jobs (evaluation, plots, reports);
- :mod:`seacue.cli`: the ``seacue`` command.

Shared conventions (SI units, NED world frame, FRD body frames, Euler ZYX) are set out in
:mod:`seacue.frames` and :mod:`seacue.motion`.
"""

from seacue._moved import install as _install_moved
from seacue.errors import ConfigError, MotionDataError, ProtocolError, SeacueError

__version__ = "0.1.0"

__all__ = ["ConfigError", "MotionDataError", "ProtocolError", "SeacueError", "__version__"]

# Old module paths (before the layers of docs/architecture.md) resolve, with a warning.
_install_moved()
