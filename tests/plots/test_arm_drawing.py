"""Arm drawing: points from the model's FK, unit axes, a PNG written atomically."""

import numpy as np
import pytest

import panelbot
from panelbot.plots.arm import arm_points, draw_arm, save_arm_picture

SEED = 3
TOL = 1e-12  # m


@pytest.fixture(scope="module")
def robot():
    return panelbot.load_robot()


def test_points_follow_forward_kinematics(robot):
    q = np.random.default_rng(SEED).uniform(-1, 1, robot.nv)
    q[0] = 0.3
    points, axes = arm_points(robot, q)
    assert points.shape == (robot.nv + 2, 3) and axes.shape == (robot.nv, 3)
    assert np.allclose(points[-1], robot.fk(q)[:3, 3], atol=TOL)
    assert np.allclose(np.linalg.norm(axes, axis=1), 1.0)
    assert np.allclose(axes[:4], [0, 0, 1])  # lift and joints 2-4: vertical axes
    # joint 4 to the wrist: 0.45 m horizontally, 0.065 m up (report's a4, d4)
    gap = points[5] - points[4]
    assert np.isclose(np.hypot(gap[0], gap[1]), 0.45) and np.isclose(gap[2], 0.065)


def test_draw_and_save_picture(robot, tmp_path):
    ax = draw_arm(robot, np.zeros(robot.nv), title="home")
    assert ax.get_title() == "home" and len(ax.lines) == 1 + robot.nv + 3
    out = tmp_path / "arm.png"
    save_arm_picture(robot, np.zeros(robot.nv), out, title="q = 0", caption="singular: q3 = 0")
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["arm.png"]
