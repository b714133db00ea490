"""The cue before the limits: the washout's pose times the cue gain.

The **cue gain** ``g`` (0 = neutral, 1 = full cue) moves toward its target along a raised
cosine (:class:`Fade`): up over ``engage.soft_start_s`` after the rig engaged (the soft start)
and over ``source.fade_s`` after a pause or a stale source, down over ``source.fade_s`` when
the source goes stale or the operator pauses, and over ``engage.park_fade_s`` when stopping.
The washout runs on the newest sample (held while fading); when a fade reaches neutral the
washout is reset, so a resumed cue starts from rest. A washout pose beyond
:data:`WASHOUT_POSE_MAX` is a broken filter state, not a cue: it is discarded, the washout
reset and the cue faded out through the stale-source path (:class:`CueShaper`).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from seacue.arrays import FloatArray
from seacue.motion import VehicleMotion
from seacue.service.config import ServiceConfig
from seacue.service.runstats import RunStats
from seacue.service.sources import Sample

__all__ = ["WASHOUT_POSE_MAX", "CueShaper", "Fade", "Washout", "plausible_pose"]

log = logging.getLogger(__name__)

#: A washout pose beyond these is not a cue but a broken filter state [m, rad]: it is
#: discarded and the washout reset through the stale-source fade.
WASHOUT_POSE_MAX = (2.0, 2.0, 2.0, 1.0, 1.0, 1.0)


class Washout(Protocol):
    """What the service needs of a washout (any of the common contract: the classical one,
    Python or compiled, the optimal and the model-predictive; the last also takes
    ``preview=`` in ``step``)."""

    def step(self, f_body: FloatArray, omega_body: FloatArray, euler: FloatArray) -> FloatArray:
        """One sample -> pose (6,) [m, rad]."""
        ...

    def reset(self) -> None:
        """Back to the initial state."""
        ...


def plausible_pose(pose: FloatArray) -> bool:
    """True if ``pose`` is finite and within :data:`WASHOUT_POSE_MAX`."""
    if pose.shape != (6,):
        return False
    for v, m in zip(pose.tolist(), WASHOUT_POSE_MAX, strict=True):
        if not -m <= v <= m:  # NaN fails too
            return False
    return True


@dataclass
class Fade:
    """A raised-cosine gain between 0 and 1 driven by a linear ramp variable."""

    ramp: float = 0.0

    @property
    def gain(self) -> float:
        """``0.5 - 0.5 cos(pi ramp)`` [0-1]."""
        return 0.5 - 0.5 * math.cos(math.pi * self.ramp)

    def toward(self, target: float, dt: float, duration: float) -> None:
        """Move the ramp toward ``target`` by ``dt / duration`` (all at once if ``duration``
        is not positive) [s]."""
        step = 1.0 if duration <= 0.0 else dt / duration
        if target > self.ramp:
            self.ramp = min(target, self.ramp + step)
        elif target < self.ramp:
            self.ramp = max(target, self.ramp - step)


class CueShaper:
    """The cue gain of the service and when the washout steps or resets (module notes).

    Parameters
    ----------
    cfg : ServiceConfig
        Its ``dt``, ``source.stale_s``, ``source.fade_s``, ``engage.soft_start_s`` and
        ``engage.park_fade_s`` are used.
    stats : RunStats
        Counts ``stale_events`` and ``washout_resets``.
    cue : callable, optional
        ``cue(t) -> pose (6,)`` [m, rad] in place of the washout, ``t`` [s] since the cue
        began to blend in (``seacue rig jog``).
    """

    def __init__(
        self,
        cfg: ServiceConfig,
        stats: RunStats,
        cue: Callable[[float], FloatArray] | None = None,
    ) -> None:
        self.dt = cfg.dt
        self._source = cfg.source
        self._engage = cfg.engage
        self.stats = stats
        self.fade = Fade()
        self._cue_fn = cue
        #: the source is stale (or finished, or the washout state was broken)
        self.stale = True
        #: the operator paused the cue
        self.paused = False
        #: the rig has just engaged: the cue blends in over the soft start
        self.fresh_engage = True
        self._washout_clean = True
        self._washout_bad_until = -math.inf
        self._last_cue = np.zeros(6)
        self._cue_t0: float | None = None

    @property
    def gain(self) -> float:
        """The cue gain [0-1]."""
        return self.fade.gain

    def step(
        self,
        washout: Washout,
        now: float,
        sample: Sample | None,
        age: float,
        finished: bool,
        running: bool,
        stopping: bool,
        failed: bool,
        preview: Callable[[], VehicleMotion | None] | None = None,
    ) -> FloatArray:
        """The cue pose (washout times the cue gain) before limits [m, rad].

        Parameters
        ----------
        washout : Washout
            The washout to step (reset when the cue reaches neutral or its state breaks).
        now : float
            Tick time [s].
        sample : tuple of arrays or None
            The newest accepted sample (None before the first).
        age : float
            Its age [s].
        finished : bool
            The source has ended (a replay).
        running : bool
            The rig session is running.
        stopping : bool
            A stop was requested (fade out over the park fade).
        failed : bool
            An internal error happened: no washout step, the last good cue fades out.
        preview : callable, optional
            For a washout that takes a preview: called on each tick the washout steps, its
            result (a VehicleMotion or None) passed as ``step(..., preview=)``.
        """
        src = self._source
        broken = now < self._washout_bad_until
        stale = sample is None or age > src.stale_s or finished or broken
        if stale and not self.stale:
            self.stats.stale_events += 1
            if not stopping and not finished and not broken:
                log.warning("source stale (no sample for %.3f s): fading to neutral", age)
        elif self.stale and not stale and self.stats.ticks > 0:
            log.info("source back: blending the cue in again")
        self.stale = stale
        want = running and not stale and not self.paused and not stopping
        if want:
            duration = self._engage.soft_start_s if self.fresh_engage else src.fade_s
        else:
            duration = self._engage.park_fade_s if stopping else src.fade_s
        self.fade.toward(1.0 if want else 0.0, self.dt, duration)
        if self.fade.ramp >= 1.0:
            self.fresh_engage = False
        gain = self.fade.gain
        if failed or broken:
            # After an internal error or a broken washout state: no washout step, the last
            # good cue faded to neutral.
            return gain * self._last_cue
        if gain <= 0.0 or sample is None:
            if not self._washout_clean:
                self._reset(washout)
                self._washout_clean = True
            self._cue_t0 = None
            return np.zeros(6)
        self._washout_clean = False
        if self._cue_fn is not None:
            if self._cue_t0 is None:
                self._cue_t0 = now
            pose = np.asarray(self._cue_fn(now - self._cue_t0), dtype=np.float64)
        else:
            f, w, e = sample
            if preview is None:
                pose = washout.step(f, w, e)
            else:
                stepper: Any = washout  # one that takes a preview (uses_preview)
                pose = np.asarray(stepper.step(f, w, e, preview=preview()), dtype=np.float64)
        if not plausible_pose(pose):
            # A filter state gone non-finite or absurd: discard it, reset the washout and fade
            # through the stale-source path (the cue comes back from rest).
            self.stats.washout_resets += 1
            log.warning(
                "washout output %s is not a cue: resetting the washout and fading to neutral "
                "(%d time(s))",
                np.round(pose, 4).tolist(),
                self.stats.washout_resets,
            )
            self._reset(washout)
            self._washout_clean = True
            self._washout_bad_until = now + src.fade_s + src.stale_s
            return gain * self._last_cue
        self._last_cue = pose
        return gain * pose

    def _reset(self, washout: Washout) -> None:
        """Reset the washout, its counters (if it keeps any) added to the run's first."""
        self.stats.washout.absorb(getattr(washout, "stats", None))
        washout.reset()
