"""Small discrete linear filters for the washout: designed in continuous time, run in numpy.

A :class:`ContinuousFilter` is a SISO transfer function held as zeros, poles and gain (the
washout's filters are products of first- and second-order factors whose roots are known in
closed form). :class:`FilterBank` discretises one such filter per channel with the Tustin
(bilinear) transform and runs them side by side:

- :meth:`FilterBank.step` advances one sample with a block-diagonal state-space model
  (two small matrix-vector products, no allocation of large objects);
- :meth:`FilterBank.run` filters a whole series from the reset state with
  :func:`scipy.signal.sosfilt` (second-order sections; imported there, for offline use).

Both realise the same cascade of second-order sections (direct form II transposed), so a loop of
``step`` equals ``run`` to round-off.

Why zeros and poles instead of ``control.c2d`` on a polynomial transfer function: the Tustin map
is applied to each root (``z = (1 + s dt/2) / (1 - s dt/2)``), which is exact, while the
polynomial route must find the roots of a discrete denominator whose poles crowd near
``z = 1`` at high sample rates (a 0.125 rad/s break at 500 Hz puts a pole at 0.99975), where
root finding loses digits. The result is the same transfer function as
``control.c2d(sys, dt, method="tustin")``; a test checks the two agree.

The discretisation and the pairing into sections are plain numpy (:func:`tustin_zpk`,
:func:`zpk_to_sos`: the rules of :func:`scipy.signal.bilinear_zpk` and of
:func:`scipy.signal.zpk2sos` with ``pairing="nearest"``, and a test checks the sections equal
scipy's), so building a filter bank imports neither python-control nor :mod:`scipy.signal`.
Those take seconds to import and are design-time tools here: python-control is imported only
by :meth:`ContinuousFilter.tf` and :meth:`FilterBank.transfer_functions`.

References
----------
A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*, 3rd ed., 2010, sec. 7.1
(bilinear transform) and 6.3-6.5 (cascade, transposed direct forms).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seacue.arrays import FloatArray
from seacue.errors import SeacueError

if TYPE_CHECKING:
    import control

__all__ = [
    "ContinuousFilter",
    "FilterBank",
    "first_order_highpass",
    "second_order_highpass",
    "second_order_lowpass",
    "tustin_zpk",
    "zpk_to_sos",
]


@dataclass(frozen=True)
class ContinuousFilter:
    """A continuous SISO filter ``k prod(s - z_i) / prod(s - p_i)``.

    Parameters
    ----------
    zeros, poles : sequence of complex
        Roots [rad/s]; complex roots must come in conjugate pairs. Poles must be stable
        (real part < 0).
    gain : float
        The leading coefficient ``k``.
    """

    zeros: tuple[complex, ...]
    poles: tuple[complex, ...]
    gain: float

    def __post_init__(self) -> None:
        if len(self.zeros) > len(self.poles):
            raise SeacueError("a filter must be proper (no more zeros than poles)")
        if any(p.real >= 0.0 for p in self.poles):
            raise SeacueError(f"filter poles must be stable, got {self.poles}")

    def __mul__(self, other: ContinuousFilter) -> ContinuousFilter:
        return ContinuousFilter(
            self.zeros + other.zeros, self.poles + other.poles, self.gain * other.gain
        )

    def divide_by_s(self, times: int = 1) -> ContinuousFilter:
        """This filter times ``1/s^times``, cancelling zeros at the origin (must exist)."""
        zeros = list(self.zeros)
        for _ in range(times):
            i = next((j for j, z in enumerate(zeros) if z == 0), None)
            if i is None:
                raise SeacueError("cannot divide by s: no zero at the origin left to cancel")
            zeros.pop(i)
        return ContinuousFilter(tuple(zeros), self.poles, self.gain)

    def tf(self) -> control.TransferFunction:
        """The filter as a python-control transfer function (design and analysis only; imports
        python-control)."""
        import control

        num = np.real_if_close(self.gain * np.poly(np.array(self.zeros, dtype=complex)))
        den = np.real_if_close(np.poly(np.array(self.poles, dtype=complex)))
        return control.tf(np.real(num).tolist(), np.real(den).tolist())

    def frequency_response(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``H(j omega)`` for ``omega`` [rad/s]."""
        s = 1j * np.asarray(omega, dtype=np.float64)
        h = np.full(s.shape, complex(self.gain))
        for z in self.zeros:
            h = h * (s - z)
        for p in self.poles:
            h = h / (s - p)
        return h

    def sos(self, dt: float) -> FloatArray:
        """Second-order sections of the Tustin discretisation at sample time ``dt`` [s]."""
        if not (math.isfinite(dt) and dt > 0.0):
            raise SeacueError(f"dt must be a finite sample time > 0 s, got {dt}")
        return zpk_to_sos(*tustin_zpk(self.zeros, self.poles, self.gain, dt))


def tustin_zpk(
    zeros: Sequence[complex], poles: Sequence[complex], gain: float, dt: float
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], float]:
    """Tustin (bilinear) discretisation of ``k prod(s - z_i) / prod(s - p_i)``, no prewarping.

    Each root maps by ``z = (2/dt + s) / (2/dt - s)``, the ``len(poles) - len(zeros)`` zeros
    at infinity map to ``z = -1`` and the gain becomes ``k prod(2/dt - z_i) / prod(2/dt - p_i)``,
    so that ``H_d(z) = H_c(s)`` with ``s = (2/dt)(z - 1)/(z + 1)``.

    Parameters
    ----------
    zeros, poles : sequence of complex
        Continuous roots [rad/s] (proper: no more zeros than poles).
    gain : float
        Continuous leading coefficient.
    dt : float
        Sample time [s].

    Returns
    -------
    (ndarray, ndarray, float)
        Discrete zeros and poles (as many of each as continuous poles) and the gain.
    """
    c = 2.0 / dt
    z = np.asarray(zeros, dtype=np.complex128).reshape(-1)
    p = np.asarray(poles, dtype=np.complex128).reshape(-1)
    if z.size > p.size:
        raise SeacueError("a filter must be proper (no more zeros than poles)")
    zd = np.concatenate([(c + z) / (c - z), -np.ones(p.size - z.size, dtype=np.complex128)])
    pd = (c + p) / (c - p)
    k = float(gain) * float(np.real(np.prod(c - z) / np.prod(c - p)))
    return zd, pd, k


def _conjugate_split(r: NDArray[np.complex128]) -> list[complex]:
    """The roots with each conjugate pair as one root of positive imaginary part (the average
    of the two, so the pair is exact), then the real roots with imaginary part 0.

    A root is real when ``|imag| <= 100 eps |root|``."""
    tol = 100.0 * float(np.finfo(np.float64).eps)
    real = [complex(v.real) for v in r if abs(v.imag) <= tol * abs(v)]
    upper = sorted((v for v in r if v.imag > tol * abs(v)), key=lambda v: (v.real, v.imag))
    lower = sorted(
        (v.conjugate() for v in r if v.imag < -tol * abs(v)), key=lambda v: (v.real, v.imag)
    )
    if len(upper) != len(lower) or any(
        abs(a - b) > tol * abs(b) for a, b in zip(upper, lower, strict=True)
    ):
        raise SeacueError(f"complex roots must come in conjugate pairs, got {r}")
    return [complex((a + b) / 2) for a, b in zip(upper, lower, strict=True)] + sorted(
        real, key=lambda v: v.real
    )


def _section(zeros: Sequence[complex], poles: Sequence[complex]) -> FloatArray:
    """``[b0, b1, b2, 1, a1, a2]`` of one section with up to two zeros and two poles."""
    out = np.zeros(6)
    b = np.real(np.poly(np.asarray(zeros, dtype=np.complex128)))
    a = np.real(np.poly(np.asarray(poles, dtype=np.complex128)))
    out[3 - b.size : 3] = b
    out[6 - a.size : 6] = a
    return out


def zpk_to_sos(zeros: ArrayLike, poles: ArrayLike, gain: float) -> FloatArray:
    """Second-order sections ``(n, 6)`` of a discrete filter, rows ``[b0, b1, b2, 1, a1, a2]``.

    The pairing of :func:`scipy.signal.zpk2sos` with ``pairing="nearest"``: an odd count gets
    a pole and a zero at 0; from the last section to the first, the remaining pole closest to
    the unit circle takes its conjugate (a real one: the next real pole closest to the
    circle) and the zero nearest to it with its conjugate (a real one: the next nearest real
    zero); the gain goes into the first section. The sections nearest to instability so run
    last (Oppenheim & Schafer, sec. 6.9, on section ordering and round-off).

    Parameters
    ----------
    zeros, poles : array_like of complex
        Discrete roots; complex ones in conjugate pairs.
    gain : float
        Discrete gain.
    """
    z = np.asarray(zeros, dtype=np.complex128).reshape(-1)
    p = np.asarray(poles, dtype=np.complex128).reshape(-1)
    if z.size == 0 and p.size == 0:
        return np.array([[float(gain), 0.0, 0.0, 1.0, 0.0, 0.0]])
    n = max(z.size, p.size)
    n += n % 2
    zs = _conjugate_split(np.concatenate([z, np.zeros(n - z.size, dtype=np.complex128)]))
    ps = _conjugate_split(np.concatenate([p, np.zeros(n - p.size, dtype=np.complex128)]))

    def worst(cands: list[complex]) -> int:
        return int(np.argmin([abs(1.0 - abs(v)) for v in cands]))

    def nearest(to: complex, real_only: bool) -> int:
        for i in np.argsort([abs(v - to) for v in zs]):
            if not real_only or zs[int(i)].imag == 0.0:
                return int(i)
        raise SeacueError("no real zero left to pair")  # not reached: real roots are even

    sos = np.zeros((n // 2, 6))
    for si in range(n // 2 - 1, -1, -1):
        p1 = ps.pop(worst(ps))
        if p1.imag == 0.0:
            reals = [i for i, v in enumerate(ps) if v.imag == 0.0]
            p2 = ps.pop(reals[worst([ps[i] for i in reals])])
        else:
            p2 = p1.conjugate()
        if not zs:
            sos[si] = _section([], [p1, p2])
            continue
        z1 = zs.pop(nearest(p1, False))
        if z1.imag != 0.0:
            sos[si] = _section([z1, z1.conjugate()], [p1, p2])
        elif zs:
            sos[si] = _section([z1, zs.pop(nearest(p1, True))], [p1, p2])
        else:
            sos[si] = _section([z1], [p1, p2])
    sos[0, :3] *= gain
    return sos


def _quadratic_roots(wn: float, zeta: float) -> tuple[complex, complex]:
    """Roots of ``s^2 + 2 zeta wn s + wn^2``."""
    if not (math.isfinite(wn) and wn > 0.0 and math.isfinite(zeta) and zeta > 0.0):
        raise SeacueError(f"need wn > 0 and zeta > 0, got wn={wn}, zeta={zeta}")
    d = complex(zeta * zeta - 1.0) ** 0.5
    return (complex(-zeta * wn + wn * d), complex(-zeta * wn - wn * d))


def second_order_highpass(wn: float, zeta: float) -> ContinuousFilter:
    """``s^2 / (s^2 + 2 zeta wn s + wn^2)`` with ``wn`` [rad/s]."""
    return ContinuousFilter((0j, 0j), _quadratic_roots(wn, zeta), 1.0)


def second_order_lowpass(wn: float, zeta: float) -> ContinuousFilter:
    """``wn^2 / (s^2 + 2 zeta wn s + wn^2)`` with ``wn`` [rad/s] (unit DC gain)."""
    return ContinuousFilter((), _quadratic_roots(wn, zeta), wn * wn)


def first_order_highpass(wb: float) -> ContinuousFilter:
    """``s / (s + wb)`` with ``wb`` [rad/s]."""
    if not (math.isfinite(wb) and wb > 0.0):
        raise SeacueError(f"need wb > 0, got {wb}")
    return ContinuousFilter((0j,), (complex(-wb),), 1.0)


def _sos_to_ss(sos: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """State-space model of a cascade of DF2T second-order sections (state: 2 per section)."""
    a = np.zeros((0, 0))
    b = np.zeros((0, 1))
    c = np.zeros((1, 0))
    d = 1.0
    for b0, b1, b2, _a0, a1, a2 in sos:
        # One DF2T section: y = b0 x + z0; z0' = (b1 - a1 b0) x - a1 z0 + z1;
        # z1' = (b2 - a2 b0) x - a2 z0.
        sa = np.array([[-a1, 1.0], [-a2, 0.0]])
        sb = np.array([[b1 - a1 * b0], [b2 - a2 * b0]])
        sc = np.array([[1.0, 0.0]])
        sd = b0
        # Series connection: previous (a, b, c, d) feeds this section.
        n = a.shape[0]
        a = np.block([[a, np.zeros((n, 2))], [sb @ c, sa]])
        b = np.vstack([b, sb * d])
        c = np.hstack([sd * c, sc])
        d = sd * d
    return a, b, c, d


class FilterBank:
    """Independent discrete filters, one per channel, with ``step`` / ``run`` / ``reset``.

    Parameters
    ----------
    filters : sequence of ContinuousFilter
        One continuous filter per channel.
    dt : float
        Sample time [s].
    """

    def __init__(self, filters: Sequence[ContinuousFilter], dt: float) -> None:
        if not filters:
            raise SeacueError("a filter bank needs at least one channel")
        self.filters = tuple(filters)
        self.dt = float(dt)
        self.sos = [f.sos(self.dt) for f in self.filters]
        blocks = [_sos_to_ss(s) for s in self.sos]
        sizes = [blk[0].shape[0] for blk in blocks]
        n, k = sum(sizes), len(blocks)
        self._a = np.zeros((n, n))
        self._b = np.zeros((n, k))
        self._c = np.zeros((k, n))
        self._d = np.zeros((k, k))
        i = 0
        for j, (a, b, c, d) in enumerate(blocks):
            m = a.shape[0]
            self._a[i : i + m, i : i + m] = a
            self._b[i : i + m, j] = b[:, 0]
            self._c[j, i : i + m] = c[0]
            self._d[j, j] = d
            i += m
        # One matrix for the step: [x'; y] = [[A, B], [C, D]] [x; u], with x and u kept in one
        # preallocated vector (one matrix-vector product per sample).
        self._n = n
        self._m = np.block([[self._a, self._b], [self._c, self._d]])
        self._xu = np.zeros(n + k)

    @property
    def _x(self) -> FloatArray:
        return self._xu[: self._n]

    @property
    def channels(self) -> int:
        """Number of channels."""
        return len(self.filters)

    @property
    def step_matrix(self) -> FloatArray:
        """``[[A, B], [C, D]]`` of the discrete step, ``[x'; y] = M [x; u]`` (a copy)."""
        return self._m.copy()

    def reset(self) -> None:
        """Zero the state."""
        self._xu[:] = 0.0

    def get_state(self) -> FloatArray:
        """A copy of the internal state vector."""
        return self._x.copy()

    def set_state(self, x: ArrayLike) -> None:
        """Restore a state taken with :meth:`get_state`."""
        self._xu[: self._n] = np.asarray(x, dtype=np.float64).reshape(self._n)

    def step(self, u: ArrayLike) -> FloatArray:
        """Filter one sample ``u`` (k,); returns the outputs (k,)."""
        n = self._n
        self._xu[n:] = u
        out = self._m @ self._xu
        self._xu[:n] = out[:n]
        return out[n:]

    def run(self, u: ArrayLike) -> FloatArray:
        """Filter a series ``u`` (n, k) from the reset state (the step state is untouched)."""
        uu = np.asarray(u, dtype=np.float64)
        if uu.ndim != 2 or uu.shape[1] != self.channels:
            raise SeacueError(f"u must have shape (n, {self.channels}), got {uu.shape}")
        import scipy.signal  # offline path (scipy.signal takes about a second to import)

        out = np.empty_like(uu)
        for j, s in enumerate(self.sos):
            out[:, j] = scipy.signal.sosfilt(s, uu[:, j])
        return out

    def transfer_functions(self) -> list[control.TransferFunction]:
        """The continuous transfer functions of the channels (python-control objects; imports
        python-control)."""
        return [f.tf() for f in self.filters]
