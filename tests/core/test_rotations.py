"""The rotation helpers: SO(3) identities, their inverses near 0 and π, and Pinocchio as oracle."""

import numpy as np
import pinocchio as pin
import pytest

from panelbot.core.rotations import (
    AXIS_ALIGNED_TOL,
    exp3,
    log3,
    rot_z,
    rotation_z_to,
    rpy_matrix,
    rpy_quaternion,
    skew,
)

#: Entries of a product of a few rotations, each entry a rounded sum of three products: a few
#: ulps of 1.
ROTATION_TOL = 1e-15
#: A rotation vector recovered by log3 [rad]: a few ulps of π, the largest angle.
ANGLE_TOL = 2e-15
#: Pinocchio computes the same quantities by other formulas (its own rounding).
ORACLE_TOL = 2e-15
#: Pinocchio's log3 takes the axis from R − Rᵀ = 2 sin θ [a]× at every angle, so its error
#: grows as ε/sin θ towards π (3e-14 at 3 rad, 1e-11 at 3.14 rad, measured); it is the
#: oracle up to this angle [rad], the identities below take over beyond.
PINOCCHIO_LOG_RANGE = 2.0
#: exp3 and log3 near 0 [rad]: the distances from 0 tested.
SMALL_ANGLES = (1e-8, 1e-12, 1e-300, 0.0)
#: log3 near π [rad]: the distances from π tested.
NEAR_PI = (1e-5, 1e-8, 1e-12, 0.0)
Z = np.array([0.0, 0.0, 1.0])


def unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def random_rotations(rng, n):
    """Uniform random rotations from the QR of Gaussian matrices, independent of exp3."""
    q, r = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    q = q * np.sign(np.diagonal(r, axis1=1, axis2=2))[:, None, :]  # unique Haar factor
    q[np.linalg.det(q) < 0] *= -1.0  # det -1 -> +1 (3×3: -Q is a rotation)
    return q


def assert_proper(rot, tol=ROTATION_TOL):
    eye = np.swapaxes(rot, -1, -2) @ rot
    assert np.abs(eye - np.eye(3)).max() <= 4 * tol
    assert np.abs(np.linalg.det(rot) - 1.0).max() <= 4 * tol


def test_skew_is_the_cross_product_and_antisymmetric(rng):
    v, u = rng.normal(size=(2, 50, 3))
    k = skew(v)
    assert k.shape == (50, 3, 3)
    assert np.abs(k @ u[..., None] - np.cross(v, u)[..., None]).max() <= ROTATION_TOL * 10
    assert np.array_equal(k, -np.swapaxes(k, -1, -2))
    assert np.array_equal(skew(v[0]), k[0])  # one vector, (3,) -> (3, 3)


def test_exp3_gives_proper_rotations(rng):
    angles = np.concatenate([rng.uniform(0, 10, 200), SMALL_ANGLES, np.pi - np.array(NEAR_PI)])
    w = unit_vectors(rng, len(angles)) * angles[:, None]
    rot = exp3(w)
    assert rot.shape == (len(w), 3, 3)
    assert_proper(rot)
    # the axis is fixed and the angle is the rotation's: R a = a, tr R = 1 + 2 cos θ
    axis = unit_vectors(np.random.default_rng(0), 1)[0]
    for angle in (0.3, 2.0, np.pi, 7.0):
        r = exp3(angle * axis)
        assert np.abs(r @ axis - axis).max() <= ROTATION_TOL * 4
        assert abs(np.trace(r) - 1 - 2 * np.cos(angle)) <= ROTATION_TOL * 8


def test_exp3_and_log3_match_pinocchio(rng):
    w = unit_vectors(rng, 50) * rng.uniform(0.0, PINOCCHIO_LOG_RANGE, (50, 1))
    rot = exp3(w)
    for k in range(len(w)):
        assert np.abs(rot[k] - pin.exp3(w[k])).max() <= ORACLE_TOL
        assert np.abs(log3(rot[k]) - pin.log3(rot[k])).max() <= ORACLE_TOL


def test_log3_inverts_exp3_below_pi(rng):
    w = unit_vectors(rng, 500) * rng.uniform(0.0, np.pi, (500, 1))
    assert np.abs(log3(exp3(w)) - w).max() <= ANGLE_TOL
    batch = w[:24].reshape(2, 3, 4, 3)  # any leading shape
    assert np.array_equal(log3(exp3(batch)), log3(exp3(w[:24])).reshape(2, 3, 4, 3))


@pytest.mark.parametrize("angle", SMALL_ANGLES)
def test_log3_inverts_exp3_near_zero(rng, angle):
    """Near 0 the error is relative to the angle (R − Rᵀ holds θ to the last bits)."""
    w = unit_vectors(rng, 20) * angle
    back = log3(exp3(w))
    assert np.abs(back - w).max() <= ANGLE_TOL * angle  # exact at 0


@pytest.mark.parametrize("distance", NEAR_PI)
def test_log3_inverts_exp3_near_pi(rng, distance):
    axis = unit_vectors(rng, 20)
    angle = np.pi - distance
    back = log3(exp3(axis * angle))
    if distance == 0.0:  # ±axis·π are the same rotation
        back = back * np.sign(np.sum(back * axis, axis=1))[:, None]
    assert np.abs(back - axis * angle).max() <= ANGLE_TOL


def test_log3_of_half_turns_built_without_exp3(rng):
    """R = 2 a aᵀ − I, the half turn about a, exactly symmetric: log3 is ±π·a."""
    axis = unit_vectors(rng, 50)
    rot = 2 * axis[:, :, None] * axis[:, None, :] - np.eye(3)
    w = log3(rot)
    assert np.abs(np.linalg.norm(w, axis=1) - np.pi).max() <= ANGLE_TOL
    assert np.abs(np.abs(np.sum(w * axis, axis=1)) - np.pi).max() <= ANGLE_TOL


def test_exp3_inverts_log3_for_random_rotations(rng):
    rot = random_rotations(rng, 2000)
    w = log3(rot)
    assert np.linalg.norm(w, axis=1).max() <= np.pi  # angles in [0, π]
    assert np.abs(exp3(w) - rot).max() <= 4 * ROTATION_TOL


def test_rot_z_composes_and_is_exp3_about_z(rng):
    a, b = rng.uniform(-10, 10, (2, 100))
    assert np.abs(rot_z(a) @ rot_z(b) - rot_z(a + b)).max() <= 10 * ROTATION_TOL
    assert np.abs(rot_z(a) - exp3(a[:, None] * Z)).max() <= 10 * ROTATION_TOL
    assert rot_z(a.reshape(4, 25)).shape == (4, 25, 3, 3)
    assert_proper(rot_z(a))


def test_rpy_matrix_matches_pinocchio(rng):
    rpy = rng.uniform(-np.pi, np.pi, (200, 3))
    rpy[:10, 1] = np.pi / 2  # gimbal lock: roll and yaw about one axis
    rot = rpy_matrix(rpy)
    for k, angles in enumerate(rpy):
        assert np.abs(rot[k] - pin.rpy.rpyToMatrix(*angles)).max() <= ORACLE_TOL
        assert np.array_equal(rpy_matrix(angles), rot[k])  # batched = one at a time
    # the URDF convention, fixed axes: R = Rz(y) Ry(p) Rx(r)
    r, p, y = rpy[20]
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    assert np.abs(rot[20] - rot_z(y) @ ry @ rx).max() <= ROTATION_TOL * 4


def test_rpy_quaternion_matches_pinocchio(rng):
    rpy = rng.uniform(-np.pi, np.pi, (200, 3))
    quat = rpy_quaternion(rpy)
    assert np.abs(np.linalg.norm(quat, axis=1) - 1).max() <= ROTATION_TOL * 2
    for k, angles in enumerate(rpy):
        x, y, z, w = pin.Quaternion(pin.rpy.rpyToMatrix(*angles)).coeffs()
        expected = np.array([w, x, y, z])
        sign = 1.0 if quat[k] @ expected >= 0 else -1.0  # q and -q are one rotation
        assert np.abs(sign * quat[k] - expected).max() <= ORACLE_TOL
        assert np.array_equal(rpy_quaternion(angles), quat[k])


def test_rpy_quaternion_is_mujoco_s_w_x_y_z_convention(rng):
    mujoco = pytest.importorskip("mujoco")  # MuJoCo's (w, x, y, z) convention is the oracle
    for rpy in rng.uniform(-np.pi, np.pi, (50, 3)):
        matrix = np.empty(9)
        mujoco.mju_quat2Mat(matrix, rpy_quaternion(rpy))
        expected = pin.rpy.rpyToMatrix(*rpy)
        assert np.abs(matrix.reshape(3, 3) - expected).max() <= ROTATION_TOL


def test_rotation_z_to_takes_z_onto_the_axis(rng):
    axes = np.concatenate(
        [
            rng.normal(size=(100, 3)) * rng.uniform(1e-3, 1e3, (100, 1)),  # any length
            [[0, 0, 1], [0, 0, -2], [1, 0, 0], [0, -1, 0], [1e-7, 0, 1], [0, 1e-7, -1]],
            [[1e-13, 0, 1], [1e-13, 0, -1]],  # within AXIS_ALIGNED_TOL: snapped to ±z
        ]
    )
    for axis in axes:
        rot = rotation_z_to(axis)
        assert_proper(rot[None])
        tol = AXIS_ALIGNED_TOL if np.hypot(*axis[:2]) < AXIS_ALIGNED_TOL else 4 * ROTATION_TOL
        assert np.abs(rot @ Z - axis / np.linalg.norm(axis)).max() <= tol


def test_symbolic_twin_of_rpy_matrix_agrees(rng):
    sp = pytest.importorskip("sympy")
    from panelbot.singularity.symbolic import _rpy

    for angles in rng.uniform(-np.pi, np.pi, (5, 3)):
        exact = np.array(_rpy(*(sp.Float(a, 30) for a in angles)).evalf(30), dtype=float)
        assert np.abs(exact - rpy_matrix(angles)).max() <= ROTATION_TOL * 4
