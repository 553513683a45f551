"""Lost motion at singular configurations, on arms whose answer is known by hand."""

import numpy as np
from test_singular_sets import PLANAR_2R

import panelbot
from panelbot.model.robot import Robot
from panelbot.singularity.lost_motion import describe_lost_motion, null_directions


def test_planar_2r_stretched_loses_the_radial_direction():
    """Stretched along link1's x, a planar 2R arm cannot move radially (along that x)."""
    robot = Robot.from_urdf_string(PLANAR_2R, source="<2R>")
    q = np.array([[0.3, 0.0], [-1.1, 0.0], [2.0, 0.0]])
    words = describe_lost_motion(robot, q, rows="position", rank=2, fixed={1: 0.0})
    assert words == "tool0 cannot translate along the link1 x axis"


def test_null_direction_annihilates_the_jacobian():
    robot = panelbot.load_robot()
    rng = np.random.default_rng(11)
    q = rng.uniform(robot.lower, robot.upper, (20, 6))
    q[:, 4] = 0.0  # q5 = 0: a singular set of the bundled arm
    shifted = q.copy()
    shifted[:, 4] += 1e-4
    jac = robot.jacobian(q, frame="tool0")
    force, moment = null_directions(jac, robot.jacobian(shifted, frame="tool0"), 6, "full")
    wrench = np.concatenate([force, moment], axis=1)
    assert np.allclose(np.linalg.norm(wrench, axis=1), 1.0)
    assert np.abs(np.einsum("mij,mi->mj", jac, wrench)).max() < 1e-12
    # A pure moment about link4's x axis (horizontal, joint 4 to the wrist).
    assert np.abs(force).max() < 1e-9
    link4_x = robot.fk(q, frame="link4")[:, :3, 0]
    assert np.allclose(np.abs(np.einsum("mi,mi->m", moment, link4_x)), 1.0)


def test_wrist_singularity_in_words():
    robot = panelbot.load_robot()
    q = np.random.default_rng(3).uniform(robot.lower, robot.upper, (16, 6))
    q[:, 4] = 0.0
    words = describe_lost_motion(robot, q, rows="full", rank=6, fixed={4: 0.0})
    assert words == "tool0 cannot rotate about the link4 x axis"
