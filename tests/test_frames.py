"""Frames: rotations against hand-computed cases, Euler rates against finite differences,
specific force, and geodetic conversions against known points."""

import math

import numpy as np
import pytest

from seacue import frames
from seacue.frames import G

# Rotations are built from sin/cos of exact inputs: agreement to a few ulps is expected.
TIGHT = {"rtol": 0.0, "atol": 1e-12}


def test_yaw_90_maps_forward_to_east():
    r = frames.euler_to_matrix([0.0, 0.0, math.pi / 2])
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], **TIGHT)
    np.testing.assert_allclose(r @ [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], **TIGHT)


def test_pitch_up_lifts_the_bow():
    # Positive pitch (FRD) raises the bow: body x maps to a world vector with z < 0 (up).
    r = frames.euler_to_matrix([0.0, math.radians(30), 0.0])
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [math.sqrt(3) / 2, 0.0, -0.5], **TIGHT)


def test_roll_positive_lowers_starboard():
    r = frames.euler_to_matrix([math.radians(30), 0.0, 0.0])
    np.testing.assert_allclose(r @ [0.0, 1.0, 0.0], [0.0, math.sqrt(3) / 2, 0.5], **TIGHT)


def test_zyx_order_against_hand_product():
    roll, pitch, yaw = 0.3, -0.2, 1.1
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    np.testing.assert_allclose(frames.euler_to_matrix([roll, pitch, yaw]), rz @ ry @ rx, **TIGHT)
    np.testing.assert_allclose(
        frames.rot_z(yaw) @ frames.rot_y(pitch) @ frames.rot_x(roll), rz @ ry @ rx, **TIGHT
    )


def test_euler_round_trip_vectorised():
    rng = np.random.default_rng(1)
    e = np.column_stack(
        [rng.uniform(-3, 3, 200), rng.uniform(-1.5, 1.5, 200), rng.uniform(-3, 3, 200)]
    )
    back = frames.euler_from_matrix(frames.euler_to_matrix(e))
    # Away from gimbal lock the inverse is exact up to round-off in atan2/asin (~1e-9 near
    # |pitch| = 1.5 where asin loses digits).
    np.testing.assert_allclose(back, e, rtol=0, atol=1e-9)


def test_euler_rate_matrix_matches_rotation_derivative():
    # omega_body = vee(R^T dR/dt): compute dR/dt by central differences along a smooth path.
    def path(t):
        return np.array([0.3 * math.sin(t), 0.2 * math.cos(1.3 * t), 0.5 * t])

    def path_dot(t):
        return np.array([0.3 * math.cos(t), -0.26 * math.sin(1.3 * t), 0.5])

    t, h = 0.7, 1e-6
    rdot = (frames.euler_to_matrix(path(t + h)) - frames.euler_to_matrix(path(t - h))) / (2 * h)
    w_skew = frames.euler_to_matrix(path(t)).T @ rdot
    omega_fd = np.array([w_skew[2, 1], w_skew[0, 2], w_skew[1, 0]])
    omega = frames.body_rates_from_euler_rates(path(t), path_dot(t))
    # Central difference error O(h^2) ~ 1e-12 plus round-off eps/h ~ 1e-10.
    np.testing.assert_allclose(omega, omega_fd, rtol=0, atol=1e-8)
    back = frames.euler_rates_from_body_rates(path(t), omega)
    np.testing.assert_allclose(back, path_dot(t), rtol=0, atol=1e-12)


def test_specific_force_at_rest_and_tilted():
    np.testing.assert_allclose(frames.specific_force([0, 0, 0], [0, 0, 0]), [0, 0, -G], **TIGHT)
    # Pitched nose-up by 30 deg at rest: gravity pushes the occupant back into the seat,
    # f_x = g sin(30 deg) > 0.
    f = frames.specific_force([0, 0, 0], [0, math.radians(30), 0])
    np.testing.assert_allclose(f, [G * 0.5, 0.0, -G * math.sqrt(3) / 2], **TIGHT)
    # Heading east and accelerating north at 2 m/s^2: north is the body -y (port) axis.
    f = frames.specific_force([2.0, 0, 0], [0, 0, math.pi / 2])
    np.testing.assert_allclose(f, [0.0, -2.0, -G], **TIGHT)


def test_cross_matches_numpy():
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    np.testing.assert_allclose(frames.cross(a, b), np.cross(a, b), rtol=0, atol=1e-15)
    np.testing.assert_allclose(frames.skew(a[0]) @ b[0], np.cross(a[0], b[0]), rtol=0, atol=1e-15)


def test_wrap_angle():
    np.testing.assert_allclose(
        frames.wrap_angle([3 * math.pi, -math.pi, 0.5, -7.0]),
        [math.pi, math.pi, 0.5, -7.0 + 2 * math.pi],
        rtol=0,
        atol=1e-12,
    )


def test_geodetic_known_points():
    # Equator / prime meridian is (a, 0, 0); the north pole is (0, 0, b) with b = a (1 - f).
    np.testing.assert_allclose(
        frames.geodetic_to_ecef(0.0, 0.0, 0.0), [frames.WGS84_A, 0, 0], rtol=0, atol=1e-6
    )
    b = frames.WGS84_A * (1 - frames.WGS84_F)
    np.testing.assert_allclose(
        frames.geodetic_to_ecef(math.pi / 2, 0.0, 100.0), [0, 0, b + 100], rtol=0, atol=1e-6
    )


def test_ned_offsets_against_local_radii():
    # 0.001 deg of latitude north at 34 deg N: the meridian radius of curvature
    # M = a (1 - e2) / (1 - e2 sin^2)^1.5 gives the distance (independent formula).
    lat0, lon0 = math.radians(34.0), math.radians(133.0)
    e2 = frames.WGS84_F * (2 - frames.WGS84_F)
    m = frames.WGS84_A * (1 - e2) / (1 - e2 * math.sin(lat0) ** 2) ** 1.5
    n_rad = frames.WGS84_A / math.sqrt(1 - e2 * math.sin(lat0) ** 2)
    d = math.radians(0.001)
    ned = frames.geodetic_to_ned(lat0 + d, lon0, 0.0, lat0, lon0)
    # Second-order terms over 111 m are below a millimetre.
    np.testing.assert_allclose(ned, [m * d, 0.0, 0.0], rtol=0, atol=2e-3)
    ned = frames.geodetic_to_ned(lat0, lon0 + d, 0.0, lat0, lon0)
    np.testing.assert_allclose(ned[:2], [0.0, n_rad * math.cos(lat0) * d], rtol=0, atol=2e-3)
    enu = frames.geodetic_to_enu(lat0, lon0, 10.0, lat0, lon0)
    np.testing.assert_allclose(enu, [0, 0, 10.0], rtol=0, atol=1e-6)


def test_geodetic_round_trip():
    lat0, lon0, h0 = math.radians(34.2), math.radians(-133.5), 12.0
    rng = np.random.default_rng(3)
    ned = rng.uniform(-5000, 5000, size=(50, 3))
    back = frames.geodetic_to_ned(*frames.ned_to_geodetic(ned, lat0, lon0, h0).T, lat0, lon0, h0)
    # Bowring's iteration converges far below 1 mm for points near the surface.
    np.testing.assert_allclose(back, ned, rtol=0, atol=1e-6)
    enu = ned[:, [1, 0, 2]] * [1, 1, -1]
    back = frames.geodetic_to_enu(*frames.enu_to_geodetic(enu, lat0, lon0, h0).T, lat0, lon0, h0)
    np.testing.assert_allclose(back, enu, rtol=0, atol=1e-6)


def test_shape_errors_name_the_problem():
    with pytest.raises(ValueError, match=r"euler must have shape \(\.\.\., 3\), got \(2,\)"):
        frames.euler_to_matrix([1.0, 2.0])
    with pytest.raises(ValueError, match="rotation must have shape"):
        frames.euler_from_matrix(np.eye(2))


def test_euler_rotation_on_floats_equals_the_vectorised_matrix():
    """The one rotation formula on floats (MATH_OPS) and on arrays (numpy, as
    euler_to_matrix runs it): the same numbers to 1e-15, and an orthonormal matrix."""
    from seacue.frames import euler_rotation

    rng = np.random.default_rng(11)
    e = rng.uniform(-1.5, 1.5, (50, 3))
    batch = frames.euler_to_matrix(e)
    for k in range(50):
        one = np.array(euler_rotation(*e[k].tolist()))
        np.testing.assert_allclose(one, batch[k], rtol=0, atol=1e-15)
        np.testing.assert_allclose(one @ one.T, np.eye(3), rtol=0, atol=1e-14)
