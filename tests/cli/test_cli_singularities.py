"""panelbot-singularities: JSON schema, plot, exit codes, progress only on a TTY."""

import json

import numpy as np
import pytest

from panelbot.cli.singularities import build_parser, main, parse_grid

INERTIAL = (
    '<inertial><mass value="1"/>'
    '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
)
PLANAR_2R = f"""<robot name="planar2r"><link name="base_link"/>
<joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/>
<axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
<link name="link1">{INERTIAL}</link>
<joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/>
<axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
<link name="link2">{INERTIAL}</link>
<joint name="tool" type="fixed"><parent link="link2"/><child link="tool0"/>
<origin xyz="0.4 0 0"/></joint>
<link name="tool0"/></robot>
"""


@pytest.fixture
def planar(tmp_path):
    path = tmp_path / "planar2r.urdf"
    path.write_text(PLANAR_2R)
    return path


def test_json_schema_on_planar_2r(planar, tmp_path, capsys):
    out = tmp_path / "sets.json"
    code = main(
        ["--model", str(planar), "--rows", "position", "--samples", "100", "--json", str(out)]
    )
    assert code == 0
    report = json.loads(out.read_text())
    assert set(report) >= {"det_formula", "sets", "samples", "tolerance"}
    assert report["samples"] == 100 and report["tolerance"] == 1e-6
    assert isinstance(report["det_formula"], str)  # sympy is in the test extra
    [entry] = report["sets"]
    assert set(entry) >= {"joints", "lost_motion", "verified_samples"}
    assert list(entry["joints"]) == ["q2"]
    assert np.allclose(sorted(entry["joints"]["q2"]), [0.0, np.pi])
    assert all(-np.pi < v <= np.pi for v in entry["joints"]["q2"])
    assert entry["verified_samples"] > 0 and "translate" in entry["lost_motion"]
    captured = capsys.readouterr()
    assert "q2 ∈ {0, 3.14159}" in captured.out
    assert captured.err == ""  # not a TTY: no progress bar


def test_bundled_arm_json_and_plot(tmp_path, capsys):
    out, plot = tmp_path / "s.json", tmp_path / "s.png"
    args = [
        "--grid",
        "q3,q5:37",
        "--samples",
        "50",
        "--no-symbolic",
        "--json",
        str(out),
        "--plot",
        str(plot),
    ]
    assert main(args) == 0
    report = json.loads(out.read_text())
    assert report["det_formula"] is None
    assert [list(e["joints"]) for e in report["sets"]] == [["q3"], ["q5"]]
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv",
    [
        ["--grid", "q9"],
        ["--grid", "q1:x"],
        ["--samples", "0"],
        ["--tolerance", "-1"],
        ["--model", "/no/such.urdf"],
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("panelbot-singularities: error:")


def test_argparse_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as stop:
        build_parser().parse_args(["--rows", "sideways"])
    assert stop.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_unwritable_json_leaves_nothing(tmp_path):
    assert (
        main(
            [
                "--samples",
                "5",
                "--grid",
                "q3:5",
                "--no-symbolic",
                "--json",
                str(tmp_path / "no" / "x.json"),
            ]
        )
        == 2
    )
    assert list(tmp_path.iterdir()) == []


def test_parse_grid():
    assert parse_grid("all", 6) == ([0, 1, 2, 3, 4, 5], 73)
    assert parse_grid("q3,q5:91", 6) == ([2, 4], 91)
