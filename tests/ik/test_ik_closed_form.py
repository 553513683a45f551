"""The closed-form branches of the panelbot arm, against Pinocchio and the numeric solver."""

import numpy as np
import pinocchio as pin
import pytest

import panelbot
from panelbot.ik import solver as ik
from panelbot.ik.closed_form import _wrap, geometry_of

POSITION_TOL = 1e-9  # m, as tests/ik/test_ik.py


@pytest.fixture(scope="module")
def robot():
    return panelbot.load_robot()


def _random_q(robot, n, seed):
    return np.random.default_rng(seed).uniform(robot.lower, robot.upper, (n, robot.nq))


def test_closed_form_fk_matches_pinocchio(robot):
    model = pin.buildModelFromXML(robot.urdf_text)
    data = model.createData()
    tool = model.getFrameId("tool0")
    geometry = geometry_of(robot)
    assert geometry is not None
    q = _random_q(robot, 50, seed=1)
    for qi, mine in zip(q, geometry.fk(q), strict=True):
        pin.framesForwardKinematics(model, data, qi)
        np.testing.assert_allclose(mine, data.oMf[tool].homogeneous, atol=1e-12)


def test_approach_axis_is_tool_x(robot):
    q = _random_q(robot, 20, seed=2)
    tool, wrist = robot.fk(q, "tool0"), robot.fk(q, "link6")
    along = (tool[:, :3, 3] - wrist[:, :3, 3]) / geometry_of(robot).tool
    np.testing.assert_allclose(along, tool[:, :3, 0], atol=1e-12)


def test_closed_form_branches_round_trip(robot):
    q = _random_q(robot, 1000, seed=3)
    pose = robot.fk(q)
    branches = geometry_of(robot).solve_pose(pose)  # (N, 4, 6)
    valid = ~np.isnan(branches).any(-1)
    error = np.abs(robot.fk(np.nan_to_num(branches)) - pose[:, None]).max(axis=(-1, -2))
    assert error[valid].max() < POSITION_TOL
    assert np.all(np.nanmin(np.abs(branches - q[:, None]).max(-1), axis=1) < 1e-8)


def test_five_dof_closed_form_matches_numeric(robot):
    pose = robot.fk(_random_q(robot, 100, seed=7))
    geometry = geometry_of(robot)
    numeric = ik.solve_batch(robot, pose[:, :3, 3], approach=pose[:, :3, 0], geometry=None)
    for result, target in zip(numeric, pose, strict=True):
        for s in result.solutions[:2]:
            phi = s.q[1:4].sum()
            mine = geometry.solve_approach(target[:3, 3], target[:3, 0], phi)
            assert np.nanmin(np.abs(_wrap(mine - s.q)).max(axis=1)) < 1e-7
