"""The model folder ships what the menagerie-style contract asks for, and documents it."""

import re
from pathlib import Path

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


def test_folder_contract():
    for name in ("panelbot.urdf.xacro", "panelbot.urdf", "README.md", "LICENSE", "CHANGELOG.md"):
        assert (ROBOTS / name).is_file(), name


def test_every_xacro_argument_is_documented():
    xacro = (ROBOTS / "panelbot.urdf.xacro").read_text(encoding="utf-8")
    readme = (ROBOTS / "README.md").read_text(encoding="utf-8")
    arguments = re.findall(r'<xacro:arg name="([^"]+)"', xacro)
    assert arguments
    for argument in arguments:
        assert f"`{argument}" in readme, f"{argument} is not documented in robots/README.md"


def test_readme_dh_table_matches_xacro_data():
    xacro = (ROBOTS / "panelbot.urdf.xacro").read_text(encoding="utf-8")
    readme = (ROBOTS / "README.md").read_text(encoding="utf-8")
    rows = re.findall(
        r"name='(joint\d)', type='(\w+)', a=([\d.]+), alpha=(-?[\d.]+), d=([\d.]+)", xacro
    )
    assert len(rows) == 6
    for name, kind, a, alpha, d in rows:
        sign = "+" if float(alpha) > 0 else ("−" if float(alpha) < 0 else "")
        alpha_text = re.escape(f"{sign}{abs(float(alpha)):g}")
        pattern = rf"\| {name} \| {kind} \| {float(a):g} \| {alpha_text} \| {float(d):g} \|"
        assert re.search(pattern, readme), f"README DH row of {name} differs from the xacro"
