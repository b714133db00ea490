"""Small discrete linear filters for the washout: designed in continuous time, run in numpy.

A :class:`ContinuousFilter` is a SISO transfer function held as zeros, poles and gain (the
washout's filters are products of first- and second-order factors whose roots are known in
closed form). :class:`FilterBank` discretises one such filter per channel with the Tustin
(bilinear) transform and runs them side by side:

- :meth:`FilterBank.step` advances one sample with a block-diagonal state-space model
  (two small matrix-vector products, no allocation of large objects);
- :meth:`FilterBank.run` filters a whole series from the reset state with
  :func:`scipy.signal.sosfilt` (second-order sections).

Both realise the same cascade of second-order sections (direct form II transposed), so a loop of
``step`` equals ``run`` to round-off.

Why zeros and poles instead of ``control.c2d`` on a polynomial transfer function: the Tustin map
is applied to each root (``z = (1 + s dt/2) / (1 - s dt/2)``), which is exact, while the
polynomial route must find the roots of a discrete denominator whose poles crowd near
``z = 1`` at high sample rates (a 0.125 rad/s break at 500 Hz puts a pole at 0.99975), where
root finding loses digits. The result is the same transfer function as
``control.c2d(sys, dt, method="tustin")``; a test checks the two frequency responses agree.

References
----------
A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*, 3rd ed., 2010, sec. 7.1
(bilinear transform) and 6.3-6.5 (cascade, transposed direct forms).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from seacue.arrays import FloatArray
from seacue.errors import SeacueError

__all__ = [
    "ContinuousFilter",
    "FilterBank",
    "first_order_highpass",
    "second_order_highpass",
    "second_order_lowpass",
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
        """The filter as a python-control transfer function."""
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
        z, p, k = scipy.signal.bilinear_zpk(
            np.array(self.zeros, dtype=complex),
            np.array(self.poles, dtype=complex),
            self.gain,
            fs=1.0 / dt,
        )
        return scipy.signal.zpk2sos(z, p, k, pairing="nearest")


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
        out = np.empty_like(uu)
        for j, s in enumerate(self.sos):
            out[:, j] = scipy.signal.sosfilt(s, uu[:, j])
        return out

    def transfer_functions(self) -> list[control.TransferFunction]:
        """The continuous transfer functions of the channels (python-control objects)."""
        return [f.tf() for f in self.filters]
