"""The model-predictive washout (Dagdelen et al. 2009; Beghi, Bruschetta et al. 2012-2017;
Katliar et al. 2017; Khusro et al. 2020), with wave preview.

Each sample, a quadratic programme over a horizon of ``N`` intervals chooses the platform's
accelerations ``U = (u_0 ... u_{N-1})`` (:mod:`seacue.cueing.mpcmodel`: the platform's
kinematics and the rider's otolith and canal models, linear, small angles); the first input is
applied for one sample and the problem is solved again from the new state (receding horizon).

Cost (weights of :class:`MPCParams`, every node ``k = 1 ... N`` weighted by its interval
``h``, so that the cost approximates a time integral whatever the grid):

.. math::
    J = \\sum_k h_k \\Big[(y_k - y^v_k)^T W_e (y_k - y^v_k) + p_k^T W_p p_k + v_k^T W_v v_k
        + u_{k-1}^T W_u u_{k-1}\\Big] + \\sum_k \\frac{(u_k - u_{k-1})^T W_j (u_k - u_{k-1})}{h_k}
        + \\rho_1 \\sigma + \\rho_2 \\sigma^2

plus the terminal cost ``sum_i (p_N, v_N)_i^T P_i (p_N, v_N)_i`` and, when the vehicle's
attitude is given, ``sum_k h_k w_a |(phi, theta)_k - (phi, theta)^v_k|^2``; with ``y`` the
perceived signals on the platform, ``y^v`` the vehicle's (the same vestibular
models run on the vehicle's motion, from their present state), ``p`` and ``v`` the platform's
pose and velocity (the washout towards neutral), ``u`` the input and its change (the jerk term,
``u_{-1}`` the input applied last); ``W_e`` is the inverse square of the perception thresholds
(Reid & Nahon 1985) times ``error_weight``, so that an error at threshold costs the same in
every sense. ``P_i`` is the discrete Riccati solution of the DOF's double integrator with the
washout weights on its state and, on its acceleration, the weight of the perceived error it
causes: the cost of bringing the platform to rest after the horizon. Without it a 1.5 s
horizon does not see what a drift costs (measured: on a rig with a 5.8 m stroke, the
platform drifted 5 m in 40 s), and the constraints alone would wash the platform out.

Constraints, at every node: pose within ``pose_limit``, velocity within ``velocity_limit``;
every actuator length within the stroke band that ``stroke_use_max`` leaves (0 = neutral,
1 = an end of the stroke, :meth:`seacue.platform.workspace.Workspace.stroke_use`), through the
inverse kinematics linearised about the previous solution's predicted pose at that node
(``l(p) ~ l(p^*) + J(p^*)(p - p^*)``, :func:`seacue.platform.kinematics.length_jacobian`; the
first solve linearises about neutral), and every actuator speed ``J(p^*) p'`` within
``actuator_speed_use_max`` of the rig's ``max_velocity``; inputs within ``accel_limit`` /
``angular_accel_limit`` (simple bounds). The pose, velocity, length and speed constraints are
softened by one slack ``sigma >= 0`` with a large exact penalty (``rho_1``), so that the
problem is always feasible: a state the constraints cannot hold (after a disturbance) is
steered back at the least violation instead of failing.

The problem is condensed (states eliminated) and the inputs are blocked (equal over blocks of
2, 2, 3, 4, ... intervals): ``6 B + 1`` variables for ``B`` blocks and ``48 C`` rows for the
``C`` constrained nodes (pose, velocity, lengths and speeds, each bound on both sides with the
slack; the defaults: 31 and 288). CasADi's ``qpsol`` builds it once over qpOASES (a dense
active-set method) from expressions of a parameter vector (the state, the reference, the last
input, the vehicle's attitude, the length Jacobians and constants), so that per sample only
the parameters change; the solver is warm-started from the last solution.

Reference over the horizon: the vehicle's input held at the present sample, or, with a
*preview* (:meth:`MPCWashout.step` ``preview=``), the predicted vehicle motion, interpolated at
each interval's midpoint (held beyond its end). The built-in ship source predicts exactly (its
sea is deterministic); the offline tools pass the known future (:meth:`MPCWashout.run`).

Fallback: if a solve fails (the solver's status) or takes longer than ``time_budget_s``, the
output follows the last good plan (its own exact trajectory) blended over ``fallback_blend_s``
into the classical washout's output (run every sample on the same input, so that it is warm),
and ``stats["fallbacks"]`` counts it; the prediction model is re-synchronised with what was
output, so the next good solve continues from there without a step.

References
----------
M. Dagdelen, G. Reymond, A. Kemeny, M. Bordier, N. Maizi, "Model-based predictive motion
cueing strategy for vehicle driving simulators", *Control Engineering Practice* 17 (2009).
A. Beghi, M. Bruschetta, F. Maran, "A real time implementation of MPC based motion cueing
strategy for driving simulators", *IEEE CDC* (2012); M. Bruschetta, F. Maran, A. Beghi, "A fast
implementation of MPC-based motion cueing algorithms for mid-size road vehicle motion
simulators", *Vehicle System Dynamics* 55 (2017).
M. Katliar, J. Fischer, G. Frison, M. Diehl, H. Teufel, H. H. Buelthoff, "Nonlinear model
predictive control of a cable-robot-based motion simulator", *IFAC-PapersOnLine* 50 (2017).
Y. R. Khusro, Y. Zheng, M. Grottoli, B. Shyrokau, "MPC-based motion-cueing algorithm for a
6-DOF driving simulator with actuator constraints", *Vehicles* 2 (2020) (the actuator lengths
in the constraints).
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import sys
import time
from collections import deque
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, spec
from seacue.cueing.classical import ClassicalWashout, gravity_specific_force
from seacue.cueing.mpcmodel import N_INPUTS, N_STATES, POSE, VELOCITY, CondensedModel
from seacue.cueing.params import _axes, replace_params, sample_arrays, series_arrays
from seacue.cueing.presets import CLASSICAL_PRESETS
from seacue.errors import SeacueError
from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import inverse_kinematics, length_jacobian
from seacue.vestibular.thresholds import REID_NAHON_1985

__all__ = ["MPCParams", "MPCWashout"]

log = logging.getLogger(__name__)

#: How many samples' timings :attr:`MPCWashout.stats` keeps (the latest).
TIMING_SAMPLES = 1_000_000

Vec3 = tuple[float, float, float]
Vec6 = tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class MPCParams:
    """Parameters of :class:`MPCWashout` (module notes). Triples are ``(x, y, z)`` or
    ``(roll, pitch, yaw)``.

    Parameters
    ----------
    horizon_s : float
        Prediction horizon [s] (at least 1 s): one sample, then intervals of ``step_s``.
    step_s : float
        Prediction interval after the first [s].
    error_weight : (float, ..., float)
        Factors on the threshold-normalised perceived error of ``f_x, f_y, f_z, p, q, r`` [-].
    position_weight, velocity_weight : (float, float, float)
        Washout towards neutral: displacement [m^-2 s^-1], velocity [(m/s)^-2 s^-1].
    angle_weight, angular_velocity_weight : (float, float, float)
        The same for the rotations [rad^-2 s^-1], [(rad/s)^-2 s^-1].
    attitude_weight : (float, float)
        On the platform's roll and pitch against the vehicle's (when the attitude is given)
        [rad^-2 s^-1]: on a ship the rider sees the horizon roll and pitch with the bridge's
        windows, so the platform keeps the ship's attitude and renders the specific force
        the tilt does not give by translation.
    accel_weight, angular_accel_weight : (float, float, float)
        Input weights [(m/s^2)^-2 s^-1], [(rad/s^2)^-2 s^-1].
    jerk_weight, angular_jerk_weight : (float, float, float)
        Weights on the input's change per interval [(m/s^3)^-2 s^-1], [(rad/s^3)^-2 s^-1].
    position_limit : (float, float, float)
        Platform displacement bound [m].
    angle_limit_deg : (float, float, float)
        Platform roll, pitch, yaw bound [deg].
    velocity_limit : (float, float, float)
        Platform velocity bound [m/s].
    angular_velocity_limit_deg : (float, float, float)
        Platform angular velocity bound [deg/s].
    accel_limit : (float, float, float)
        Platform acceleration bound [m/s^2].
    angular_accel_limit_deg : (float, float, float)
        Platform angular acceleration bound [deg/s^2].
    stroke_use_max : float
        Largest stroke use the length constraints allow [-] (1 = the stroke's ends).
    actuator_speed_use_max : float
        Largest actuator speed as a fraction of the rig's ``max_velocity`` [-]: a servo that
        lags ``tau`` behind set-points arriving every ``dt`` is asked ``v (1 + dt / tau)``
        right after each (the mock rig: 20 ms, 10 ms: 1.5 v), so 0.5 keeps a margin.
    head_position_m : (float, float, float)
        Where the rider's head is, platform frame FRD [m] (the metric's default point).
    slack_weight : float
        Exact penalty ``rho_1`` on the constraint slack (``rho_2 = rho_1^2``).
    time_budget_s : float
        A solve longer than this falls back (module notes) [s].
    fallback_blend_s : float
        Blend from the last plan into the classical washout's output [s].
    preview : bool
        Whether the service asks its source for a preview (the washout uses one whenever
        :meth:`MPCWashout.step` is given one).

    Notes
    -----
    Defaults (seacue's; no published weight set for this plant could be confirmed here): the
    threshold weights make an error at threshold cost the same on every axis; on top of them
    the rotations weigh 10 (a false rotation cue on a ship, whose rates are small, is worse
    than a missing translation) and heave 0.3 (the wave heave needs metres of stroke: chasing
    it costs the stroke the other axes need; measured without the terminal cost below, on the
    moderate beam sea of the
    bulk carrier, 90 s, mean nRMSE 0.44 with heave at 1 and 0.41 at 0.3, yaw 0.39 -> 0.22),
    attitude weight 1e6 (p and q nRMSE 0.29 at 1e5, 0.10-0.15 at 1e6), washout and input weights
    chosen on the cueing benchmark's ship cases at 100 Hz (``benchmarks/cueing.py``; the
    figures are in docs/cueing.md) so that the platform returns to neutral after a sustained
    input and the input is smooth. The limits are those of the default rig
    (``StewartGeometry.default()``: 0.4 m/s actuator speed, 4 m/s^2 acceleration) with a
    margin; ``stroke_use_max`` 0.85 keeps the peak stroke use under the classical ship set's
    in rough seas (0.91).
    """

    horizon_s: float = field(default=1.5, metadata=spec("s", 0.2, 20.0))
    step_s: float = field(default=0.1, metadata=spec("s", 1e-3, 2.0))
    error_weight: Vec6 = field(
        default=(1.0, 1.0, 0.3, 10.0, 10.0, 10.0), metadata=_axes("", 0, 1e6)
    )
    position_weight: Vec3 = field(default=(2.0, 2.0, 2.0), metadata=_axes("m^-2 s^-1", 0, 1e6))
    velocity_weight: Vec3 = field(default=(1.0, 1.0, 1.0), metadata=_axes("(m/s)^-2 s^-1", 0, 1e6))
    angle_weight: Vec3 = field(default=(0.5, 0.5, 0.5), metadata=_axes("rad^-2 s^-1", 0, 1e6))
    angular_velocity_weight: Vec3 = field(
        default=(0.1, 0.1, 0.1), metadata=_axes("(rad/s)^-2 s^-1", 0, 1e6)
    )
    accel_weight: Vec3 = field(
        default=(0.01, 0.01, 0.01), metadata=_axes("(m/s^2)^-2 s^-1", 0, 1e6)
    )
    angular_accel_weight: Vec3 = field(
        default=(0.01, 0.01, 0.01), metadata=_axes("(rad/s^2)^-2 s^-1", 0, 1e6)
    )
    attitude_weight: tuple[float, float] = field(
        default=(1e6, 1e6), metadata=spec("rad^-2 s^-1", 0, 1e9, broadcast=True)
    )
    jerk_weight: Vec3 = field(default=(1e-4, 1e-4, 1e-4), metadata=_axes("(m/s^3)^-2 s^-1", 0, 1e6))
    angular_jerk_weight: Vec3 = field(
        default=(1e-4, 1e-4, 1e-4), metadata=_axes("(rad/s^3)^-2 s^-1", 0, 1e6)
    )
    position_limit: Vec3 = field(default=(0.25, 0.25, 0.2), metadata=_axes("m", 1e-3, 10.0))
    angle_limit_deg: Vec3 = field(default=(20.0, 20.0, 25.0), metadata=_axes("deg", 0.1, 60.0))
    velocity_limit: Vec3 = field(default=(0.4, 0.4, 0.3), metadata=_axes("m/s", 1e-3, 10.0))
    angular_velocity_limit_deg: Vec3 = field(
        default=(30.0, 30.0, 30.0), metadata=_axes("deg/s", 0.1, 1000.0)
    )
    accel_limit: Vec3 = field(default=(3.0, 3.0, 3.0), metadata=_axes("m/s^2", 1e-3, 100.0))
    angular_accel_limit_deg: Vec3 = field(
        default=(200.0, 200.0, 200.0), metadata=_axes("deg/s^2", 0.1, 1e5)
    )
    stroke_use_max: float = field(default=0.85, metadata=spec("", 0.05, 1.0))
    actuator_speed_use_max: float = field(default=0.5, metadata=spec("", 0.01, 1.0))
    head_position_m: Vec3 = field(default=(0.0, 0.0, -1.0), metadata=_axes("m", -5.0, 5.0))
    slack_weight: float = field(default=1e4, metadata=spec("", 1.0, 1e9))
    time_budget_s: float = field(default=0.008, metadata=spec("s", 1e-5, 10.0))
    fallback_blend_s: float = field(default=0.5, metadata=spec("s", 0.0, 10.0))
    preview: bool = field(default=False, metadata=spec())

    def __post_init__(self) -> None:
        check_fields(self)
        if self.step_s > self.horizon_s:
            raise SeacueError(
                f"mpc.step_s {self.step_s} s must not exceed mpc.horizon_s {self.horizon_s} s"
            )

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], base: MPCParams | None = None) -> MPCParams:
        """Build from a mapping (a TOML table) on top of ``base`` (default: the defaults).

        Unknown keys raise, naming the valid ones."""
        return replace_params(cls() if base is None else base, values, "mpc")


def gravity_remainder(euler: ArrayLike) -> FloatArray:
    """What the tilt ``(roll, pitch)`` of ``euler`` (..., 3) [rad] gives of gravity beyond the
    prediction model's first order: ``f_g(phi, theta) - (g theta, -g phi, -g)`` (..., 3)
    [m/s^2] (:func:`seacue.cueing.classical.gravity_specific_force`).

    A platform holding the vehicle's attitude feels it as the vehicle does, so it is taken off
    the vehicle's reference: else a list of 5 deg (``g (1 - cos 5 deg) = 0.037 m/s^2`` on
    ``f_z``) would read as a sustained heave acceleration to render."""
    e = np.asarray(euler, dtype=np.float64)
    roll, pitch = e[..., 0], e[..., 1]
    lin = np.stack([G * pitch, -G * roll, np.full_like(roll, -G)], -1)
    return np.asarray(gravity_specific_force(roll, pitch) - lin, dtype=np.float64)


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """File descriptor 1 to the null device for the block (a C library's banner would
    otherwise corrupt a ``--json`` report on stdout)."""
    sys.stdout.flush()
    try:
        fd = os.dup(1)
    except OSError:  # no stdout to protect
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            try:
                yield
            finally:
                os.dup2(fd, 1)
    finally:
        os.close(fd)


@dataclass
class _Plan:
    """A solved plan: the node states (N + 1, 27) from now and the inputs (N, 6)."""

    x: FloatArray
    u: FloatArray
    h: FloatArray
    age: float = 0.0  # time since it was made [s]

    def pose_at(self, tau: float) -> FloatArray:
        """The planned pose ``tau`` [s] after the plan was made (exact under constant
        accelerations; held at the horizon's end)."""
        ends = np.cumsum(self.h)
        k = int(np.searchsorted(ends, tau, side="right"))
        if k >= self.h.size:
            return self.x[-1, POSE].copy()
        t0 = 0.0 if k == 0 else float(ends[k - 1])
        s = tau - t0
        x = self.x[k]
        return np.asarray(x[POSE] + x[VELOCITY] * s + 0.5 * self.u[k] * s * s)


class MPCWashout:
    """Model-predictive washout: specific force and angular velocity to a platform pose.

    Parameters
    ----------
    params : MPCParams or None
        ``None`` gives the defaults.
    dt : float
        Sample time [s].
    geometry : StewartGeometry, optional
        The rig whose actuator lengths are constrained (default: ``StewartGeometry.default()``).
    fallback : ClassicalParams, optional
        The classical washout's parameters for the fallback (default: the ``ship`` preset).

    Notes
    -----
    ``step(f_body, omega_body, euler=None, preview=None)`` takes the vehicle's specific force
    [m/s^2] (``(0, 0, -g)`` at rest), angular velocity [rad/s], its attitude (for the fallback
    classical washout; optional) and an optional preview (a :class:`~seacue.motion.VehicleMotion`
    whose ``t`` is seconds after this sample, ``t[0] = 0``), and returns the pose ``[x, y, z,
    roll, pitch, yaw]`` [m, rad] one sample ahead (the pose the platform reaches at the end of
    the sample under the input applied now). ``stats``: ``solves``, ``fallbacks`` (samples
    output by the fallback), ``failures`` (solver status), ``overruns`` (time budget),
    ``violation_max`` (the largest slack used [m or rad]), and of the latest
    :data:`TIMING_SAMPLES` samples ``solve_s`` (each sample's optimisation: the reference, the
    constraint linearisation and the QP [s]) and ``qp_s`` (the QP solver's call alone [s]).
    """

    uses_preview = True

    def __init__(
        self,
        params: MPCParams | None,
        dt: float,
        geometry: Any = None,
        fallback: Any = None,
    ) -> None:
        self.params = p = MPCParams() if params is None else params
        if not (math.isfinite(dt) and dt > 0.0):
            raise SeacueError(f"dt must be a finite sample time > 0 s, got {dt}")
        if p.horizon_s < 1.0 - 1e-9:
            log.info("mpc: horizon %.2f s is shorter than 1 s", p.horizon_s)
        self.dt = float(dt)
        self.geometry = StewartGeometry.default() if geometry is None else geometry
        n = max(2, 1 + math.ceil((p.horizon_s - self.dt) / p.step_s - 1e-9))
        self.model = CondensedModel.build(self.dt, p.step_s, n, p.head_position_m)
        with _quiet_stdout():  # qpOASES prints its banner on stdout
            self._build_qp()
        self.fallback = ClassicalWashout(
            CLASSICAL_PRESETS["ship"] if fallback is None else fallback, self.dt
        )
        self._rest = np.array([0.0, 0.0, -G, 0.0, 0.0, 0.0])
        #: force a solver failure (tests of the fallback): the number of solves to fail
        self.inject_failures = 0
        self.stats: dict[str, Any] = {}
        self.reset()
        with _quiet_stdout():  # qpOASES prints its banner on stdout at its first solve
            self._solve(self._x, np.zeros((self.model.n, 6)), None)
        self.reset()

    # -- set-up ---------------------------------------------------------------------------------

    @property
    def horizon_s(self) -> float:
        """The prediction horizon [s]."""
        return float(self.model.times[-1])

    def _build_qp(self) -> None:
        import casadi as ca  # a dependency; loaded with the washout, not with seacue

        p, m = self.params, self.model
        n = m.n
        thr = REID_NAHON_1985
        err = np.array(
            [
                *[1.0 / s**2 for s in thr.specific_force],
                *[1.0 / math.radians(s) ** 2 for s in thr.angular_velocity_deg],
            ]
        ) * np.asarray(p.error_weight)
        wp = np.array([*p.position_weight, *p.angle_weight])
        wv = np.array([*p.velocity_weight, *p.angular_velocity_weight])
        wu = np.array([*p.accel_weight, *p.angular_accel_weight])
        wj = np.array([*p.jerk_weight, *p.angular_jerk_weight])
        h = m.h
        # Move blocking: the inputs of intervals in one block are equal (blocks of 2, 2, 3,
        # 4, ... intervals: the sample applied now shares its input with the first full
        # interval, so that the applied input is one the cost sees over a whole interval);
        # U = M V with V the block inputs.
        sizes: list[int] = []
        while sum(sizes) < n:
            sizes.append(min(max(2, len(sizes) + 1), n - sum(sizes)))
        nb = len(sizes)
        block_of = np.repeat(np.arange(nb), sizes)
        mb = np.kron(np.eye(nb)[block_of], np.eye(N_INPUTS))  # (6 N, 6 nb)
        self._blocks = mb
        # Constrained nodes: the first node and the end of every block.
        ends = np.cumsum(sizes) - 1
        self._nodes = nodes = np.unique(np.concatenate([[0], ends]))
        sel_y = m.rows([], out=m.c)
        sel_p = m.rows(list(POSE))
        sel_v = m.rows(list(VELOCITY))
        phi_y, gam_y = sel_y @ m.s, sel_y @ m.t_u @ mb
        phi_p, gam_p = sel_p @ m.s, sel_p @ m.t_u @ mb
        phi_v, gam_v = sel_v @ m.s, sel_v @ m.t_u @ mb
        self._phi_p = phi_p
        self._gam_p_full = sel_p @ m.t_u  # (6 N, 6 N), for the plan's node poses
        we, wpb, wvb = np.kron(h, err), np.kron(h, wp), np.kron(h, wv)
        wub = np.kron(h, wu)
        nu = N_INPUTS * n
        dif = (np.eye(nu) - np.eye(nu, k=-N_INPUTS)) @ mb
        wjb = np.kron(1.0 / h, wj)
        term = self._terminal(err, wp, wv, wu)
        nv = N_INPUTS * nb
        # parameters: x0, the reference (6 N), the last input, per constrained node the
        # length Jacobian (36, row-major) and the lengths' constant (6)
        nc = nodes.size
        n_par = N_STATES + 6 * n + N_INPUTS + 2 * n + 1 + nc * 42
        v = ca.MX.sym("v", nv + 1)
        par = ca.MX.sym("p", n_par)
        o = 0
        x0 = par[o : o + N_STATES]
        o += N_STATES
        yref = par[o : o + 6 * n]
        o += 6 * n
        u_prev = par[o : o + N_INPUTS]
        o += N_INPUTS
        att_ref = par[o : o + 2 * n]  # the vehicle's roll and pitch at the nodes
        o += 2 * n
        att_on = par[o]  # 1 with a vehicle attitude, 0 without
        o += 1
        vb, slack = v[:nv], v[nv]
        ey = ca.mtimes(ca.DM(phi_y), x0) + ca.mtimes(ca.DM(gam_y), vb) - yref
        pose = ca.mtimes(ca.DM(phi_p), x0) + ca.mtimes(ca.DM(gam_p), vb)
        vel = ca.mtimes(ca.DM(phi_v), x0) + ca.mtimes(ca.DM(gam_v), vb)
        d0 = ca.vertcat(u_prev, ca.DM.zeros(nu - N_INPUTS))
        jerk = ca.mtimes(ca.DM(dif), vb) - d0
        att_sel = np.zeros((2 * n, 6 * n))
        for k in range(n):
            att_sel[2 * k, 6 * k + 3] = att_sel[2 * k + 1, 6 * k + 4] = 1.0
        ea = ca.mtimes(ca.DM(att_sel), pose) - att_ref
        wab = np.kron(h, np.asarray(p.attitude_weight))
        cost = (
            ca.dot(ca.DM(we) * ey, ey)
            + att_on * ca.dot(ca.DM(wab) * ea, ea)
            + ca.dot(ca.DM(wpb) * pose, pose)
            + ca.dot(ca.DM(wvb) * vel, vel)
            + ca.dot(ca.DM(np.diag(mb.T @ (wub[:, None] * mb))) * vb, vb)
            + ca.dot(ca.DM(wjb) * jerk, jerk)
            + sum(
                ca.mtimes(
                    [
                        ca.vertcat(pose[-6 + i], vel[-6 + i]).T,
                        ca.DM(term[i]),
                        ca.vertcat(pose[-6 + i], vel[-6 + i]),
                    ]
                )
                for i in range(6)
            )
            + p.slack_weight * slack
            + p.slack_weight**2 * slack**2
        )
        rows = []
        for k in nodes.tolist():
            jac = ca.reshape(par[o : o + 36], 6, 6).T  # row-major in p
            const = par[o + 36 : o + 42]
            o += 42
            rows.append(pose[6 * k : 6 * k + 6])
            rows.append(vel[6 * k : 6 * k + 6])
            rows.append(ca.mtimes(jac, pose[6 * k : 6 * k + 6]) + const)
            rows.append(ca.mtimes(jac, vel[6 * k : 6 * k + 6]))  # the actuator speeds
        g = ca.vertcat(*rows)
        self._solver = ca.qpsol(
            "mpc_washout",
            "qpoases",
            {"x": v, "p": par, "f": cost, "g": ca.vertcat(g - slack, g + slack)},
            {"printLevel": "none", "error_on_fail": False, "sparse": False},
        )
        # bounds
        lim_p = np.array([*p.position_limit, *np.radians(p.angle_limit_deg)])
        lim_v = np.array([*p.velocity_limit, *np.radians(p.angular_velocity_limit_deg)])
        lim_u = np.array([*p.accel_limit, *np.radians(p.angular_accel_limit_deg)])
        home = self.geometry.home_lengths
        lo, hi = self.geometry.stroke
        s = p.stroke_use_max
        speed = np.full(6, p.actuator_speed_use_max * self.geometry.max_velocity)
        upper = np.tile(np.concatenate([lim_p, lim_v, home + s * (hi - home), speed]), nc)
        lower = np.tile(np.concatenate([-lim_p, -lim_v, home - s * (home - lo), -speed]), nc)
        inf = np.full(upper.size, np.inf)
        self._ubg = np.concatenate([upper, inf])
        self._lbg = np.concatenate([-inf, lower])
        self._lbx = np.concatenate([-np.tile(lim_u, nb), [0.0]])
        self._ubx = np.concatenate([np.tile(lim_u, nb), [np.inf]])
        self._lim_u = lim_u
        self._n_par = n_par
        self._nv = nv

    def _terminal(
        self, err: FloatArray, wp: FloatArray, wv: FloatArray, wu: FloatArray
    ) -> list[FloatArray]:
        """The terminal cost per DOF (2 x 2 on its pose and velocity at the horizon's end):
        the value function of returning it to rest beyond the horizon, the discrete Riccati
        solution for the DOF's double integrator at ``step_s`` with the state weights of the
        washout (``wp``, ``wv``) and, on its acceleration, the input weight plus the weight of
        the perceived error it causes (the otolith's for a translation, the canal's for a
        rotation: braking is felt). Without it, a short horizon does not see what a drift
        costs, and the platform is washed out only by the constraints."""
        from scipy.linalg import solve_discrete_are

        h = self.params.step_s
        a = np.array([[1.0, h], [0.0, 1.0]])
        b = np.array([[0.5 * h * h], [h]])
        out = []
        for i in range(6):
            q = h * np.diag([wp[i], wv[i]]) + 1e-9 * np.eye(2)
            r = np.array([[h * (err[i] + wu[i])]])
            out.append(np.asarray(solve_discrete_are(a, b, q, r), dtype=np.float64))
        return out

    def reset(self) -> None:
        """Back to neutral, at rest, with the vestibular states zero."""
        self._x = np.zeros(N_STATES)
        self._z = np.zeros(15)  # the vehicle's vestibular states
        self._u_prev = np.zeros(N_INPUTS)
        n = self.model.n
        self._lin = np.zeros((n, 6))  # the poses the lengths are linearised about
        self._plan: _Plan | None = None
        self._fallback_since: float | None = None
        self._blend_from: _Plan | None = None
        self._lam_x: Any = None
        self._lam_a: Any = None
        self._x0_sol: Any = None
        self.fallback.reset()
        self.stats = {
            "solves": 0,
            "fallbacks": 0,
            "failures": 0,
            "overruns": 0,
            "violation_max": 0.0,
            "solve_s": deque(maxlen=TIMING_SAMPLES),
            "qp_s": deque(maxlen=TIMING_SAMPLES),
        }

    # -- one sample -----------------------------------------------------------------------------

    def _mids(self) -> FloatArray:
        """The prediction intervals' midpoints after now [s]."""
        return np.asarray(self.model.times - 0.5 * self.model.h)

    def _reference_inputs(
        self, w_now: FloatArray, preview: VehicleMotion | None, attitude: bool
    ) -> FloatArray:
        """The vehicle's input (N, 6) over the intervals: held, or the preview's at each
        interval's midpoint (the first interval always the present sample's); with
        ``attitude``, less :func:`gravity_remainder` of the preview's attitude."""
        n = self.model.n
        w = np.tile(w_now, (n, 1))
        if preview is not None:
            mids = self._mids()[1:]
            f = preview.f_body - self._rest[:3]
            if attitude:
                f = f - gravity_remainder(preview.euler)
            om = preview.omega_body
            for j in range(3):
                w[1:, j] = np.interp(mids, preview.t, f[:, j])
                w[1:, 3 + j] = np.interp(mids, preview.t, om[:, j])
        return w

    def _length_params(self) -> FloatArray:
        """Per constrained node, the length Jacobian at the linearisation pose (36, row-major)
        and the constant ``l(p*) - J p*`` (6)."""
        lin = self._lin[self._nodes]
        ell = inverse_kinematics(self.geometry, lin)
        out = np.empty((lin.shape[0], 42))
        for i in range(lin.shape[0]):
            jac = length_jacobian(self.geometry, lin[i])
            out[i, :36] = jac.ravel()
            out[i, 36:] = ell[i] - jac @ lin[i]
        return out.ravel()

    def _solve(
        self, x0: FloatArray, yref: FloatArray, att: FloatArray | None
    ) -> tuple[FloatArray | None, float]:
        """Solve the QP from state ``x0`` against the reference (N, 6) and the vehicle's roll
        and pitch at the nodes (N, 2) or None: the inputs (N * 6,) or None on a failure, and
        the slack used."""
        n = self.model.n
        on = 0.0 if att is None else 1.0
        a = np.zeros(2 * n) if att is None else np.asarray(att, dtype=np.float64).ravel()
        par = np.concatenate([x0, yref.ravel(), self._u_prev, a, [on], self._length_params()])
        args: dict[str, Any] = {
            "p": par,
            "lbg": self._lbg,
            "ubg": self._ubg,
            "lbx": self._lbx,
            "ubx": self._ubx,
        }
        if self._x0_sol is not None:
            args.update(x0=self._x0_sol, lam_x0=self._lam_x, lam_g0=self._lam_a)
        if self.inject_failures > 0:
            self.inject_failures -= 1
            return None, 0.0
        t0 = time.perf_counter()
        try:
            res = self._solver(**args)
            self.stats["qp_s"].append(time.perf_counter() - t0)
        except RuntimeError as exc:  # casadi reports a solver error as RuntimeError
            log.warning("mpc: the QP solver raised: %s", exc)
            return None, 0.0
        if not self._solver.stats().get("success", False):
            return None, 0.0
        sol = np.asarray(res["x"], dtype=np.float64).ravel()
        if not np.all(np.isfinite(sol)):
            return None, 0.0
        self._x0_sol, self._lam_x, self._lam_a = res["x"], res["lam_x"], res["lam_g"]
        return self._blocks @ sol[: self._nv], float(sol[self._nv])

    def _advance(
        self,
        w: FloatArray,
        f: FloatArray,
        omega: FloatArray,
        euler: Any,
        wref: FloatArray,
        att: FloatArray | None,
    ) -> FloatArray:
        m = self.model
        n = m.n
        fb_pose = self.fallback.step(f, omega, euler)
        t0 = time.perf_counter()
        yref, _ = m.reference(self._z, wref)
        x0 = self._x
        u, slack = self._solve(x0, yref, att)
        took = time.perf_counter() - t0
        st = self.stats
        st["solve_s"].append(took)
        st["solves"] += 1
        ok = u is not None
        if not ok:
            st["failures"] += 1
        elif took > self.params.time_budget_s:
            st["overruns"] += 1
            ok = False
        if ok and u is not None:
            st["violation_max"] = max(st["violation_max"], slack)
            u0 = u[:N_INPUTS]
            x_new = m.a1 @ x0 + m.b1 @ u0
            nodes = (m.s @ x0 + m.t_u @ u).reshape(n, N_STATES)
            self._lin = nodes[:, POSE].copy()
            self._plan = _Plan(np.vstack([x0, nodes]), u.reshape(n, N_INPUTS).copy(), m.h)
            self._fallback_since = None
            self._u_prev = u0
            self._x = x_new
        else:
            pose = self._fall_back(x0, fb_pose)
            self._x = self._resync(x0, pose)
        self._z = m.ref_a[0] @ self._z + m.ref_b[0] @ w
        if self._plan is not None:
            self._plan.age += self.dt
        return np.asarray(self._x[POSE], dtype=np.float64)

    def _fall_back(self, x0: FloatArray, fb_pose: FloatArray) -> FloatArray:
        """The fallback output (module notes): the last plan blended into the classical
        washout's pose."""
        self.stats["fallbacks"] += 1
        if self._fallback_since is None:
            self._fallback_since = 0.0
            self._blend_from = self._plan
            if self.stats["fallbacks"] in (1, 10, 100, 1000, 10000):
                log.warning(
                    "mpc: solve failed or late (%d samples so far): following the last plan "
                    "into the classical washout",
                    self.stats["fallbacks"],
                )
        self._fallback_since += self.dt
        blend = self.params.fallback_blend_s
        b = 0.0 if blend <= 0.0 else max(0.0, 1.0 - self._fallback_since / blend)
        plan = self._blend_from
        held = x0[POSE] if plan is None else plan.pose_at(plan.age + self.dt)
        return np.asarray(b * held + (1.0 - b) * np.asarray(fb_pose))

    def _resync(self, x0: FloatArray, pose: FloatArray) -> FloatArray:
        """The model state after outputting ``pose``: the platform's pose and velocity from
        what was output, the rider's vestibular states driven by the implied input."""
        m = self.model
        vel = (pose - x0[POSE]) / self.dt
        u = (vel - x0[VELOCITY]) / self.dt
        x = m.a1 @ x0 + m.b1 @ u
        x[POSE] = pose
        x[VELOCITY] = vel
        self._u_prev = np.clip(u, -self._lim_u, self._lim_u)
        self._lin = np.tile(pose, (m.n, 1))
        self._x0_sol = None
        return np.asarray(x)

    def step(
        self,
        f_body: ArrayLike,
        omega_body: ArrayLike,
        euler: ArrayLike | None = None,
        preview: VehicleMotion | None = None,
    ) -> FloatArray:
        """One sample (class notes) -> pose (6,) [m, rad]."""
        f, om = sample_arrays(f_body, omega_body)
        w = np.concatenate([f, om]) - self._rest
        if preview is not None and not isinstance(preview, VehicleMotion):
            raise SeacueError(f"preview must be a VehicleMotion or None, got {type(preview)}")
        att = None
        if euler is not None:
            e = np.asarray(euler, dtype=np.float64)
            if e.shape != (3,):
                raise SeacueError(f"euler must have shape (3,), got {e.shape}")
            w[:3] -= gravity_remainder(e)
            att = np.tile(e[:2], (self.model.n, 1))
            if preview is not None:
                for j in range(2):
                    att[:, j] = np.interp(self.model.times, preview.t, preview.euler[:, j])
        wref = self._reference_inputs(w, preview, att is not None)
        return self._advance(w, f, om, euler, wref, att)

    def run(
        self,
        f_body: ArrayLike,
        omega_body: ArrayLike,
        euler: ArrayLike | None = None,
        preview: bool = False,
    ) -> FloatArray:
        """A series (n, 3), (n, 3), optional (n, 3) attitude -> poses (n, 6), from the reset
        state. With ``preview`` every sample sees the series' own future (the offline tools
        know it; held beyond the end). The state of :meth:`step` is not kept."""
        f, om, e = series_arrays(f_body, omega_body, euler)
        w_all = np.hstack([f, om]) - self._rest
        if e is not None:
            w_all[:, :3] -= gravity_remainder(e)
        self.reset()
        n = f.shape[0]
        grid = np.arange(n, dtype=np.float64)
        offs = self._mids()[1:] / self.dt
        node_offs = self.model.times / self.dt
        out = np.empty((n, 6))
        for i in range(n):
            w = w_all[i]
            wref = np.tile(w, (self.model.n, 1))
            att = None if e is None else np.tile(e[i, :2], (self.model.n, 1))
            if preview:
                pos = i + offs
                for j in range(6):
                    wref[1:, j] = np.interp(pos, grid, w_all[:, j])
                if e is not None and att is not None:
                    for j in range(2):
                        att[:, j] = np.interp(i + node_offs, grid, e[:, j])
            out[i] = self._advance(w, f[i], om[i], None if e is None else e[i], wref, att)
        return out
