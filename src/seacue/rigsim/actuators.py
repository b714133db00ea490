"""What every mock rig is built on: :class:`MockRigParams` (timing and dynamics,
``[mock_rig]``), :class:`ActuatorSim` (six simulated actuators: ramps and a servo loop with
speed and acceleration limits) and :data:`SEQ_FORGET_PARKED_S` (how long a rig must be at rest
before it forgets its host). The native, Moog and template mock rigs
(:mod:`seacue.rigsim.native`, :mod:`~seacue.rigsim.moog`, :mod:`~seacue.rigsim.template`) each
add their protocol's state machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from seacue.arrays import FloatArray
from seacue.config import check_fields, spec
from seacue.platform.geometry import StewartGeometry

__all__ = ["SEQ_FORGET_PARKED_S", "ActuatorSim", "MockRigParams"]

#: Parked for this long, the rig forgets the last accepted seq (see the module docstring) [s].
SEQ_FORGET_PARKED_S = 1.0


@dataclass(frozen=True)
class MockRigParams:
    """Behaviour of the mock rig.

    Parameters
    ----------
    timeout_s : float
        No valid command for this long parks the rig with the timeout fault [s].
    ramp_speed : float
        Actuator speed while engaging and parking [m/s].
    servo_time_constant : float
        First-order lag of each actuator's position loop while engaged [s].
    feedback_period_s : float
        Unsolicited feedback period to the last sender [s] (at most 0.05).
    substep_s : float
        Largest integration step of the actuator dynamics [s].
    power_up_s : float
        Moog mode: time in POWER_UP before the MBC reaches IDLE [s].
    """

    timeout_s: float = field(default=0.2, metadata=spec("s", 0.01, 60.0))
    ramp_speed: float = field(default=0.1, metadata=spec("m/s", 1e-3, 10.0))
    servo_time_constant: float = field(default=0.02, metadata=spec("s", 1e-4, 1.0))
    feedback_period_s: float = field(default=0.02, metadata=spec("s", 1e-3, 0.05))
    substep_s: float = field(default=0.001, metadata=spec("s", 1e-5, 0.01))
    power_up_s: float = field(default=0.5, metadata=spec("s", 0.0, 60.0))

    def __post_init__(self) -> None:
        check_fields(self, "mock_rig")


class ActuatorSim:
    """Six simulated actuators: ramps (engage, park) and a servo loop (tracking).

    The servo is a first-order position loop with time constant ``servo_time_constant``,
    capped by the speed limit and by the braking curve ``sqrt(2 a_max |e|)`` (so that the
    acceleration limit causes no overshoot), with the acceleration limited to ``a_max``; the
    lengths never leave the stroke.
    """

    def __init__(self, geometry: StewartGeometry, params: MockRigParams) -> None:
        self.geometry = geometry
        self.params = params
        self.lengths = geometry.park_lengths.copy()
        self.velocity = np.zeros(6)
        self.target = self.lengths.copy()

    def _ramp(self, goal: FloatArray, h: float) -> bool:
        step = self.params.ramp_speed * h
        d = goal - self.lengths
        self.lengths = self.lengths + np.clip(d, -step, step)
        return bool(np.all(np.abs(goal - self.lengths) < 1e-6))

    def _servo(self, h: float) -> bool:
        """One servo step of ``h`` [s]; True if the lag asked for more than the speed limit.

        Scalar code: it runs once per integration sub-step (1 ms), on six values, in the
        mock rig process that shares the machine with the service.
        """
        g = self.geometry
        vmax, amax = g.max_velocity, g.max_acceleration
        tau = self.params.servo_time_constant
        lo, hi = g.stroke
        dvmax = amax * h
        cur = self.lengths.tolist()
        vel = self.velocity.tolist()
        tgt = self.target.tolist()
        limited = False
        for i in range(6):
            err = tgt[i] - cur[i]
            v_lag = err / tau
            if abs(v_lag) > vmax:
                limited = True
            cap = min(vmax, math.sqrt(2.0 * amax * abs(err)))
            v_des = min(max(v_lag, -cap), cap)
            v = vel[i] + min(max(v_des - vel[i], -dvmax), dvmax)
            vel[i] = v
            cur[i] = min(max(cur[i] + v * h, lo), hi)
        self.velocity = np.array(vel)
        self.lengths = np.array(cur)
        return limited
