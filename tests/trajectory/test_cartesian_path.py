"""Cartesian via points: tool targets through IK, straight tool lines, branch continuity."""

import numpy as np
import pytest

import panelbot
from panelbot.core.rotations import exp3, log3
from panelbot.ik import solver as ik
from panelbot.trajectory import cartesian as cp
from panelbot.trajectory.quintic import quintic_path
from round_off import perturb_kinematics

DOWN = np.array([0.0, 0.0, -1.0])  # tool approach axis pointing down (base_link)


def wiring_home():
    """The wiring example's home: lift 0.235 m, joints 2-6 (-70, 91, 64, -90, 0) deg."""
    home = np.deg2rad([0.0, -70.0, 91.0, 64.0, -90.0, 0.0])
    home[0] = 0.235
    return home


def test_cartesian_vias_lines_and_branch_continuity():
    robot, home, down = panelbot.load_robot(), wiring_home(), DOWN
    vias = [
        cp.Via(q=home),
        cp.Via(2.0, position=np.array([0.75, 0.0, 0.22]), approach=down),
        cp.Via(1.0, position=np.array([0.75, 0.0, 0.19]), approach=down, line=True, stop=True),
        cp.Via(1.0, position=np.array([0.75, 0.0052, 0.22]), approach=down, line=True),
    ]
    q, durations, stops = cp.resolve_vias(robot, vias, line_step=0.002)
    assert len(q) == 2 + 15 + 16 and stops.sum() == 1
    path = quintic_path(q, durations, stops=stops)
    t, qq, _, _ = path.sample(dt=0.005)
    p = robot.fk(qq)[:, :3, 3]
    on_line = (t >= 2.0) & (t <= 3.0)  # the vertical insertion: x and y stay put
    assert np.abs(p[on_line, :2] - [0.75, 0.0]).max() < 1e-4
    assert np.abs(np.diff(q, axis=0)[2:]).max() < 0.05  # no branch jumps along the lines


ROTATION_TOL = 1e-12  # [rad]
IK_TOL = 1e-9  # [m] and [rad], the bound of tests/ik/test_ik.py


def test_exp3_inverts_log3(rng):
    axes = rng.normal(size=(50, 3))
    w = axes / np.linalg.norm(axes, axis=1)[:, None] * rng.uniform(0.0, 3.0, (50, 1))
    back = log3(np.array([exp3(v) for v in w]))
    assert np.abs(back - w).max() < ROTATION_TOL


def test_pose_line_keeps_orientation_and_stays_straight():
    robot = panelbot.load_robot()
    start_q = np.array([0.2, 0.5, 1.2, -0.9, -1.2, 0.3])
    start = robot.fk(start_q)
    end = start[:3, 3] + [0.01, -0.005, 0.0]
    vias = [cp.Via(q=start_q), cp.Via(1.0, position=end, rotation=start[:3, :3], line=True)]
    q, durations, _ = cp.resolve_vias(robot, vias, line_step=0.002)
    assert len(q) == 1 + 6 and np.allclose(durations, 1.0 / 6)
    pose = robot.fk(q)
    offset = pose[:, :3, 3] - start[:3, 3]
    direction = (end - start[:3, 3]) / np.linalg.norm(end - start[:3, 3])
    assert np.abs(np.cross(offset, direction)).max() < IK_TOL
    assert np.abs(log3(pose[:, :3, :3] @ start[:3, :3].T)).max() < IK_TOL


def test_unreachable_via_names_its_label():
    robot = panelbot.load_robot()
    far = cp.Via(1.0, position=np.array([2.0, 0.0, 0.3]), approach=[0, 0, -1], label="far")
    with pytest.raises(ik.IKError, match="via far: out of reach"):
        cp.resolve_vias(robot, [cp.Via(q=np.zeros(robot.nq)), far])


def test_whole_number_of_line_steps_is_not_rounded_up(monkeypatch):
    """A 30 mm line at 2 mm steps is 15 vias even when FK's last bits say 15.000000000001."""
    robot, home, down = panelbot.load_robot(), wiring_home(), DOWN
    vias = [
        cp.Via(q=home),
        cp.Via(2.0, position=np.array([0.75, 0.0, 0.1875]), approach=down),
        cp.Via(1.0, position=np.array([0.75, 0.0, 0.2175]), approach=down, line=True),
    ]
    for seed in range(4):
        with monkeypatch.context() as patch:
            perturb_kinematics(patch, seed)
            q, durations, _ = cp.resolve_vias(robot, vias, line_step=0.002)
        assert len(q) == 2 + 15 and np.all(durations[1:] == 1.0 / 15)
