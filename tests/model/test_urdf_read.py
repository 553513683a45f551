"""Reading URDF origins, transmissions and the link tree for the exports."""

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from panelbot.exceptions import ModelError
from panelbot.model.urdf import (
    floats,
    kinematic_tree,
    link_mass,
    origin_pose,
    parse_urdf,
    read_origin,
    transmission_reductions,
)

ROTATION_TOL = 1e-15

CHAIN = """<robot name="chain">
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.1" rpy="0 1.5 0"/></joint>
  <joint name="fix" type="fixed"><parent link="a"/><child link="tip"/></joint>
  {extra}
</robot>"""


def transmission(body, kind="SimpleTransmission"):
    return f"<transmission name='t'><type>{kind}</type>{body}</transmission>"


def test_origin_pose_is_urdf_fixed_axis_rpy_like_pinocchio(rng):
    for xyz, rpy in rng.uniform(-np.pi, np.pi, (50, 2, 3)):
        text = f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
        pose = origin_pose(ET.fromstring(text), "joint 'j'")
        assert np.abs(pose[:3, :3] - pin.rpy.rpyToMatrix(*rpy)).max() <= ROTATION_TOL
        np.testing.assert_array_equal(pose[:3, 3], xyz)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
    np.testing.assert_array_equal(origin_pose(None, "joint 'j'"), np.eye(4))


def test_origin_defaults_to_zero_and_counts_numbers():
    root = parse_urdf(CHAIN.format(extra=""))
    xyz, rpy = read_origin(root.find("joint[@name='j2']/origin"))
    assert xyz.tolist() == [0, 0, 0.1] and rpy.tolist() == [0, 1.5, 0]
    assert [v.tolist() for v in read_origin(None)] == [[0, 0, 0], [0, 0, 0]]
    assert floats(None, 2, default=1.0).tolist() == [1.0, 1.0]
    with pytest.raises(ModelError, match="expected 3 numbers"):
        floats("1 2", 3)


def test_kinematic_tree():
    base, links, children = kinematic_tree(parse_urdf(CHAIN.format(extra="")))
    assert base == "base" and set(links) == {"base", "a", "b", "tip"}
    assert [j.get("name") for j in children["a"]] == ["j2", "fix"] and children["tip"] == []


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ('<link name="loose"/>', "exactly one root link"),
        (
            '<joint name="j3" type="revolute"><parent link="b"/><child link="nope"/></joint>',
            "'j3' connects unknown links",
        ),
        (
            '<link name="c"/><joint name="j3" type="planar"><parent link="b"/>'
            '<child link="c"/></joint>',
            "type 'planar' cannot be exported",
        ),
        ('<link name="c"/><joint name="j3" type="fixed"><child link="c"/></joint>', "no <parent"),
        ('<joint name="j3" type="fixed"><parent link="b"/><child/></joint>', "no <child"),
    ],
)
def test_kinematic_tree_errors(extra, message):
    with pytest.raises(ModelError, match=message):
        kinematic_tree(parse_urdf(CHAIN.format(extra=extra)))


def test_transmission_reductions_in_both_styles():
    ros1 = transmission(
        "<joint name='j1'/><actuator name='m'><mechanicalReduction>2.5</mechanicalReduction>"
        "</actuator>"
    )
    ros2 = transmission(
        "<joint name='j2'><mechanicalReduction>4</mechanicalReduction></joint>",
        "transmission_interface/SimpleTransmission",
    )
    root = parse_urdf(CHAIN.format(extra=ros1 + ros2.replace("'t'", "'t2'")))
    assert transmission_reductions(root) == {"j1": 2.5, "j2": 4.0}
    bare = parse_urdf(CHAIN.format(extra=transmission("<joint name='j1'/>")))
    assert transmission_reductions(bare) == {"j1": 1.0}  # no reduction: direct drive


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("<actuator name='m'/>", "names no joint"),
        (
            "<joint name='j1'/><actuator><mechanicalReduction>x</mechanicalReduction></actuator>",
            "mechanicalReduction 'x' is not a number",
        ),
        (
            "<joint name='j1'/><actuator><mechanicalReduction>0</mechanicalReduction></actuator>",
            "> 0",
        ),
    ],
)
def test_transmission_errors(body, message):
    with pytest.raises(ModelError, match=message):
        transmission_reductions(parse_urdf(CHAIN.format(extra=transmission(body))))


def test_malformed_urdf():
    with pytest.raises(ModelError, match="malformed URDF"):
        parse_urdf("<robot")


@pytest.mark.parametrize(
    ("inertial", "message"),
    [
        ("<inertial/>", "has no <mass"),
        ('<inertial><mass value="heavy"/></inertial>', "expected 1 numbers"),
        ("<inertial><mass/></inertial>", "no numeric value"),
    ],
)
def test_link_mass_errors_name_the_link(inertial, message):
    link = ET.fromstring(f'<link name="arm">{inertial}</link>')
    with pytest.raises(ModelError, match=message):
        link_mass(link)
    assert (
        link_mass(ET.fromstring('<link name="a"><inertial><mass value="2.5"/></inertial></link>'))
        == 2.5
    )
