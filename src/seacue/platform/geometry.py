"""Stewart-platform (6-UPS) geometry.

Frames (FRD, right-handed): the base frame has its origin at the centroid of the base joints,
z down; the platform frame has its origin at the centroid of the upper joints at the neutral
(home) pose, which lies ``home_height`` above the base origin, i.e. at ``(0, 0, -home_height)``
in base coordinates. Actuator ``i`` joins base joint ``b_i`` to platform joint ``p_i``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from seacue.arrays import FloatArray
from seacue.config import check_fields, get_floats, load_toml, read_table, spec
from seacue.errors import ConfigError, KinematicsError

__all__ = ["RigTable", "StewartGeometry", "joint_circle"]


def joint_circle(radius: float, angles_deg: ArrayLike) -> FloatArray:
    """Joints on a horizontal circle: ``(r cos a, r sin a, 0)`` for each angle [deg]; (k, 3)."""
    a = np.radians(np.asarray(angles_deg, dtype=np.float64))
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)])


def _joints(name: str, value: ArrayLike) -> FloatArray:
    a = np.array(value, dtype=np.float64)
    if a.shape != (6, 3):
        raise KinematicsError(f"{name} must have shape (6, 3) (six joints, x y z), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise KinematicsError(f"{name} must be finite")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class StewartGeometry:
    """Geometry and actuator limits of a 6-DOF Stewart platform.

    Parameters
    ----------
    base_joints : array_like, shape (6, 3)
        Lower joint centres ``b_i`` in the base frame (FRD) [m].
    platform_joints : array_like, shape (6, 3)
        Upper joint centres ``p_i`` in the platform frame (FRD) [m].
    home_height : float
        Vertical distance from the base frame origin up to the platform frame origin at the
        neutral pose [m], > 0.
    stroke : (float, float)
        Allowed joint-to-joint actuator lengths ``(l_min, l_max)`` [m].
    max_velocity : float
        Actuator speed limit [m/s].
    max_acceleration : float
        Actuator acceleration limit [m/s^2].
    park_margin : float
        The park (rest) length is ``l_min + park_margin`` [m].

    Raises
    ------
    KinematicsError
        On a wrong shape, an empty or inverted stroke, or a neutral pose outside the stroke.
    """

    base_joints: FloatArray
    platform_joints: FloatArray
    home_height: float
    stroke: tuple[float, float]
    max_velocity: float = 0.4
    max_acceleration: float = 4.0
    park_margin: float = 0.01
    _home_lengths: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "base_joints", _joints("base_joints", self.base_joints))
        object.__setattr__(
            self, "platform_joints", _joints("platform_joints", self.platform_joints)
        )
        h = float(self.home_height)
        if not (math.isfinite(h) and h > 0.0):
            raise KinematicsError(f"home_height must be > 0 m, got {self.home_height}")
        object.__setattr__(self, "home_height", h)
        try:
            lo, hi = (float(v) for v in self.stroke)
        except (TypeError, ValueError):
            raise KinematicsError(
                f"stroke must be (l_min, l_max) in m, got {self.stroke}"
            ) from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
            raise KinematicsError(f"stroke must satisfy 0 < l_min < l_max, got ({lo}, {hi})")
        object.__setattr__(self, "stroke", (lo, hi))
        for name in ("max_velocity", "max_acceleration"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v > 0.0):
                raise KinematicsError(f"{name} must be > 0, got {v}")
            object.__setattr__(self, name, v)
        pm = float(self.park_margin)
        if not (0.0 <= pm < hi - lo):
            raise KinematicsError(f"park_margin must be in [0, {hi - lo}) m, got {pm}")
        object.__setattr__(self, "park_margin", pm)
        home = np.linalg.norm(
            np.array([0.0, 0.0, -h]) + self.platform_joints - self.base_joints, axis=1
        )
        if np.any(home <= lo) or np.any(home >= hi):
            raise KinematicsError(
                f"neutral pose is outside the stroke: home lengths {np.round(home, 4).tolist()} m,"
                f" stroke ({lo}, {hi}) m"
            )
        home.setflags(write=False)
        object.__setattr__(self, "_home_lengths", home)

    @property
    def home_lengths(self) -> FloatArray:
        """Actuator lengths at the neutral pose [m], (6,)."""
        return self._home_lengths

    @property
    def park_lengths(self) -> FloatArray:
        """Actuator lengths at rest on the lower stops [m], (6,)."""
        return np.full(6, self.stroke[0] + self.park_margin)

    @classmethod
    def from_radii(
        cls,
        base_radius: float,
        platform_radius: float,
        base_half_angle_deg: float,
        platform_half_angle_deg: float,
        home_height: float,
        stroke: tuple[float, float],
        **limits: float,
    ) -> StewartGeometry:
        """The usual symmetric rig: joint pairs on two circles.

        Base joint pairs are centred at 0, 120 and 240 deg (from the x axis toward starboard),
        platform pairs at 60, 180 and 300 deg; ``*_half_angle_deg`` is half the angle between
        the two joints of a pair. Actuator ``i`` joins neighbouring base and platform joints,
        so the legs zig-zag around the rig.
        """
        hb, hp = base_half_angle_deg, platform_half_angle_deg
        b_ang = [hb, 120 - hb, 120 + hb, 240 - hb, 240 + hb, 360 - hb]
        p_ang = [60 - hp, 60 + hp, 180 - hp, 180 + hp, 300 - hp, 300 + hp]
        return cls(
            joint_circle(base_radius, b_ang),
            joint_circle(platform_radius, p_ang),
            home_height,
            stroke,
            **limits,
        )

    @classmethod
    def default(cls) -> StewartGeometry:
        """seacue's documented default: a mid-size rig for one or two people.

        Base joints on a 0.90 m radius in pairs 20 deg apart, platform joints on a 0.60 m
        radius in pairs 24 deg apart, neutral 0.90 m above the base joints (actuators
        1.0625 m joint to joint), stroke 0.86-1.26 m (0.40 m), actuator speed 0.4 m/s and
        acceleration 4 m/s^2. The neutral lengths sit 0.20 m above the lower stops.
        """
        return RigTable().geometry()

    @classmethod
    def from_dict(cls, table: dict[str, Any], where: str = "rig") -> StewartGeometry:
        """Build from a TOML table: explicit joints, or the radii parametrisation.

        Keys: those of :class:`RigTable` (``home_height`` [m], ``stroke`` = [l_min, l_max]
        [m], ``max_velocity`` [m/s], ``max_acceleration`` [m/s^2], ``park_margin`` [m],
        ``base_radius``, ``platform_radius`` [m], ``base_half_angle_deg``,
        ``platform_half_angle_deg`` [deg], see :meth:`from_radii`), or instead of the radii
        ``base_joints`` and ``platform_joints`` (six [x, y, z] rows each, FRD [m]). Missing
        keys take the values of :meth:`default`.
        """
        explicit = ("base_joints", "platform_joints")
        kw = read_table(RigTable, table, where, extra=explicit)
        try:
            rig = RigTable(**kw)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        try:
            if not any(k in table for k in explicit):
                return rig.geometry()
            if any(k in kw for k in _RADII):
                raise ConfigError(
                    f"{where}: give either base_joints/platform_joints or the radii keys, not both"
                )
            joints = []
            for key in explicit:
                rows = table.get(key)
                if not isinstance(rows, list) or len(rows) != 6:
                    raise ConfigError(f"{where}.{key}: expected six [x, y, z] rows")
                joints.append(
                    [
                        get_floats({"row": r}, "row", f"{where}.{key}[{i}]", 3, -20.0, 20.0)
                        for i, r in enumerate(rows)
                    ]
                )
            return cls(
                np.array(joints[0]),
                np.array(joints[1]),
                rig.home_height,
                rig.stroke,
                **rig.limits(),
            )
        except KinematicsError as exc:
            raise ConfigError(f"{where}: {exc}") from None

    @classmethod
    def from_toml(cls, path: str | Path, table: str = "rig") -> StewartGeometry:
        """Read the ``[rig]`` table of a TOML file (the default rig if the table is absent)."""
        doc = load_toml(path)
        section = doc.get(table, {})
        if not isinstance(section, dict):
            raise ConfigError(f"{path}: [{table}] must be a table")
        return cls.from_dict(section, f"{path}: {table}")

    def within_stroke(self, lengths: ArrayLike, margin: float = 0.0) -> bool:
        """True if every length is finite and inside ``[l_min + margin, l_max - margin]``."""
        arr = np.asarray(lengths, dtype=np.float64)
        lo, hi = self.stroke
        return bool(
            np.all(np.isfinite(arr)) and np.all(arr >= lo + margin) and np.all(arr <= hi - margin)
        )


_RADII = ("base_radius", "platform_radius", "base_half_angle_deg", "platform_half_angle_deg")


def _limit(name: str) -> Any:
    """The default of a limit of :class:`StewartGeometry` (written once, there)."""
    return StewartGeometry.__dataclass_fields__[name].default


@dataclass(frozen=True)
class RigTable:
    """The ``[rig]`` table of a TOML file in the radii parametrisation (its defaults are
    seacue's default rig, :meth:`StewartGeometry.default`); see
    :meth:`StewartGeometry.from_radii` and :meth:`StewartGeometry.from_dict`."""

    base_radius: float = field(default=0.90, metadata=spec("m", 1e-3, 20.0))
    platform_radius: float = field(default=0.60, metadata=spec("m", 1e-3, 20.0))
    base_half_angle_deg: float = field(default=10.0, metadata=spec("deg", 0.0, 59.0))
    platform_half_angle_deg: float = field(default=12.0, metadata=spec("deg", 0.0, 59.0))
    home_height: float = field(default=0.90, metadata=spec("m", 1e-3, 10.0))
    stroke: tuple[float, float] = field(default=(0.86, 1.26), metadata=spec("m", 0.0, 20.0))
    max_velocity: float = field(default=_limit("max_velocity"), metadata=spec("m/s", 1e-3, 10.0))
    max_acceleration: float = field(
        default=_limit("max_acceleration"), metadata=spec("m/s^2", 1e-2, 100.0)
    )
    park_margin: float = field(default=_limit("park_margin"), metadata=spec("m", 0.0, 1.0))

    def __post_init__(self) -> None:
        check_fields(self, "rig")

    def limits(self) -> dict[str, float]:
        """The actuator limits as keyword arguments of :class:`StewartGeometry`."""
        return {
            "max_velocity": self.max_velocity,
            "max_acceleration": self.max_acceleration,
            "park_margin": self.park_margin,
        }

    def geometry(self) -> StewartGeometry:
        """The rig (:meth:`StewartGeometry.from_radii`)."""
        return StewartGeometry.from_radii(
            self.base_radius,
            self.platform_radius,
            self.base_half_angle_deg,
            self.platform_half_angle_deg,
            self.home_height,
            self.stroke,
            **self.limits(),
        )
