"""Geometry validation and kinematics: IK against an independent per-leg formula built on
SciPy's rotations, FK round trips, the Jacobian against finite differences."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from seacue.errors import ConfigError, KinematicsError
from seacue.platform import (
    StewartGeometry,
    forward_kinematics,
    inverse_kinematics,
    length_jacobian,
)


def _asymmetric():
    rng = np.random.default_rng(5)
    g = StewartGeometry.default()
    return StewartGeometry(
        g.base_joints + rng.normal(0, 0.03, (6, 3)),
        g.platform_joints + rng.normal(0, 0.03, (6, 3)),
        0.93,
        (0.8, 1.35),
    )


def _reference_ik(g, pose):
    # Independent route: homogeneous transform of each platform joint, SciPy's intrinsic ZYX.
    x, y, z, roll, pitch, yaw = pose
    rot = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    origin = np.array([x, y, z - g.home_height])
    out = []
    for b, p in zip(g.base_joints, g.platform_joints, strict=True):
        top = origin + rot @ p
        out.append(float(np.sqrt(np.sum((top - b) ** 2))))
    return np.array(out)


def test_default_rig_documented_numbers():
    g = StewartGeometry.default()
    np.testing.assert_allclose(g.home_lengths, 1.0625198, rtol=0, atol=1e-6)
    assert g.stroke == (0.86, 1.26)
    # Joint centroids at the frame origins.
    np.testing.assert_allclose(g.base_joints.mean(0), 0.0, atol=1e-15)
    np.testing.assert_allclose(g.platform_joints.mean(0), 0.0, atol=1e-15)


def test_ik_against_independent_formula_on_asymmetric_rig():
    g = _asymmetric()
    rng = np.random.default_rng(6)
    poses = np.column_stack([rng.uniform(-0.1, 0.1, (40, 3)), rng.uniform(-0.2, 0.2, (40, 3))])
    got = inverse_kinematics(g, poses)
    ref = np.array([_reference_ik(g, q) for q in poses])
    # Same arithmetic up to the order of operations: round-off only.
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13)
    np.testing.assert_allclose(inverse_kinematics(g, poses[3]), ref[3], rtol=0, atol=1e-13)


def test_ik_neutral_and_heave_sign():
    g = StewartGeometry.default()
    np.testing.assert_allclose(inverse_kinematics(g, np.zeros(6)), g.home_lengths, atol=1e-15)
    # Heave positive down shortens every actuator.
    assert np.all(inverse_kinematics(g, [0, 0, 0.05, 0, 0, 0]) < g.home_lengths)


def test_fk_round_trip_and_jacobian():
    g = _asymmetric()
    q = np.array([0.05, -0.03, 0.04, 0.1, -0.08, 0.15])
    lengths = inverse_kinematics(g, q)
    back = forward_kinematics(g, lengths)
    np.testing.assert_allclose(back, q, rtol=0, atol=1e-9)
    jac = length_jacobian(g, q)
    h = 1e-6
    fd = np.column_stack(
        [
            (inverse_kinematics(g, q + h * e) - inverse_kinematics(g, q - h * e)) / (2 * h)
            for e in np.eye(6)
        ]
    )
    # Central differences: O(h^2) truncation, eps/h ~ 1e-10 round-off.
    np.testing.assert_allclose(jac, fd, rtol=0, atol=1e-8)


def test_fk_error_on_impossible_lengths():
    g = StewartGeometry.default()
    with pytest.raises(KinematicsError, match=r"did not converge|singular"):
        forward_kinematics(g, [0.1, 3.0, 0.1, 3.0, 0.1, 3.0], max_iter=20)
    with pytest.raises(KinematicsError, match="six finite values"):
        forward_kinematics(g, [1.0] * 5)


def test_geometry_validation():
    g = StewartGeometry.default()
    with pytest.raises(KinematicsError, match=r"base_joints must have shape \(6, 3\)"):
        StewartGeometry(g.base_joints[:5], g.platform_joints, 0.9, (0.86, 1.26))
    with pytest.raises(KinematicsError, match="stroke must satisfy"):
        StewartGeometry(g.base_joints, g.platform_joints, 0.9, (1.3, 1.0))
    with pytest.raises(KinematicsError, match="neutral pose is outside the stroke"):
        StewartGeometry(g.base_joints, g.platform_joints, 0.9, (1.1, 1.5))
    with pytest.raises(KinematicsError, match=r"pose must have shape \(6,\) or \(n, 6\)"):
        inverse_kinematics(g, np.zeros(5))


def test_geometry_from_toml(tmp_path):
    path = tmp_path / "rig.toml"
    path.write_text(
        "[rig]\nbase_radius = 1.0\nplatform_radius = 0.6\nhome_height = 1.0\n"
        "stroke = [0.95, 1.45]\n"
    )
    g = StewartGeometry.from_toml(path)
    assert g.stroke == (0.95, 1.45)
    path.write_text("[rig]\nbase_radios = 1.0\n")
    with pytest.raises(ConfigError, match=r"rig\.toml: rig: unknown key\(s\) base_radios; valid"):
        StewartGeometry.from_toml(path)
    path.write_text("[rig]\nstroke = [0.95]\n")
    with pytest.raises(ConfigError, match=r"rig\.stroke: expected 2 values, got 1"):
        StewartGeometry.from_toml(path)
    path.write_text("[rig]\nhome_height = 0.5\n")
    with pytest.raises(ConfigError, match="neutral pose is outside the stroke"):
        StewartGeometry.from_toml(path)


def test_fk_round_trips_many_poses_cold_and_warm():
    g = _asymmetric()
    rng = np.random.default_rng(11)
    poses = np.column_stack(
        [rng.uniform(-0.12, 0.12, (200, 3)), rng.uniform(-0.25, 0.25, (200, 3))]
    )
    lengths = inverse_kinematics(g, poses)
    for q, ell in zip(poses, lengths, strict=True):
        # Newton to a 1e-12 m residual; the Jacobian's condition (< 10 here) keeps the pose
        # error well below 1e-9.
        np.testing.assert_allclose(forward_kinematics(g, ell), q, rtol=0, atol=1e-9)
        warm = forward_kinematics(g, ell, guess=q + rng.normal(0, 2e-3, 6))
        np.testing.assert_allclose(warm, q, rtol=0, atol=1e-9)


def test_fk_iterations_and_guess_validation():
    g = StewartGeometry.default()
    q = np.array([0.05, 0.02, -0.03, 0.1, 0.05, -0.2])
    ell = inverse_kinematics(g, q)
    # A warm start 2 mm / 2 mrad away converges within three Newton steps.
    back = forward_kinematics(g, ell, guess=q + 2e-3, max_iter=4)
    np.testing.assert_allclose(back, q, rtol=0, atol=1e-9)
    with pytest.raises(KinematicsError, match="did not converge in 1 iterations"):
        forward_kinematics(g, ell, max_iter=1)
    with pytest.raises(KinematicsError, match="guess must be six finite values"):
        forward_kinematics(g, ell, guess=[0.0, np.nan, 0, 0, 0, 0])


def test_compiled_newton_steps_agree_with_the_python_iteration():
    # Both solve the same equations to 1e-12 m in the lengths; on a well-conditioned rig the
    # poses then agree to ~1e-12 (the condition number near neutral is about 10).
    from seacue.platform.forward import compiled_fk

    g = _asymmetric()
    if compiled_fk(g) is None:
        pytest.skip("no C compiler: the compiled path is not used")
    rng = np.random.default_rng(11)
    for _ in range(200):
        q = np.concatenate([rng.uniform(-0.08, 0.08, 3), rng.uniform(-0.15, 0.15, 3)])
        ell = inverse_kinematics(g, q)
        guess = q + rng.normal(0.0, 0.01, 6)
        fast = forward_kinematics(g, ell, guess)
        slow = forward_kinematics(g, ell, guess, compiled=False)
        np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-10)
        np.testing.assert_allclose(fast, q, rtol=0, atol=1e-9)
