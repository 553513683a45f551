"""The MJCF writer on absent or malformed URDF attributes: URDF defaults, or one-line errors."""

import xml.etree.ElementTree as ET

import pytest

from panelbot.exceptions import ModelError
from panelbot.mujoco.mjcf import mjcf_text

ARM = """<robot name="arm"><link name="base"/>
  <joint {name} type="revolute"><parent link="base"/><child link="arm"/>{axis}
    <limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <link name="arm"><inertial><mass value="2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry>{geometry}</geometry></collision></link>
</robot>"""


def export(name: str = 'name="hinge"', axis: str = "", geometry: str = '<sphere radius="0.1"/>'):
    return mjcf_text(
        ARM.format(name=name, axis=axis, geometry=geometry), exclude_home_contacts=False
    )


def test_axis_without_xyz_is_the_urdf_default():
    # URDF: an absent <axis> or xyz is (1, 0, 0), as the model reader has it; it was "0 0 0".
    assert export(axis="<axis/>") == export()
    assert ET.fromstring(export(axis="<axis/>")).find(".//joint").get("axis") == "1 0 0"


@pytest.mark.parametrize(
    "geometry, message",
    [
        ('<cylinder length="0.1"/>', "link 'arm': <cylinder> has no radius"),
        ('<cylinder radius="0.1"/>', "link 'arm': <cylinder> has no length"),
        ('<sphere radius="abc"/>', "link 'arm': <sphere radius> 'abc' is not a number"),
        ("<box/>", "link 'arm': <box> has no size"),
        ('<box size="1 2"/>', "link 'arm': <box size> expected 3 numbers"),
    ],
)
def test_missing_or_malformed_shape_sizes_are_model_errors(geometry, message):
    with pytest.raises(ModelError, match=message) as error:
        export(geometry=geometry)
    assert "\n" not in str(error.value)


def test_nameless_joint_is_a_model_error():
    with pytest.raises(ModelError, match="has no name"):
        export(name="")
