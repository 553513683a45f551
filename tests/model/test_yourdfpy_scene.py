"""yourdfpy's scene graph of the committed URDF places every link where ``robot.fk`` does.

yourdfpy parses the URDF and composes its joint origins and axes into a trimesh scene graph on
its own (panelbot reads URDF with ElementTree and never imports yourdfpy), so this is an
independent FK oracle; Pinocchio is checked on the same poses as a third opinion. Every robot
of the oracle set is checked the same way in ``test_urdf_poses_yourdfpy.py``.
"""

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from panelbot import load_robot
from panelbot.model.loading import robots_dir

#: Pose agreement [m, and rotation-matrix entries]; measured 3.3e-16.
POSE_TOL = 1e-12
N_POSES = 50


@pytest.fixture(scope="module")
def scene():
    return yourdfpy.URDF.load(
        str(robots_dir() / "panelbot.urdf"), build_scene_graph=True, load_meshes=False
    )


def test_scene_has_every_link_and_joint(scene):
    robot = load_robot()
    assert set(scene.link_map) <= set(robot.frame_names)
    assert set(scene.link_map) >= {"base_link", "tool0", *(f"link{i}" for i in range(1, 7))}
    assert list(scene.actuated_joint_names) == robot.joint_names


def test_scene_graph_poses_match_fk(scene, rng):
    robot = load_robot()
    model = robot.to_pinocchio()
    data = model.createData()
    links = sorted(scene.link_map)
    for q in rng.uniform(robot.lower, robot.upper, (N_POSES, robot.nv)):
        scene.update_cfg(dict(zip(robot.joint_names, q, strict=True)))
        pin.framesForwardKinematics(model, data, q)
        for link in links:
            world_T_link = scene.get_transform(frame_to=link, frame_from="base_link")
            assert np.abs(world_T_link - robot.fk(q, frame=link)).max() <= POSE_TOL, link
            pinocchio_pose = data.oMf[model.getFrameId(link)].homogeneous
            assert np.abs(world_T_link - pinocchio_pose).max() <= POSE_TOL, link
