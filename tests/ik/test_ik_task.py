"""The IK task residual: its Jacobian against central differences (log3: tests/core)."""

import numpy as np
import pytest

import panelbot
from panelbot.ik.task import task_residual

STEP = 1e-6  # central-difference step [m or rad]
DIFFERENCE_TOL = 1e-8  # O(STEP²) truncation plus round-off / STEP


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
