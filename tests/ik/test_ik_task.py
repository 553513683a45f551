"""The IK task residual: its Jacobian against central differences, and log3 near π."""

import numpy as np
import pytest

import panelbot
from panelbot.ik.task import log3, task_residual

STEP = 1e-6  # central-difference step [m or rad]
DIFFERENCE_TOL = 1e-8  # O(STEP²) truncation plus round-off / STEP
LOG_TOL = 1e-12  # [rad]
#: Just outside log3's near-π branch (sin θ ≥ 1e-6) the axis comes from w = sin θ·a, whose
#: absolute round-off ε makes the result good to about ε·π / sin θ.
CONDITIONED_TOL = 1e-15 / 1e-5  # [rad] at sin θ = 1e-5


@pytest.fixture(scope="module")
def robot():
    return panelbot.load_robot()


@pytest.mark.parametrize("kind", ["pose", "approach"])
def test_task_jacobian_matches_central_differences(robot, kind):
    rng = np.random.default_rng(11)
    q = rng.uniform(np.maximum(robot.lower, -2.5), np.minimum(robot.upper, 2.5), (20, robot.nq))
    pose = robot.fk(q)
    rotation = pose[:, :3, :3] if kind == "pose" else None
    approach = pose[:, :3, 0] if kind == "approach" else None
    e, jac = task_residual(robot, q, pose[:, :3, 3], rotation, approach)
    assert np.abs(e).max() < 1e-12 and jac.shape == (20, 6 if kind == "pose" else 5, robot.nq)
    for j in range(robot.nq):
        delta = np.zeros(robot.nq)
        delta[j] = STEP
        ahead = task_residual(robot, q + delta, pose[:, :3, 3], rotation, approach)[0]
        behind = task_residual(robot, q - delta, pose[:, :3, 3], rotation, approach)[0]
        assert np.abs((ahead - behind) / (2 * STEP) + jac[..., j]).max() < DIFFERENCE_TOL


def test_log3_near_pi():
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    for angle, tol in (
        (np.pi, LOG_TOL),
        (np.pi - 1e-8, LOG_TOL),
        (np.pi - 1e-5, CONDITIONED_TOL),
        (2.0, LOG_TOL),
        (1e-9, LOG_TOL),
        (0.0, LOG_TOL),
    ):
        rot = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        w = log3(rot[None])[0]
        if angle == np.pi:  # ±axis·π are the same rotation
            w = w * np.sign(w @ axis)
        assert np.abs(w - angle * axis).max() < tol
