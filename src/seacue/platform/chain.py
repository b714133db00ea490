"""The limit chain: a cue pose to a setpoint the rig can follow, and the last gate.

Each step, in this order:

1. the **pose box** (a codec's pose envelope, Moog DOF mode, 1 % inside it): the pose clipped
   to it;
2. the **pose limiter** (:meth:`~seacue.platform.workspace.Workspace.limit`): a pose whose
   lengths leave the band is scaled back toward neutral until they fit;
3. **inverse kinematics** (:func:`~seacue.platform.kinematics.inverse_kinematics`);
4. the **actuator rate limiter** (:class:`~seacue.platform.workspace.ActuatorRateLimiter`,
   velocity, acceleration and the braking curve); where it changes the lengths and the
   setpoint's pose must match them (a link that sends poses), the pose comes back from them
   by forward kinematics;
5. a check that holds the last safe setpoint when anything is non-finite or outside the band.

The **last gate** (:class:`~seacue.platform.gate.MotionGate`) is owned here and handed to the
rig link, which checks each frame as the rig reads it (after the wire's rounding) against the
frames sent before; when the link sent something else, :meth:`LimitChain.resync` restarts the
chain from what was sent.

One code path: steps 3-4 run as one compiled call (:mod:`seacue.platform.compiled`, the same
formulas) for a finite pose whose lengths are inside the band while the rig runs; anything
else (the pose limiter, a rig not yet running, a non-finite pose, a compiler missing) takes the
plain Python blocks.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import KinematicsError
from seacue.platform.compiled import CompiledLimit, compiled_limit
from seacue.platform.gate import MotionGate
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import forward_kinematics, inverse_kinematics
from seacue.platform.setpoint import Setpoint
from seacue.platform.workspace import ActuatorRateLimiter, Workspace

__all__ = ["ChainRun", "ChainStep", "LimitChain"]

#: A change of a length by the rate limiter counts from this size on [m].
_CHANGED_M = 1e-9


class ChainStep(NamedTuple):
    """What one step of :class:`LimitChain` made, and what happened on the way."""

    setpoint: Setpoint  #: the setpoint to send (the last safe one when held)
    pose_limited: bool  #: the pose box or the pose limiter changed the pose
    rate_limited: bool  #: the rate limiter changed a length by more than 1e-9 m
    held: str  #: why the last safe setpoint was held ("nonfinite", "out_of_stroke"), or ""
    stroke_use: float  #: the setpoint's stroke use (:meth:`LimitChain.stroke_use`)


class ChainRun(NamedTuple):
    """:meth:`LimitChain.run` over n poses."""

    poses: FloatArray  #: (n, 6) the setpoints' poses [m, rad]
    lengths: FloatArray  #: (n, 6) the setpoints' lengths [m]
    pose_limited: np.ndarray  #: (n,) bool
    rate_limited: np.ndarray  #: (n,) bool
    held: list[str]  #: (n,) the hold reasons ("" where none)
    stroke_use: FloatArray  #: (n,)


class LimitChain:
    """Pose box, pose limiter, inverse kinematics, rate limiter and the last gate for one rig.

    Parameters
    ----------
    geometry : StewartGeometry
        The rig.
    dt : float
        Sample time [s].
    band : (float, float)
        The lengths every actuator is kept in [m] (the stroke less the margin, narrowed to
        what the link carries).
    gate_band : (float, float), optional
        The band the gate checks the wire's values against [m] (default ``band``: the margin
        is the limiter's; the wire's rounding may use part of it).
    pose_box : array_like (6, 2), optional
        A pose envelope [m, rad] (lower, upper per DOF); the chain keeps 1 % inside it.
    pose_limiter, rate_limiter : bool
        Steps 2 and 4 on or off.
    pose_output : bool
        The setpoint's pose must match its lengths (a link that sends poses): where the rate
        limiter changes the lengths, the pose comes from them by forward kinematics.
    resolution : float
        The wire's resolution [m], for the gate.
    dof_rate_max : array_like (6,), optional
        The link's DOF rate limits, for the gate.
    compiled : bool
        Use the compiled step where a C compiler is available (see the module notes).
    """

    def __init__(
        self,
        geometry: StewartGeometry,
        dt: float,
        band: tuple[float, float],
        *,
        gate_band: tuple[float, float] | None = None,
        pose_box: ArrayLike | None = None,
        pose_limiter: bool = True,
        rate_limiter: bool = True,
        pose_output: bool = False,
        resolution: float = 0.0,
        dof_rate_max: ArrayLike | None = None,
        compiled: bool = True,
    ) -> None:
        lo, hi = float(band[0]), float(band[1])
        home = geometry.home_lengths
        if not (lo < float(home.min()) and float(home.max()) < hi):
            raise KinematicsError(
                f"the band [{lo:.4f}, {hi:.4f}] m does not hold the neutral lengths "
                f"{home.round(4).tolist()}"
            )
        self.geometry = geometry
        self.dt = float(dt)
        self.band = (lo, hi)
        band_geometry = dataclasses.replace(geometry, stroke=(lo, hi))
        box = None
        if pose_box is not None:
            b = np.asarray(pose_box, dtype=np.float64)
            if b.shape != (6, 2):
                raise KinematicsError(f"pose_box must have shape (6, 2), got {b.shape}")
            # 1 % inside the envelope: the rate limiter and float32 never carry a pose out.
            width = b[:, 1] - b[:, 0]
            box = np.column_stack([b[:, 0] + 0.01 * width, b[:, 1] - 0.01 * width])
        self.pose_box: FloatArray | None = box
        self.pose_limiter = bool(pose_limiter)
        self.rate_limiter_on = bool(rate_limiter)
        self.pose_output = bool(pose_output)
        self.workspace = Workspace(band_geometry)
        self.rate_limiter = ActuatorRateLimiter(band_geometry, self.dt)
        self._fast: CompiledLimit | None = None
        if compiled:
            self._fast = compiled_limit(geometry, self.rate_limiter, lo, hi)
        if self.pose_output:
            from seacue.platform.forward import compiled_fk

            compiled_fk(geometry)  # load the compiled FK now, not inside the real-time loop
        self.gate = MotionGate(
            geometry,
            self.dt,
            band=self.band if gate_band is None else gate_band,
            resolution=float(resolution),
            dof_rate_max=dof_rate_max,
        )
        self.last_safe = Setpoint.neutral(geometry)

    @property
    def compiled(self) -> bool:
        """Whether the compiled step is in use (setting False turns it off)."""
        return self._fast is not None

    @compiled.setter
    def compiled(self, on: bool) -> None:
        if not on:
            self._fast = None
        elif self._fast is None:
            lo, hi = self.band
            self._fast = compiled_limit(self.geometry, self.rate_limiter, lo, hi)

    def stroke_use(self, lengths: ArrayLike) -> float:
        """The stroke use of lengths (6,) [m] in the band (0 at neutral, 1 at an end)."""
        return float(self.workspace.stroke_use(lengths))

    def reset(self) -> None:
        """Back to neutral at rest (the rate limiter, the last safe setpoint). The gate is
        reset by the link when it engages."""
        self.rate_limiter.reset()
        self.last_safe = Setpoint.neutral(self.geometry)

    def resync(self, sent: Setpoint) -> None:
        """The link sent something other than the chain's setpoint (a refusal, the gate):
        restart from what was sent, at the gate's lengths and rate."""
        lo, hi = self.band
        rl = self.rate_limiter
        rl.lengths = np.clip(self.gate.lengths, lo, hi)
        rl.velocity = self.gate.velocity.copy()
        self.last_safe = sent

    def step(self, pose: ArrayLike, running: bool = True) -> ChainStep:
        """One sample: the cue pose (6,) [m, rad] to the setpoint (see the module notes).

        ``running``: the rig tracks commands (otherwise the rate limiter restarts each step
        from the lengths sent, so that the rig is commanded where it is sent now).
        """
        q = np.asarray(pose, dtype=np.float64)
        limited = False
        box = self.pose_box
        finite = math.isfinite(float(q.sum()))
        if box is not None and finite:
            boxed = np.clip(q, box[:, 0], box[:, 1])
            if not np.array_equal(boxed, q):
                limited = True
                q = boxed
        lo, hi = self.band
        rl = self.rate_limiter
        fast = self._fast
        if fast is not None and self.rate_limiter_on and running and finite:
            fast(q, rl.lengths, rl.velocity)
            lo_l, hi_l, lo_n, hi_n, change, use = fast.info.tolist()
            inside = lo_l >= lo and hi_l <= hi and lo_n >= lo and hi_n <= hi  # False for NaN
            if inside and not (self.pose_output and change > _CHANGED_M):
                rl.lengths = fast.limited.copy()
                rl.velocity = fast.velocity.copy()
                sp = Setpoint(q, rl.lengths)
                self.last_safe = sp
                return ChainStep(sp, limited, change > _CHANGED_M, "", use)
        lengths = inverse_kinematics(self.geometry, q)
        if self.pose_limiter and not (lengths.min() >= lo and lengths.max() <= hi):
            # (NaN compares false: a non-finite pose is limited to neutral.)
            q, _scale = self.workspace.limit(q)
            limited = True
            lengths = inverse_kinematics(self.geometry, q)
        rate_limited = False
        if self.rate_limiter_on:
            if not running:
                rl.reset(lengths)  # starts from where the rig is sent now
            limited_l = rl.step(lengths)
            if float(np.max(np.abs(limited_l - lengths))) > _CHANGED_M:
                rate_limited = True
                if self.pose_output:
                    try:
                        q = forward_kinematics(self.geometry, limited_l, guess=q)
                    except KinematicsError:
                        q = np.full(6, np.nan)  # held below
            lengths = limited_l
        held = ""
        if not (math.isfinite(float(lengths.sum())) and math.isfinite(float(q.sum()))):
            held = "nonfinite"
        elif lengths.min() < lo or lengths.max() > hi:
            held = "out_of_stroke"
        if held:
            sp = self.last_safe
        else:
            sp = Setpoint(q, lengths)
            self.last_safe = sp
        return ChainStep(sp, limited, rate_limited, held, self.stroke_use(sp.lengths))

    def run(self, poses: ArrayLike, running: bool = True) -> ChainRun:
        """:meth:`step` over poses (n, 6) from the present state."""
        qs = np.asarray(poses, dtype=np.float64)
        if qs.ndim != 2 or qs.shape[1] != 6:
            raise KinematicsError(f"poses must have shape (n, 6), got {qs.shape}")
        n = qs.shape[0]
        out_q, out_l = np.empty((n, 6)), np.empty((n, 6))
        pl, rl = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        use = np.empty(n)
        held: list[str] = []
        for i in range(n):
            r = self.step(qs[i], running)
            out_q[i], out_l[i] = r.setpoint.pose, r.setpoint.lengths
            pl[i], rl[i], use[i] = r.pose_limited, r.rate_limited, r.stroke_use
            held.append(r.held)
        return ChainRun(out_q, out_l, pl, rl, held, use)
