"""Rotary-servo rigs: the closed-form servo angle against an independent root of the rod
constraint found with SciPy, on an asymmetric rig; unreachable poses reported; validation."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

from seacue.errors import KinematicsError
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.platform.rotary import RotaryGeometry, servo_angles


def _asymmetric():
    g = RotaryGeometry.default()
    rng = np.random.default_rng(21)
    return RotaryGeometry(
        g.base_joints + rng.normal(0, 0.001, (6, 3)),
        g.platform_joints + rng.normal(0, 0.001, (6, 3)),
        0.022,
        0.128,
        g.beta + rng.normal(0, 0.02, 6),
        home_height=0.120,
    )


def _rod_residual(g, pose, i, alpha):
    # Independent route: SciPy's intrinsic ZYX rotation, explicit horn-end position.
    rot = Rotation.from_euler("ZYX", [pose[5], pose[4], pose[3]]).as_matrix()
    top = np.array([pose[0], pose[1], pose[2] - g.home_height]) + rot @ g.platform_joints[i]
    b, a, beta = g.base_joints[i], g.horn_length, g.beta[i]
    horn = b + a * np.array(
        [math.cos(alpha) * math.cos(beta), math.cos(alpha) * math.sin(beta), -math.sin(alpha)]
    )
    return float(np.linalg.norm(top - horn) - g.rod_length)


def test_closed_form_matches_numerical_root_of_rod_constraint():
    g = _asymmetric()
    rng = np.random.default_rng(22)
    poses = np.column_stack(
        [rng.uniform(-0.004, 0.004, (12, 3)), rng.uniform(-0.04, 0.04, (12, 3))]
    )
    sol = g.solve(poses)
    assert np.all(sol.reachable)
    for q, angles in zip(poses, sol.angles, strict=True):
        for i in range(6):
            # The principal branch is the root in (-pi/2, pi/2) nearest the horizontal horn:
            # bracket it from a grid of sign changes and refine with Brent's method.
            grid = np.linspace(-math.pi / 2, math.pi / 2, 721)
            f = np.array([_rod_residual(g, q, i, a) for a in grid])
            roots = [
                brentq(
                    lambda a, i=i, q=q: _rod_residual(g, q, i, a), grid[k], grid[k + 1], xtol=1e-14
                )
                for k in np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
            ]
            nearest = min(roots, key=abs)
            # Both solve the same scalar equation to machine precision: 1e-10 rad.
            assert angles[i] == pytest.approx(nearest, abs=1e-10)
    np.testing.assert_allclose(servo_angles(g, poses[0]), sol.angles[0], rtol=0, atol=0)
    # Where the closed form says the rod cannot reach, the constraint has no root at all.
    far = np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
    assert not np.any(g.solve(far).ok)
    circle = np.linspace(-math.pi, math.pi, 1441)
    for i in range(6):
        res = np.array([_rod_residual(g, far, i, a) for a in circle])
        assert np.all(res < 0.0) or np.all(res > 0.0)  # the rod is too long everywhere


def test_default_rig_neutral_and_heave_direction():
    g = RotaryGeometry.default()
    np.testing.assert_allclose(servo_angles(g, np.zeros(6)), 0.0, atol=1e-12)
    # Heave up (z < 0) raises every horn (positive angle), heave down lowers them.
    assert np.all(servo_angles(g, [0, 0, -0.01, 0, 0, 0]) > 0)
    assert np.all(servo_angles(g, [0, 0, 0.01, 0, 0, 0]) < 0)


def test_unreachable_poses_are_reported():
    g = RotaryGeometry.default()
    sol = g.solve([0, 0, 0.05, 0, 0, 0])  # 50 mm down with 20 mm horns
    assert not sol.reachable and sol.unreachable_servos == [1, 2, 3, 4, 5, 6]
    assert np.all(np.isnan(sol.angles))
    with pytest.raises(KinematicsError, match=r"servo\(s\) \[1, 2, 3, 4, 5, 6\] cannot reach"):
        servo_angles(g, [0, 0, 0.05, 0, 0, 0])
    batch = np.zeros((3, 6))
    batch[2, 3] = 0.5
    with pytest.raises(KinematicsError, match="1 of 3 poses unreachable; first at index 2"):
        servo_angles(g, batch)
    # A range narrower than the motion: reachable by the rod, refused by the servo.
    narrow = RotaryGeometry(
        g.base_joints, g.platform_joints, 0.02, 0.13, g.beta, angle_limits=(-0.2, 0.2)
    )
    assert g.solve([0, 0, -0.01, 0, 0, 0]).reachable
    assert not narrow.solve([0, 0, -0.01, 0, 0, 0]).reachable


def test_servo_angles_through_a_template_output():
    g = RotaryGeometry.default()
    angles = servo_angles(g, [0, 0, -0.005, 0.03, 0, 0])
    cfg = TemplateConfig("A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X", 8, False, g.angle_limits)
    codec = TemplateCodec(cfg, g.angle_limits)
    frame = codec.encode_values(angles)
    counts = [
        int(x)
        for x in frame[1:-1]
        .replace(b"B", b" ")
        .replace(b"C", b" ")
        .replace(b"D", b" ")
        .replace(b"E", b" ")
        .replace(b"F", b" ")
        .split()
    ]
    # 8 bits over pi rad: half a step is pi / 255 / 2.
    np.testing.assert_allclose(codec.values(counts), angles, atol=math.pi / 255 / 2 + 1e-12)


def test_validation():
    g = RotaryGeometry.default()
    with pytest.raises(KinematicsError, match="need 0 < horn_length < rod_length"):
        RotaryGeometry(g.base_joints, g.platform_joints, 0.2, 0.13, g.beta)
    with pytest.raises(KinematicsError, match="different neutral heights"):
        RotaryGeometry(
            g.base_joints + np.array([0.01, 0.0, 0.0]),
            g.platform_joints,
            0.02,
            0.13,
            g.beta[::-1],
        )
    with pytest.raises(KinematicsError, match="beta must be six finite angles"):
        RotaryGeometry(g.base_joints, g.platform_joints, 0.02, 0.13, g.beta[:5])
