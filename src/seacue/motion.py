"""The time series that flow between seacue's blocks.

One convention, kept everywhere: ``t`` has shape (n,) in seconds and strictly increases;
signals have shape (n, k) with time on axis 0, float64, SI units (m, s, rad, m/s^2, rad/s).

- :class:`VehicleMotion`: what a person at the reference point of a vehicle feels and sees:
  specific force and angular velocity in body FRD axes, and the attitude.
- :class:`PlatformPose`: a platform pose ``[x, y, z, roll, pitch, yaw]`` relative to neutral
  (heave positive down).

Both validate on construction (shapes, finite values, increasing time) and read and write CSV
files with a ``#`` header that names the units.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.errors import MotionDataError
from seacue.frames import G, body_rates_from_euler_rates, euler_to_matrix

__all__ = [
    "PlatformPose",
    "VehicleMotion",
    "as_signal",
    "as_time",
    "read_columns_csv",
    "write_columns_csv",
]


POSE_COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw")
MOTION_COLUMNS = (
    "f_x",
    "f_y",
    "f_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "roll",
    "pitch",
    "yaw",
)


def as_time(t: ArrayLike, name: str = "t") -> FloatArray:
    """Validate a time vector: shape (n,), n >= 1, finite, strictly increasing [s]."""
    a = np.array(t, dtype=np.float64)
    if a.ndim != 1 or a.size == 0:
        raise MotionDataError(f"{name} must have shape (n,) with n >= 1, got {a.shape}")
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise MotionDataError(f"{name} must be finite, got {a[i]} at index {i}")
    if a.size > 1:
        d = np.diff(a)
        if np.any(d <= 0.0):
            i = int(np.flatnonzero(d <= 0.0)[0])
            raise MotionDataError(
                f"{name} must strictly increase, got {a[i]} then {a[i + 1]} at index {i + 1}"
            )
    a.setflags(write=False)
    return a


def as_signal(x: ArrayLike, n: int, k: int, name: str) -> FloatArray:
    """Validate a signal: shape (n, k), finite."""
    a = np.array(x, dtype=np.float64)
    if a.shape != (n, k):
        raise MotionDataError(f"{name} must have shape ({n}, {k}), got {a.shape}")
    bad = ~np.isfinite(a)
    if np.any(bad):
        i, j = (int(v) for v in np.argwhere(bad)[0])
        raise MotionDataError(f"{name} must be finite, got {a[i, j]} at row {i}, column {j}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class VehicleMotion:
    """Motion felt at a vehicle's reference point (the bridge, the driver's head).

    Parameters
    ----------
    t : array_like, shape (n,)
        Time [s], strictly increasing.
    f_body : array_like, shape (n, 3)
        Specific force in body FRD axes [m/s^2]; ``(0, 0, -9.80665)`` at rest and level.
    omega_body : array_like, shape (n, 3)
        Angular velocity in body FRD axes [rad/s].
    euler : array_like, shape (n, 3)
        Attitude ``(roll, pitch, yaw)`` [rad], Euler ZYX, body to NED world.

    Raises
    ------
    MotionDataError
        On a wrong shape, a non-finite value or a time vector that does not increase.
    """

    t: FloatArray
    f_body: FloatArray
    omega_body: FloatArray
    euler: FloatArray

    def __post_init__(self) -> None:
        t = as_time(self.t)
        n = t.size
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "f_body", as_signal(self.f_body, n, 3, "f_body"))
        object.__setattr__(self, "omega_body", as_signal(self.omega_body, n, 3, "omega_body"))
        object.__setattr__(self, "euler", as_signal(self.euler, n, 3, "euler"))

    def __len__(self) -> int:
        return int(self.t.size)

    @property
    def dt(self) -> float:
        """Median sample interval [s] (``nan`` for a single sample)."""
        return float(np.median(np.diff(self.t))) if self.t.size > 1 else float("nan")

    @classmethod
    def at_rest(cls, t: ArrayLike, g: float = G) -> VehicleMotion:
        """A vehicle at rest and level for all of ``t``."""
        tt = as_time(t)
        n = tt.size
        f = np.zeros((n, 3))
        f[:, 2] = -g
        return cls(tt, f, np.zeros((n, 3)), np.zeros((n, 3)))

    def slice(self, start: int | None = None, stop: int | None = None) -> VehicleMotion:
        """Samples ``start:stop`` as a new :class:`VehicleMotion`."""
        s = slice(start, stop)
        return VehicleMotion(self.t[s], self.f_body[s], self.omega_body[s], self.euler[s])

    def columns(self) -> dict[str, FloatArray]:
        """The series as named columns (``t`` and :data:`MOTION_COLUMNS`)."""
        data = np.hstack([self.f_body, self.omega_body, self.euler])
        out = {"t": self.t}
        out.update({c: data[:, i] for i, c in enumerate(MOTION_COLUMNS)})
        return out

    def to_csv(self, path: str | Path) -> None:
        """Write a CSV with a ``#`` header naming the units."""
        write_columns_csv(
            path,
            self.columns(),
            header=[
                "seacue VehicleMotion v1",
                "t [s]; f_x f_y f_z: specific force, body FRD [m/s^2]; "
                "omega_x omega_y omega_z: angular velocity, body FRD [rad/s]; "
                "roll pitch yaw: Euler ZYX [rad]",
            ],
        )

    @classmethod
    def from_csv(cls, path: str | Path) -> VehicleMotion:
        """Read a CSV written by :meth:`to_csv` (or any CSV with the same column names)."""
        cols = read_columns_csv(path, ("t", *MOTION_COLUMNS))
        try:
            return cls(
                cols["t"],
                np.column_stack([cols[c] for c in MOTION_COLUMNS[0:3]]),
                np.column_stack([cols[c] for c in MOTION_COLUMNS[3:6]]),
                np.column_stack([cols[c] for c in MOTION_COLUMNS[6:9]]),
            )
        except MotionDataError as exc:
            raise MotionDataError(f"{path}: {exc}") from None


@dataclass(frozen=True)
class PlatformPose:
    """A platform pose series relative to the neutral pose.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time [s], strictly increasing.
    pose : array_like, shape (n, 6)
        ``[x, y, z, roll, pitch, yaw]``: surge, sway, heave [m] (heave positive down) of the
        platform frame origin in the base frame, relative to neutral, and Euler ZYX angles [rad].
    """

    t: FloatArray
    pose: FloatArray

    def __post_init__(self) -> None:
        t = as_time(self.t)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "pose", as_signal(self.pose, t.size, 6, "pose"))

    def __len__(self) -> int:
        return int(self.t.size)

    def felt_motion(
        self, head: tuple[float, float, float] = (0.0, 0.0, 0.0), g: float = G
    ) -> VehicleMotion:
        """What a person on the platform feels at ``head`` (platform frame FRD [m]).

        The base frame is taken as inertial (NED-aligned, gravity along +z). The position of
        the point, ``p + R(euler) head``, is differentiated twice numerically (second-order
        central differences, one-sided at the ends), the Euler angles once, giving

        .. math::
            f = R^T (\\ddot p_{head} - g), \\qquad \\omega = T^{-1}(\\beta) \\dot\\beta

        The time grid should be uniform and fine compared with the motion (errors scale with
        ``(omega dt)^2``).
        """
        if self.t.size < 3:
            raise MotionDataError("felt_motion needs at least 3 samples")
        euler = self.pose[:, 3:6]
        rot = euler_to_matrix(euler)
        p = self.pose[:, 0:3] + rot @ np.asarray(head, dtype=np.float64)
        vel = np.gradient(p, self.t, axis=0, edge_order=2)
        acc = np.gradient(vel, self.t, axis=0, edge_order=2)
        f = np.einsum("nji,nj->ni", rot, acc - np.array([0.0, 0.0, g]))
        euler_dot = np.gradient(euler, self.t, axis=0, edge_order=2)
        omega = body_rates_from_euler_rates(euler, euler_dot)
        return VehicleMotion(self.t, f, omega, euler)

    def to_csv(self, path: str | Path) -> None:
        """Write a CSV with a ``#`` header naming the units."""
        cols = {"t": self.t}
        cols.update({c: self.pose[:, i] for i, c in enumerate(POSE_COLUMNS)})
        write_columns_csv(
            path,
            cols,
            header=["seacue PlatformPose v1", "t [s]; x y z [m] (z down); roll pitch yaw [rad]"],
        )

    @classmethod
    def from_csv(cls, path: str | Path) -> PlatformPose:
        """Read a CSV written by :meth:`to_csv`."""
        cols = read_columns_csv(path, ("t", *POSE_COLUMNS))
        try:
            return cls(cols["t"], np.column_stack([cols[c] for c in POSE_COLUMNS]))
        except MotionDataError as exc:
            raise MotionDataError(f"{path}: {exc}") from None


# --- CSV helpers ----------------------------------------------------------------------------


def write_columns_csv(
    path: str | Path, columns: Mapping[str, ArrayLike], header: Sequence[str] = ()
) -> None:
    """Write equal-length columns as CSV, preceded by ``# `` comment lines.

    Values are written with ``repr`` precision (17 significant digits) so that a round trip is
    exact.
    """
    names = list(columns)
    arrays = [np.asarray(columns[c], dtype=np.float64).reshape(-1) for c in names]
    n = {a.size for a in arrays}
    if len(n) > 1:
        raise MotionDataError(f"columns must have equal lengths, got {sorted(n)}")
    buf = io.StringIO()
    for line in header:
        buf.write(f"# {line}\n")
    buf.write(",".join(names) + "\n")
    if arrays:
        np.savetxt(buf, np.column_stack(arrays), delimiter=",", fmt="%.17g")
    Path(path).write_text(buf.getvalue(), encoding="utf-8")


def read_columns_csv(path: str | Path, required: Sequence[str] = ()) -> dict[str, FloatArray]:
    """Read a numeric CSV with a header row (after optional ``#`` lines) into named columns.

    Raises
    ------
    MotionDataError
        Naming the file, and the missing column or the line and column of a bad value.
    FileNotFoundError
        If ``path`` does not exist.
    """
    p = Path(path)
    lines = p.read_text(encoding="utf-8-sig").splitlines()
    start = 0
    while start < len(lines) and (lines[start].startswith("#") or not lines[start].strip()):
        start += 1
    if start == len(lines):
        raise MotionDataError(f"{p}: no header row found")
    names = [c.strip() for c in next(csv.reader([lines[start]]))]
    missing = [c for c in required if c not in names]
    if missing:
        raise MotionDataError(
            f"{p}: missing column(s) {', '.join(missing)}; found {', '.join(names)}"
        )
    rows: list[list[float]] = []
    for lineno, line in enumerate(lines[start + 1 :], start=start + 2):
        if not line.strip() or line.startswith("#"):
            continue
        cells = line.split(",")
        if len(cells) != len(names):
            raise MotionDataError(
                f"{p}, line {lineno}: expected {len(names)} values, got {len(cells)}"
            )
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            bad = next(i for i, c in enumerate(cells) if not _is_float(c))
            raise MotionDataError(
                f"{p}, line {lineno}, column {names[bad]!r}: not a number: {cells[bad]!r}"
            ) from None
    data = np.array(rows, dtype=np.float64).reshape(-1, len(names))
    return {c: data[:, i] for i, c in enumerate(names)}


def _is_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True
