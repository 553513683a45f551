"""The bundled model against the report's data (Figures 3 and 8) and three URDF parsers."""

import io
import os
import re
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from panelbot.model.inertia import check_urdf_inertias
from panelbot.model.loading import bundled_xacro_path, render_xacro, urdf_text_for
from report_data import FIGURE_8, report_base_T_tool_mm

POSE_TOLERANCE = 1e-12  # [m] and rotation-matrix entries: the model is the report's product
ROBOTS = Path(__file__).resolve().parents[2] / "robots"
MM = 1e-3  # [m/mm]

# The documented unit decisions (robots/README.md): tensors of links 1-3 in kg·m², links
# 4-6 in g·mm²; centre-of-mass vectors in mm after the report's own factor.
INERTIA_TO_SI = {
    "link1": 1.0,
    "link2": 1.0,
    "link3": 1.0,
    "link4": 1e-9,
    "link5": 1e-9,
    "link6": 1e-9,
}
# The SolidWorks part frame in the URDF link frame: y along the link, z the joint axis.
link_R_part = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


@pytest.fixture(scope="module")
def urdf_text():
    return urdf_text_for()


@pytest.fixture(scope="module")
def pin_model(urdf_text):
    return pin.buildModelFromXML(urdf_text)


def random_q(rng, n, model):
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    return lower + (upper - lower) * rng.random((n, model.nq))


def test_tool0_matches_report_product(pin_model, rng_seed=20201207):
    rng = np.random.default_rng(rng_seed)
    data = pin_model.createData()
    tool = pin_model.getFrameId("tool0")
    worst = 0.0
    for q in random_q(rng, 300, pin_model):
        pin.framesForwardKinematics(pin_model, data, q)
        base_T_tool = data.oMf[tool].homogeneous
        report = report_base_T_tool_mm(np.r_[q[0] / MM, q[1:]])
        report[:3, 3] *= MM
        worst = max(worst, float(np.abs(base_T_tool - report).max()))
    assert worst <= POSE_TOLERANCE


def test_joint_order_and_types(pin_model):
    assert list(pin_model.names)[1:] == [f"joint{i}" for i in range(1, 7)]
    assert pin_model.nq == pin_model.nv == 6
    assert pin_model.joints[1].shortname() == "JointModelPZ"
    assert all(pin_model.joints[i].shortname() == "JointModelRZ" for i in range(2, 7))


@pytest.mark.parametrize("link", sorted(FIGURE_8))
def test_inertials_follow_report_through_documented_conversion(pin_model, link):
    """Mass properties in the URDF = Figure 8 rotated from the part frame and converted."""
    printed = FIGURE_8[link]
    ixx, iyy, izz, pxy, pxz, pyz = printed["moments"]
    if link == "link2":  # the documented rounding-consistent correction (robots/README.md)
        ixx, iyy, izz = 0.1135, 0.0135, 0.1265
    part_I = INERTIA_TO_SI[link] * np.array(
        [[ixx, -pxy, -pxz], [-pxy, iyy, -pyz], [-pxz, -pyz, izz]]
    )
    com_mm = printed["com_factor"] * np.asarray(printed["com"], dtype=float)
    inertia = pin_model.inertias[pin_model.getJointId("joint" + link[-1])]
    np.testing.assert_allclose(inertia.lever, link_R_part @ (com_mm * MM), atol=1e-15)
    expected = link_R_part @ part_I @ link_R_part.T
    # rpy = -π/2 leaves cos(π/2) ≈ 6e-17 in the rotation: compare relative to the tensor.
    np.testing.assert_allclose(inertia.inertia, expected, rtol=0, atol=1e-12 * abs(expected).max())


def test_literal_inertia_keeps_report_numbers(pin_model):
    literal = pin.buildModelFromXML(urdf_text_for(correct_inertia=False))
    moments = np.diag(literal.inertias[2].inertia)
    # Part frame y is the link's x: (Iyy, Ixx, Izz) of the print.
    np.testing.assert_allclose(moments, [0.01, 0.11, 0.13], rtol=1e-12)


def test_bundled_model_is_physically_consistent(urdf_text):
    checks = check_urdf_inertias(urdf_text)
    assert [c.name for c in checks] == [f"link{i}" for i in range(1, 7)]
    assert all(c.ok for c in checks), [c.problems for c in checks]


def test_report_literal_data_fail_only_on_link2():
    checks = check_urdf_inertias(urdf_text_for(correct_inertia=False))
    failing = {c.name: c.problems for c in checks if not c.ok}
    assert list(failing) == ["link2"]
    assert "short of I3 by 0.01 kg·m²" in failing["link2"][0]


def test_masses_and_payload_are_arguments():
    model = pin.buildModelFromXML(urdf_text_for(link3_mass=1.25, payload=0.5))
    assert model.inertias[3].mass == pytest.approx(1.25)
    # The payload's fixed link is merged into link6: 0.08 kg + 0.5 kg at tool0.
    assert model.inertias[6].mass == pytest.approx(0.58)


def test_limits_and_transmissions(urdf_text, pin_model):
    np.testing.assert_allclose(pin_model.effortLimit, [700, 15.45, 15.45, 0.314, 0.314, 0.314])
    assert pin_model.lowerPositionLimit[0] == 0.0
    assert pin_model.upperPositionLimit[0] == pytest.approx(0.6)
    assert urdf_text.count("<mechanicalReduction>2.5</mechanicalReduction>") == 2
    assert urdf_text.count("<transmission ") == 6


def test_loads_in_yourdfpy_without_warnings(urdf_text):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        urdf = yourdfpy.URDF.load(
            io.StringIO(urdf_text), build_scene_graph=True, load_meshes=False
        )
    assert urdf.validate()
    assert sorted(urdf.actuated_joint_names) == [f"joint{i}" for i in range(1, 7)]


def test_check_urdf_accepts_committed_file():
    prefix = Path(pin.__file__).resolve().parents[4]  # .../cmeel.prefix
    tool = prefix / "bin" / "check_urdf"
    if not tool.exists():
        pytest.fail(f"check_urdf not shipped at {tool}")
    env = dict(os.environ, LD_LIBRARY_PATH=str(prefix / "lib"))
    result = subprocess.run(
        [str(tool), str(ROBOTS / "panelbot.urdf")], capture_output=True, text=True, env=env
    )
    assert result.returncode == 0, result.stderr
    assert "Successfully Parsed XML" in result.stdout
    assert "warn" not in (result.stdout + result.stderr).lower()


def test_committed_urdf_is_current():
    committed = (ROBOTS / "panelbot.urdf").read_text(encoding="utf-8")
    assert committed == render_xacro(bundled_xacro_path()), (
        "robots/panelbot.urdf is stale: run python scripts/generate_urdf.py"
    )


def test_joints_generated_by_one_macro():
    """The xacro writes no <joint> block by hand except the fixed tool0 joint."""
    text = bundled_xacro_path().read_text(encoding="utf-8")
    joint_blocks = re.findall(r"<joint [^>]*type=", text)
    assert len(joint_blocks) == 2  # the macro's template and tool0_joint
