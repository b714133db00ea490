"""The prediction model of the model-predictive washout, and its condensed form.

The model (continuous time, linear, small angles) has 27 states and 6 inputs:

- the platform, per translational axis ``(x, v)`` with ``x' = v``, ``v' = a``, and per
  rotational axis ``(beta, omega)`` with ``beta' = omega``, ``omega' = alpha``: the input is
  ``u = (a_x, a_y, a_z, alpha_roll, alpha_pitch, alpha_yaw)`` [m/s^2, rad/s^2], held over each
  prediction interval (zero-order hold);
- the rider's otoliths (two states per axis) driven by the specific-force deviation felt at the
  head point ``h`` (platform frame FRD [m]), to first order in the angles (FRD, gravity ``g``
  along +z of the world):

  .. math::
      \\Delta f = a + \\alpha \\times h + g\\,(\\theta, -\\phi, 0)

  (the tilt's share of gravity as :func:`seacue.cueing.classical.gravity_specific_force`; the
  centripetal term ``omega x (omega x h)`` is second order and left out);
- the rider's semicircular canals (three states per axis) driven by the platform's angular
  velocity, equal to its Euler rates to first order.

The vestibular models are those of :mod:`seacue.vestibular.models` (Reid & Nahon 1985), in
controllable canonical form (as in :mod:`seacue.cueing.optimal`); the outputs are the perceived
signals in stimulus units (the otolith's divided by its gain ``K``), ``y = (f_x, f_y, f_z,
p, q, r)``. The vehicle's reference is the same vestibular models driven by the vehicle's
specific-force deviation ``f - (0, 0, -g)`` and angular velocity (9 states, 6 inputs).

Discretisation is exact for piecewise-constant inputs (the matrix exponential of the augmented
matrix ``[[A, B], [0, 0]]``, Van Loan's form). The horizon has ``N`` intervals: the first of
one sample ``dt`` (the input applied now), the others of ``step_s`` each. Stacking the node
states ``X = (x_1 ... x_N)`` gives the condensed prediction ``X = S x_0 + T U`` with ``U = (u_0
... u_{N-1})``, from which :class:`CondensedModel` forms the outputs it needs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from seacue.arrays import FloatArray
from seacue.cueing.optimal import _sensor
from seacue.frames import G
from seacue.vestibular.models import CanalModel, OtolithModel

__all__ = [
    "N_INPUTS",
    "N_STATES",
    "CondensedModel",
    "discretise",
    "platform_model",
    "vehicle_model",
]

#: Platform states: x, y, z, vx, vy, vz, roll, pitch, yaw, roll rate, pitch rate, yaw rate.
N_PLATFORM = 12
#: Vestibular states: three otoliths of two states, three canals of three.
N_VESTIBULAR = 15
N_STATES = N_PLATFORM + N_VESTIBULAR
N_INPUTS = 6
#: Indices into the platform states.
POSE = np.array([0, 1, 2, 6, 7, 8])
VELOCITY = np.array([3, 4, 5, 9, 10, 11])


def _vestibular_blocks() -> tuple[FloatArray, FloatArray, FloatArray]:
    """Block-diagonal ``(A, B, C)`` of the six vestibular channels (3 otoliths, 3 canals):
    15 states, 6 stimulus inputs, 6 perceived outputs (stimulus units)."""
    oto, can = OtolithModel(), CanalModel()
    blocks = [_sensor(oto.filters[i], float(oto.scale[i])) for i in range(3)]
    blocks += [_sensor(can.filters[i], 1.0) for i in range(3)]
    n = sum(b[0].shape[0] for b in blocks)
    a = np.zeros((n, n))
    b = np.zeros((n, 6))
    c = np.zeros((6, n))
    o = 0
    for j, (aj, bj, cj) in enumerate(blocks):
        m = aj.shape[0]
        a[o : o + m, o : o + m] = aj
        b[o : o + m, j] = bj
        c[j, o : o + m] = cj
        o += m
    return a, b, c


def vehicle_model() -> tuple[FloatArray, FloatArray, FloatArray]:
    """The vehicle's vestibular reference ``(A, B, C)``: inputs ``(f - f_rest, omega)``,
    outputs the perceived ``(f_x, f_y, f_z, p, q, r)``."""
    return _vestibular_blocks()


def platform_model(
    head_m: tuple[float, float, float] = (0.0, 0.0, -1.0),
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The platform's prediction model ``(A, B, C)`` of the module notes (27 states, 6 inputs,
    the 6 perceived outputs)."""
    av, bv, cv = _vestibular_blocks()
    n = N_STATES
    a = np.zeros((n, n))
    b = np.zeros((n, N_INPUTS))
    for i in range(6):
        a[POSE[i], VELOCITY[i]] = 1.0  # pose' = velocity
        b[VELOCITY[i], i] = 1.0  # velocity' = input
    # The stimuli as a linear map of (states, inputs): s = Ms x_p + Mu u.
    ms = np.zeros((6, N_PLATFORM))
    mu = np.zeros((6, N_INPUTS))
    mu[0:3, 0:3] = np.eye(3)  # a
    ms[0, 7] = G  # + g theta
    ms[1, 6] = -G  # - g phi
    hx, hy, hz = head_m
    # alpha x h = (ay hz - az hy, az hx - ax hz, ax hy - ay hx)
    mu[0, 4], mu[0, 5] = hz, -hy
    mu[1, 5], mu[1, 3] = hx, -hz
    mu[2, 3], mu[2, 4] = hy, -hx
    ms[3:6, 9:12] = np.eye(3)  # canal stimulus: the angular velocity
    v = slice(N_PLATFORM, n)
    a[v, v] = av
    a[v, :N_PLATFORM] = bv @ ms
    b[v, :] = bv @ mu
    c = np.zeros((6, n))
    c[:, v] = cv
    return a, b, c


def discretise(a: FloatArray, b: FloatArray, h: float) -> tuple[FloatArray, FloatArray]:
    """Exact zero-order-hold discretisation over ``h`` [s]: ``(e^{A h}, int_0^h e^{A s} ds B)``."""
    n, m = b.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n] = a * h
    big[:n, n:] = b * h
    e = expm(big)
    return e[:n, :n], e[:n, n:]


@dataclass(frozen=True)
class CondensedModel:
    """The condensed prediction over ``N`` intervals ``h`` (module notes).

    Attributes
    ----------
    h : (N,) interval lengths [s]; ``t`` (N,) node times after now [s]
    s, t_u : ``X = s x_0 + t_u U`` (27 N x 27, 27 N x 6 N)
    a1, b1 : the first interval's discrete model (the step applied now)
    ref_a, ref_b : per interval, the vehicle reference's discrete model
    ref_c : its output matrix
    """

    h: FloatArray
    times: FloatArray
    s: FloatArray
    t_u: FloatArray
    a1: FloatArray
    b1: FloatArray
    c: FloatArray
    ref_a: tuple[FloatArray, ...]
    ref_b: tuple[FloatArray, ...]
    ref_c: FloatArray

    @classmethod
    def build(
        cls, dt: float, step_s: float, n: int, head_m: tuple[float, float, float]
    ) -> CondensedModel:
        """The condensed model for a first interval ``dt`` and ``n - 1`` of ``step_s`` [s]."""
        a, b, c = platform_model(head_m)
        av, bv, cv = vehicle_model()
        h = np.array([dt] + [step_s] * (n - 1))
        disc = {dt: discretise(a, b, dt), step_s: discretise(a, b, step_s)}
        vdisc = {dt: discretise(av, bv, dt), step_s: discretise(av, bv, step_s)}
        ns, nu = N_STATES, N_INPUTS
        s = np.zeros((ns * n, ns))
        t_u = np.zeros((ns * n, nu * n))
        phi = np.eye(ns)
        for k in range(n):
            ak, bk = disc[float(h[k])]
            rows = slice(ns * k, ns * (k + 1))
            if k > 0:
                prev = slice(ns * (k - 1), ns * k)
                t_u[rows, : nu * k] = ak @ t_u[prev, : nu * k]
            t_u[rows, nu * k : nu * (k + 1)] = bk
            phi = ak @ phi
            s[rows] = phi
        ref_a = tuple(vdisc[float(x)][0] for x in h)
        ref_b = tuple(vdisc[float(x)][1] for x in h)
        a1, b1 = disc[dt]
        return cls(h, np.cumsum(h), s, t_u, a1, b1, c, ref_a, ref_b, cv)

    @property
    def n(self) -> int:
        """Number of intervals."""
        return int(self.h.size)

    def rows(self, index: FloatArray | list[int], out: FloatArray | None = None) -> FloatArray:
        """Selection matrix (per node) picking state components ``index`` (or ``out @ x``):
        returns ``(len * N, 27 N)`` block diagonal."""
        sel = np.zeros((len(index), N_STATES))
        if out is None:
            sel[np.arange(len(index)), np.asarray(index)] = 1.0
        else:
            sel = out
        return np.asarray(np.kron(np.eye(self.n), sel), dtype=np.float64)

    def reference(self, z0: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The vehicle's perceived signals at the nodes (N, 6) from its vestibular state
        ``z0`` (15,) and the inputs ``w`` (N, 6) held over each interval; also the states."""
        out = np.empty((self.n, 6))
        z = z0
        for k in range(self.n):
            z = self.ref_a[k] @ z + self.ref_b[k] @ w[k]
            out[k] = self.ref_c @ z
        return out, z
